/* hx_yparse: YAML text to an hx_ytree tree, with libfyaml's event parser.
 *
 * libfyaml's document API keeps no node positions, which every message needs, so the tree is
 * built from parser events. Aliases are expanded (copied), tags refused, duplicate keys and
 * non-scalar keys refused, text that is not UTF-8 refused before libfyaml sees it.
 */
#ifndef HX_YPARSE_H
#define HX_YPARSE_H

#include "hx_ytree.h"

/* parse YAML text (len bytes) of source `src` into a tree; fixed_line > 0 gives every node
 * that line (a --set value); `key` names syntax errors; NULL with a message, or NULL with
 * *empty = 1 for a text holding no document */
hx_ynode *hx_yparse(hx_yld *ld, const char *text, size_t len, int src, int fixed_line,
                    const char *key, int *empty);

#endif
