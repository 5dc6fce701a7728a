/* hx_yemit: a tree written back as YAML text.
 *
 * Scalars keep their text and their plain / quoted style, so that parsing the text gives the
 * same tree (and a reader the same values); aliases were expanded when parsing, so the text
 * has none.
 */
#ifndef HX_YEMIT_H
#define HX_YEMIT_H

#include "hx_ytree.h"

/* the tree as block-style YAML text (malloc'd, caller frees), or NULL */
char *hx_yemit(const hx_ynode *root);

#endif
