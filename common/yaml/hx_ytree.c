/* hx_ytree: the loader (messages, memory, sources, current key) and the tree's operations. */
#include "hx_ytree.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* one allocation of the loader's pool; everything is freed at once */
typedef union hx_ychunk {
  union hx_ychunk *next;
  max_align_t align;
} hx_ychunk;

/* start a loader writing its messages to err */
void hx_yld_init(hx_yld *ld, char *err, size_t errlen)
{
  memset(ld, 0, sizeof(*ld));
  ld->err = err;
  ld->errlen = errlen;
  ld->vscale = 1;
  if (err && errlen) {
    err[0] = '\0';
  }
}

/* free everything the loader allocated */
void hx_yld_free(hx_yld *ld)
{
  while (ld->pool) {
    hx_ychunk *next = ld->pool->next;
    free(ld->pool);
    ld->pool = next;
  }
}

/* record the message "SRC:LINE: KEY: ..." unless one is recorded already; returns -1 */
int hx_yld_vmsg(hx_yld *ld, int src, int line, const char *key, const char *fmt, va_list ap)
{
  if (ld->failed) {
    return -1;
  }
  ld->failed = 1;
  if (ld->err && ld->errlen) {
    char body[HX_YMSG_MAX];
    vsnprintf(body, sizeof(body), fmt, ap);
    const char *name = src >= 0 && src < ld->nsrc ? ld->src[src] : "?";
    snprintf(ld->err, ld->errlen, "%s:%d: %s: %s", name, line, key && key[0] ? key : "(root)", body);
  }
  return -1;
}

/* a message at a source and line, naming `key` (not the current key) */
int hx_yerr_at(hx_yld *ld, int src, int line, const char *key, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  hx_yld_vmsg(ld, src, line, key, fmt, ap);
  va_end(ap);
  return -1;
}

/* a message about the current key, located at node `at` */
int hx_yfail(hx_yld *ld, const hx_ynode *at, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  hx_yld_vmsg(ld, at->src, at->line, ld->key, fmt, ap);
  va_end(ap);
  return -1;
}

/* zeroed memory from the pool, or NULL with a message */
void *hx_yalloc(hx_yld *ld, size_t n)
{
  hx_ychunk *c = calloc(1, sizeof(hx_ychunk) + n);
  if (!c) {
    hx_yerr_at(ld, 0, 0, "(memory)", "out of memory");
    return NULL;
  }
  c->next = ld->pool;
  ld->pool = c;
  return c + 1;
}

/* a copy of s (len bytes) in the pool, NUL-terminated */
char *hx_ystrndup(hx_yld *ld, const char *s, size_t len)
{
  char *d = hx_yalloc(ld, len + 1);
  if (d && len) {
    memcpy(d, s, len);
  }
  return d;
}

/* register a source name; returns its index or -1 */
int hx_yld_add_src(hx_yld *ld, const char *name)
{
  if (ld->nsrc == ld->srccap) {
    int cap = ld->srccap ? 2 * ld->srccap : 8;
    const char **s = hx_yalloc(ld, cap * sizeof(*s));
    if (!s) {
      return -1;
    }
    if (ld->nsrc) {
      memcpy(s, ld->src, ld->nsrc * sizeof(*s));
    }
    ld->src = s;
    ld->srccap = cap;
  }
  char *copy = hx_ystrndup(ld, name, strlen(name));
  if (!copy) {
    return -1;
  }
  ld->src[ld->nsrc] = copy;
  return ld->nsrc++;
}

/* append ".key" to the current key; returns the length to restore */
size_t hx_ykey_push(hx_yld *ld, const char *key)
{
  size_t mark = ld->klen;
  int n = snprintf(ld->key + ld->klen, sizeof(ld->key) - ld->klen, "%s%s", ld->klen ? "." : "", key);
  if (n > 0) {
    ld->klen = ld->klen + (size_t)n < sizeof(ld->key) ? ld->klen + (size_t)n : sizeof(ld->key) - 1;
  }
  return mark;
}

