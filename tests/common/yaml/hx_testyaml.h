/* hx_testyaml: what the YAML layer's tests share: parsing a text as a file of their own, and a
 * scratch directory for files.
 */
#ifndef HX_TESTYAML_H
#define HX_TESTYAML_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_yparse.h"

#define TY_ERRLEN 1024

/* start ld and parse text as the source "t.yaml"; the root, or NULL with the message in err */
static inline hx_ynode *ty_parse(hx_yld *ld, char *err, const char *text)
{
  hx_yld_init(ld, err, TY_ERRLEN);
  int src = hx_yld_add_src(ld, "t.yaml"), empty = 0;
  return hx_yparse(ld, text, strlen(text), src, 0, "(syntax)", &empty);
}

/* a fresh scratch directory under $TMPDIR (or /tmp) into dir (len bytes); 0 or -1 */
static inline int ty_tmpdir(char *dir, size_t len)
{
  const char *t = getenv("TMPDIR");
  snprintf(dir, len, "%s/hx_yamlXXXXXX", t && t[0] ? t : "/tmp");
  return mkdtemp(dir) ? 0 : -1;
}

/* write text to dir/name; the path into path (len bytes) */
static inline void ty_write(const char *dir, const char *name, const char *text, char *path, size_t len)
{
  snprintf(path, len, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

#endif
