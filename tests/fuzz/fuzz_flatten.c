/* fuzz_flatten: writes each scenario file named on the command line, flattened (bases merged),
 * into a directory: seeds for fuzz_scenario, which loads text from memory where `base:` is
 * refused. Generated at each run from the shipped scenarios, so the seeds never go stale.
 *
 *   fuzz_flatten OUTDIR PATH...    exit 0, or 1 if no file flattened
 *
 * A PATH that is a directory stands for its *.yaml files.
 *
 * A file that does not flatten is skipped with a note (scenarios/ also holds data files that
 * are not scenarios, such as paper-tables.yaml).
 */
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "hx_scenario.h"

/* flatten one file into dir/flat-<basename>; 0, or -1 with a message on stderr */
static int flatten_one(const char *dir, const char *file)
{
  char err[1024], out[HX_PATH_MAX + 64];
  char *text = hx_scenario_flatten(file, NULL, 0, err, sizeof(err));
  if (!text) {
    fprintf(stderr, "fuzz_flatten: skipped: %s\n", err);
    return -1;
  }
  const char *slash = strrchr(file, '/');
  snprintf(out, sizeof(out), "%s/flat-%s", dir, slash ? slash + 1 : file);
  FILE *f = fopen(out, "w");
  int ok = f && fputs(text, f) >= 0;
  ok = f && fclose(f) == 0 && ok;
  free(text);
  if (!ok) {
    fprintf(stderr, "fuzz_flatten: cannot write %s\n", out);
    return -1;
  }
  return 0;
}

/* flatten a file, or every *.yaml of a directory; the number of files written */
static int flatten_path(const char *dir, const char *path)
{
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
    return flatten_one(dir, path) == 0;
  }
  char pattern[HX_PATH_MAX];
  snprintf(pattern, sizeof(pattern), "%s/*.yaml", path);
  glob_t g;
  int written = 0;
  if (glob(pattern, 0, NULL, &g) == 0) {
    for (size_t i = 0; i < g.gl_pathc; i++) {
      written += flatten_one(dir, g.gl_pathv[i]) == 0;
    }
  }
  globfree(&g);
  return written;
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: fuzz_flatten OUTDIR PATH...\n");
    return 2;
  }
  int written = 0;
  for (int i = 2; i < argc; i++) {
    written += flatten_path(argv[1], argv[i]);
  }
  return written > 0 ? 0 : 1;
}