/* append "[i]" to the current key; returns the length to restore */
size_t hx_ykey_push_index(hx_yld *ld, int i)
{
  size_t mark = ld->klen;
  int n = snprintf(ld->key + ld->klen, sizeof(ld->key) - ld->klen, "[%d]", i);
  if (n > 0) {
    ld->klen = ld->klen + (size_t)n < sizeof(ld->key) ? ld->klen + (size_t)n : sizeof(ld->key) - 1;
  }
  return mark;
}

/* restore the current key to an earlier length */
void hx_ykey_pop(hx_yld *ld, size_t mark)
{
  ld->klen = mark;
  ld->key[mark] = '\0';
}

/* a new node of the given kind */
hx_ynode *hx_ynode_new(hx_yld *ld, hx_ykind kind, int src, int line)
{
  if (++ld->nodes > HX_YNODES_MAX) {
    hx_yerr_at(ld, src, line, ld->key, "more than the limit of %ld YAML nodes", HX_YNODES_MAX);
    return NULL;
  }
  hx_ynode *n = hx_yalloc(ld, sizeof(*n));
  if (n) {
    n->kind = kind;
    n->src = src;
    n->line = line;
  }
  return n;
}

/* make room for one more item in a sequence or mapping */
static int node_grow(hx_yld *ld, hx_ynode *n)
{
  if (n->n < n->cap) {
    return 0;
  }
  int cap = n->cap ? 2 * n->cap : 8;
  hx_ynode **item = hx_yalloc(ld, cap * sizeof(*item));
  char **key = hx_yalloc(ld, cap * sizeof(*key));
  int *kl = hx_yalloc(ld, cap * sizeof(*kl));
  if (!item || !key || !kl) {
    return -1;
  }
  if (n->n) {
    memcpy(item, n->item, n->n * sizeof(*item));
    memcpy(key, n->key, n->n * sizeof(*key));
    memcpy(kl, n->key_line, n->n * sizeof(*kl));
  }
  n->item = item;
  n->key = key;
  n->key_line = kl;
  n->cap = cap;
  return 0;
}

/* append an item (key NULL) or a key/value pair */
int hx_ynode_append(hx_yld *ld, hx_ynode *n, char *key, int key_line, hx_ynode *val)
{
  if (node_grow(ld, n) < 0) {
    return -1;
  }
  n->item[n->n] = val;
  n->key[n->n] = key;
  n->key_line[n->n] = key_line;
  n->n++;
  return 0;
}

/* index of key in a mapping, or -1 */
int hx_ymap_find(const hx_ynode *map, const char *key)
{
  if (!map || map->kind != HX_YMAP) {
    return -1;
  }
  for (int i = 0; i < map->n; i++) {
    if (strcmp(map->key[i], key) == 0) {
      return i;
    }
  }
  return -1;
}

/* value of key in a mapping, or NULL */
hx_ynode *hx_ymap_get(const hx_ynode *map, const char *key)
{
  int i = hx_ymap_find(map, key);
  return i < 0 ? NULL : map->item[i];
}

/* drop key from a mapping (no-op if absent) */
void hx_ymap_remove(hx_ynode *map, const char *key)
{
  int i = hx_ymap_find(map, key);
  if (i < 0) {
    return;
  }
  for (int j = i + 1; j < map->n; j++) {
    map->item[j - 1] = map->item[j];
    map->key[j - 1] = map->key[j];
    map->key_line[j - 1] = map->key_line[j];
  }
  map->n--;
}

/* a deep copy of a node (for YAML aliases) */
hx_ynode *hx_ynode_copy(hx_yld *ld, const hx_ynode *n)
{
  hx_ynode *c = hx_ynode_new(ld, n->kind, n->src, n->line);
  if (!c) {
    return NULL;
  }
  c->plain = n->plain;
  c->text = n->text;   // pool strings are never modified, so they can be shared
  for (int i = 0; i < n->n; i++) {
    hx_ynode *item = hx_ynode_copy(ld, n->item[i]);
    if (!item || hx_ynode_append(ld, c, n->key[i], n->key_line[i], item) < 0) {
      return NULL;
    }
  }
  return c;
}

