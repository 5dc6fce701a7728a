/* hx_yoverlay: a YAML file with its `base:` chain and KEY=VALUE settings laid over it.
 *
 * A file may name a `base:` file (a path relative to itself); the file's own keys are laid
 * over the base's: mappings merge key by key (unless they name a different `kind` or `shape`),
 * scalars and sequences replace. Settings (dotted keys with [index], as
 * `--set run.duration=5`) are laid over the result; each is the source "--set", its line the
 * setting's number. Base cycles and chains deeper than HX_YBASE_DEPTH are refused.
 */
#ifndef HX_YOVERLAY_H
#define HX_YOVERLAY_H

#include "hx_ytree.h"

#define HX_YBASE_DEPTH 16     /* longest chain of base files */
#define HX_YSET_SOURCE "--set" /* the source name of every KEY=VALUE setting */

/* file + bases + settings -> one merged tree whose root is a mapping, or NULL with a message */
hx_ynode *hx_yload_tree(hx_yld *ld, const char *path, const char *const *sets, int nsets);

/* one file (no `base:` handling, no settings) -> a tree whose root is a mapping, or NULL with a
 * message */
hx_ynode *hx_yload_file(hx_yld *ld, const char *path);

/* the whole of a regular file of at most HX_YTEXT_MAX bytes as a NUL-terminated malloc'd string
 * (caller frees), its length in len; NULL with errno set (why empty), or NULL with what it breaks
 * in why (not a regular file, too large): a FIFO or a device is refused without waiting */
char *hx_yread_text(const char *path, size_t *len, char *why, size_t whylen);

/* a path named in `file`, relative to file's directory (absolute paths as they are), in the
 * loader's pool; NULL with a message when out of memory */
char *hx_ypath_beside(hx_yld *ld, const char *file, const char *path);

#endif
