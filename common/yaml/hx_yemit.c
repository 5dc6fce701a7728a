/* hx_yemit: tree nodes to libfyaml nodes, emitted as one document. */
#include "hx_yemit.h"

#include <libfyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* s as a double-quoted YAML scalar (malloc'd) */
static char *quote_scalar(const char *s)
{
  size_t len = strlen(s);
  char *q = malloc(4 * len + 3), *p = q;
  if (!q) {
    return NULL;
  }
  *p++ = '"';
  for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
    if (*c == '"' || *c == '\\') {
      *p++ = '\\';
      *p++ = (char)*c;
    } else if (*c == '\n') {
      *p++ = '\\', *p++ = 'n';
    } else if (*c == '\t') {
      *p++ = '\\', *p++ = 't';
    } else if (*c < 0x20 || *c == 0x7f) {
      p += sprintf(p, "\\x%02x", *c);
    } else {
      *p++ = (char)*c;
    }
  }
  *p++ = '"';
  *p = '\0';
  return q;
}

/* a libfyaml scalar node with the same text and, for plain scalars, the same plain style */
static struct fy_node *emit_scalar(struct fy_document *fyd, const char *text, int plain)
{
  if (plain && text[0]) {
    // a plain scalar of the source re-parses as itself; anything else falls back to quoting
    char *copy = strdup(text);
    struct fy_node *n = copy ? fy_node_build_from_malloc_string(fyd, copy, strlen(copy)) : NULL;
    size_t len = 0;
    const char *t = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &len) : NULL;
    if (t && len == strlen(text) && memcmp(t, text, len) == 0 && fy_node_get_style(n) == FYNS_PLAIN) {
      return n;
    }
    if (n) {
      fy_node_free(n);
    }
  }
  char *q = quote_scalar(text);
  return q ? fy_node_build_from_malloc_string(fyd, q, strlen(q)) : NULL;
}

/* the tree as libfyaml nodes */
static struct fy_node *emit_node(struct fy_document *fyd, const hx_ynode *n)
{
  if (n->kind == HX_YSCALAR) {
    return emit_scalar(fyd, n->text, n->plain);
  }
  struct fy_node *c = n->kind == HX_YSEQ ? fy_node_create_sequence(fyd) : fy_node_create_mapping(fyd);
  for (int i = 0; c && i < n->n; i++) {
    struct fy_node *v = emit_node(fyd, n->item[i]);
    struct fy_node *k = n->kind == HX_YMAP ? emit_scalar(fyd, n->key[i], 1) : NULL;
    int rc = !v || (n->kind == HX_YMAP && !k) ? -1
             : n->kind == HX_YSEQ ? fy_node_sequence_append(c, v) : fy_node_mapping_append(c, k, v);
    if (rc != 0) {
      return NULL;   // the document owns every created node and frees them with itself
    }
  }
  return c;
}


/* the tree as block-style YAML text */
char *hx_yemit(const hx_ynode *root)
{
  struct fy_document *fyd = fy_document_create(NULL);
  struct fy_node *fr = fyd ? emit_node(fyd, root) : NULL;
  // no line width: libfyaml 0.7 folds a long double-quoted scalar with escapes at a space
  // and drops that space, so the text would load to another tree
  char *body = fr && fy_document_set_root(fyd, fr) == 0 ? fy_emit_document_to_string(fyd, FYECF_MODE_BLOCK | FYECF_WIDTH_INF) : NULL;
  if (fyd) {
    fy_document_destroy(fyd);
  }
  return body;
}