/* what a node is, for "got ..." in messages */
const char *hx_ynode_what(const hx_ynode *n)
{
  return n->kind == HX_YMAP ? "a mapping" : n->kind == HX_YSEQ ? "a sequence" : "a scalar";
}

/* 1 if two mappings name a different `kind` or `shape`: the keys of one mean nothing to the
 * other, so the overlay replaces the base's mapping whole instead of merging into it */
static int kind_changes(const hx_ynode *base, const hx_ynode *over)
{
  static const char *const disc[] = {"kind", "shape"};
  for (int i = 0; i < 2; i++) {
    const hx_ynode *a = hx_ymap_get(base, disc[i]), *b = hx_ymap_get(over, disc[i]);
    if (a && b && a->kind == HX_YSCALAR && b->kind == HX_YSCALAR && strcmp(a->text, b->text) != 0) {
      return 1;
    }
  }
  return 0;
}

/* 1 if `over` laid onto `base` hx_ymerges into it (two mappings of the same kind), 0 if it replaces it */
int hx_ymerges(const hx_ynode *base, const hx_ynode *over)
{
  return base->kind == HX_YMAP && over->kind == HX_YMAP && !kind_changes(base, over);
}

/* lay `over` onto `dst` (both mappings): mappings merge key by key, anything else replaces */
int hx_ytree_merge(hx_yld *ld, hx_ynode *dst, const hx_ynode *over)
{
  for (int k = 0; k < over->n; k++) {
    int i = hx_ymap_find(dst, over->key[k]);
    if (i < 0) {
      if (hx_ynode_append(ld, dst, over->key[k], over->key_line[k], over->item[k]) < 0) {
        return -1;
      }
      continue;
    }
    if (hx_ymerges(dst->item[i], over->item[k])) {
      if (hx_ytree_merge(ld, dst->item[i], over->item[k]) < 0) {
        return -1;
      }
    } else {
      dst->item[i] = over->item[k];
    }
    dst->key_line[i] = over->key_line[k];
  }
  // the merged mapping now belongs to the overlay: a missing key is reported where it was last written
  dst->src = over->src;
  dst->line = over->line;
  return 0;
}

/* split "a.b[2].c" into segments; returns the count, or -1 if malformed */
int hx_ykey_split(const char *key, size_t len, hx_ykey_seg *seg, int max)
{
  int n = 0;
  size_t i = 0;
  while (i < len && n < max) {
    if (key[i] == '[' && n > 0) {
      char *end = NULL;
      long v = strtol(key + i + 1, &end, 10);
      if (end == key + i + 1 || (size_t)(end - key) >= len || *end != ']' || v < 0 || v > INT_MAX) {
        return -1;
      }
      seg[n].is_index = 1;
      seg[n++].index = (int)v;
      i = (size_t)(end - key) + 1;
      continue;
    }
    if (n > 0 && key[i++] != '.') {
      return -1;
    }
    size_t j = i;
    while (j < len && key[j] != '.' && key[j] != '[' && key[j] != ']') {
      j++;
    }
    if (j == i || j - i >= sizeof(seg[n].name)) {
      return -1;
    }
    memcpy(seg[n].name, key + i, j - i);
    seg[n].name[j - i] = '\0';
    seg[n++].is_index = 0;
    i = j;
  }
  return i == len ? n : -1;
}

/* the node a dotted key with [i] indices names, or NULL */
hx_ynode *hx_yat_path(const hx_ynode *root, const char *key)
{
  hx_ykey_seg seg[HX_YKEY_SEGS];
  int nseg = hx_ykey_split(key, strlen(key), seg, HX_YKEY_SEGS);
  hx_ynode *cur = (hx_ynode *)root;
  for (int s = 0; cur && s < nseg; s++) {
    if (seg[s].is_index) {
      cur = cur->kind == HX_YSEQ && seg[s].index < cur->n ? cur->item[seg[s].index] : NULL;
    } else {
      cur = hx_ymap_get(cur, seg[s].name);
    }
  }
  return nseg > 0 ? cur : NULL;
}
