/* hx_scenario: scenario files (YAML, read with libfyaml) to a validated hx_scenario.
 *
 * The pipeline, each stage one small set of functions:
 *   1. text -> tree: libfyaml's event parser builds a small tree (hx_node) that
 *      remembers, for every node, the source (file or --set) and the line it
 *      came from; the libfyaml document API keeps no node positions, which
 *      every message needs;
 *   2. bases and settings: `base:` files are loaded first and the file's tree
 *      laid over them (mappings merge key by key, everything else replaces);
 *      KEY=VALUE settings are laid over the result;
 *   3. tree -> struct: one table-driven reader (hx_field tables below) fills
 *      the scenario, rejects unknown keys, applies the documented numeric
 *      defaults, and calls each table's check hook for the cross-field rules;
 *   4. flatten: the merged tree is emitted again with libfyaml, scalars keeping
 *      their text and their plain/quoted style, so that loading it gives a
 *      bit-identical scenario.
 * Every message is "FILE:LINE: KEY: message" (docs/scenario.md).
 */
#include "hx_scenario.h"

#include <errno.h>
#include <limits.h>
#include <libfyaml.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cascade_keys.h"
#include "hx_math.h"

#define HX_BASE_DEPTH 16     /* longest chain of base files */
#define HX_KEY_MAX 256       /* longest dotted key in a message */
#define HX_MSG_MAX 768       /* longest message body */
#define HX_ASYM_TOL 1e-9     /* relative asymmetry an inertia matrix may have (rounding in the file) */
#define HX_LIMIT_TOL 1e-9    /* rad, slack when a joint trajectory touches a joint limit exactly */
#define HX_STEPS_TOL 1e-9    /* relative slack of duration / dt against an integer */

/* the enums are stored through int pointers by the table reader */
_Static_assert(sizeof(hx_shape_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_coupling) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_hold) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_integ_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_traj_kind) == sizeof(int), "enum size");

/* ---------------------------------------------------------------- the tree */

typedef enum { HN_SCALAR = 0, HN_SEQ, HN_MAP } hn_kind;

typedef struct hx_node hx_node;
struct hx_node {
  hn_kind kind;      /* scalar, sequence or mapping */
  int src;           /* index of the source (file or --set) it came from */
  int line;          /* 1-based line in that source */
  int plain;         /* scalar: 1 if written plain (unquoted); numbers must be */
  char *text;        /* scalar: its content */
  int n, cap;        /* sequence / mapping: number of items, room */
  hx_node **item;    /* sequence: items; mapping: values */
  char **key;        /* mapping: keys */
  int *key_line;     /* mapping: line of each key (in the value's source) */
};

/* one allocation of the loader's pool; everything is freed at once */
typedef union hx_chunk {
  union hx_chunk *next;
  max_align_t align;
} hx_chunk;

/* the loader: messages, memory, sources, and the key being read */
typedef struct {
  char *err;                  /* message buffer of the caller (may be NULL) */
  size_t errlen;              /* its size */
  int failed;                 /* 1 once a message is written: the first error wins */
  hx_chunk *pool;             /* every allocation, freed by ld_free */
  const char **src;           /* name of each source, as the user named it */
  int nsrc, srccap;           /* sources so far, room */
  char key[HX_KEY_MAX];       /* dotted key of the node being read */
  size_t klen;                /* its length */
  double vscale;              /* unit of the trajectory values being read (1, or deg -> rad) */
} hx_ld;

/* start a loader writing its messages to err */
static void ld_init(hx_ld *ld, char *err, size_t errlen)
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
static void ld_free(hx_ld *ld)
{
  while (ld->pool) {
    hx_chunk *next = ld->pool->next;
    free(ld->pool);
    ld->pool = next;
  }
}

/* record the message "SRC:LINE: KEY: ..." unless one is recorded already; returns -1 */
static int ld_msg(hx_ld *ld, int src, int line, const char *key, const char *fmt, va_list ap)
{
  if (ld->failed) {
    return -1;
  }
  ld->failed = 1;
  if (ld->err && ld->errlen) {
    char body[HX_MSG_MAX];
    vsnprintf(body, sizeof(body), fmt, ap);
    const char *name = src >= 0 && src < ld->nsrc ? ld->src[src] : "?";
    snprintf(ld->err, ld->errlen, "%s:%d: %s: %s", name, line, key && key[0] ? key : "(root)", body);
  }
  return -1;
}

/* a message at a source and line, naming `key` (not the current key) */
__attribute__((format(printf, 5, 6)))
static int ld_err_key(hx_ld *ld, int src, int line, const char *key, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  ld_msg(ld, src, line, key, fmt, ap);
  va_end(ap);
  return -1;
}

/* a message about the current key, located at node `at` */
__attribute__((format(printf, 3, 4)))
static int ld_fail(hx_ld *ld, const hx_node *at, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  ld_msg(ld, at->src, at->line, ld->key, fmt, ap);
  va_end(ap);
  return -1;
}

/* zeroed memory from the pool, or NULL with a message */
static void *ld_alloc(hx_ld *ld, size_t n)
{
  hx_chunk *c = calloc(1, sizeof(hx_chunk) + n);
  if (!c) {
    ld_err_key(ld, 0, 0, "(memory)", "out of memory");
    return NULL;
  }
  c->next = ld->pool;
  ld->pool = c;
  return c + 1;
}

/* a copy of s (len bytes) in the pool, NUL-terminated */
static char *ld_strndup(hx_ld *ld, const char *s, size_t len)
{
  char *d = ld_alloc(ld, len + 1);
  if (d && len) {
    memcpy(d, s, len);
  }
  return d;
}

/* register a source name; returns its index or -1 */
static int ld_add_src(hx_ld *ld, const char *name)
{
  if (ld->nsrc == ld->srccap) {
    int cap = ld->srccap ? 2 * ld->srccap : 8;
    const char **s = ld_alloc(ld, cap * sizeof(*s));
    if (!s) {
      return -1;
    }
    if (ld->nsrc) {
      memcpy(s, ld->src, ld->nsrc * sizeof(*s));
    }
    ld->src = s;
    ld->srccap = cap;
  }
  char *copy = ld_strndup(ld, name, strlen(name));
  if (!copy) {
    return -1;
  }
  ld->src[ld->nsrc] = copy;
  return ld->nsrc++;
}

/* append ".key" to the current key; returns the length to restore */
static size_t key_push(hx_ld *ld, const char *key)
{
  size_t mark = ld->klen;
  int n = snprintf(ld->key + ld->klen, sizeof(ld->key) - ld->klen, "%s%s", ld->klen ? "." : "", key);
  if (n > 0) {
    ld->klen = ld->klen + (size_t)n < sizeof(ld->key) ? ld->klen + (size_t)n : sizeof(ld->key) - 1;
  }
  return mark;
}

/* append "[i]" to the current key; returns the length to restore */
static size_t key_push_index(hx_ld *ld, int i)
{
  size_t mark = ld->klen;
  int n = snprintf(ld->key + ld->klen, sizeof(ld->key) - ld->klen, "[%d]", i);
  if (n > 0) {
    ld->klen = ld->klen + (size_t)n < sizeof(ld->key) ? ld->klen + (size_t)n : sizeof(ld->key) - 1;
  }
  return mark;
}

/* restore the current key to an earlier length */
static void key_pop(hx_ld *ld, size_t mark)
{
  ld->klen = mark;
  ld->key[mark] = '\0';
}

/* a new node of the given kind */
static hx_node *node_new(hx_ld *ld, hn_kind kind, int src, int line)
{
  hx_node *n = ld_alloc(ld, sizeof(*n));
  if (n) {
    n->kind = kind;
    n->src = src;
    n->line = line;
  }
  return n;
}

/* make room for one more item in a sequence or mapping */
static int node_grow(hx_ld *ld, hx_node *n)
{
  if (n->n < n->cap) {
    return 0;
  }
  int cap = n->cap ? 2 * n->cap : 8;
  hx_node **item = ld_alloc(ld, cap * sizeof(*item));
  char **key = ld_alloc(ld, cap * sizeof(*key));
  int *kl = ld_alloc(ld, cap * sizeof(*kl));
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
static int node_append(hx_ld *ld, hx_node *n, char *key, int key_line, hx_node *val)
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
static int map_find(const hx_node *map, const char *key)
{
  if (!map || map->kind != HN_MAP) {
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
static hx_node *map_get(const hx_node *map, const char *key)
{
  int i = map_find(map, key);
  return i < 0 ? NULL : map->item[i];
}

/* drop key from a mapping (no-op if absent) */
static void map_remove(hx_node *map, const char *key)
{
  int i = map_find(map, key);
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
static hx_node *node_copy(hx_ld *ld, const hx_node *n)
{
  hx_node *c = node_new(ld, n->kind, n->src, n->line);
  if (!c) {
    return NULL;
  }
  c->plain = n->plain;
  c->text = n->text;   // pool strings are never modified, so they can be shared
  for (int i = 0; i < n->n; i++) {
    hx_node *item = node_copy(ld, n->item[i]);
    if (!item || node_append(ld, c, n->key[i], n->key_line[i], item) < 0) {
      return NULL;
    }
  }
  return c;
}

/* 1 if two mappings name a different `kind` or `shape`: the keys of one mean nothing to the
 * other, so the overlay replaces the base's mapping whole instead of merging into it */
static int kind_changes(const hx_node *base, const hx_node *over)
{
  static const char *const disc[] = {"kind", "shape"};
  for (int i = 0; i < 2; i++) {
    const hx_node *a = map_get(base, disc[i]), *b = map_get(over, disc[i]);
    if (a && b && a->kind == HN_SCALAR && b->kind == HN_SCALAR && strcmp(a->text, b->text) != 0) {
      return 1;
    }
  }
  return 0;
}

/* 1 if `over` laid onto `base` merges into it (two mappings of the same kind), 0 if it replaces it */
static int merges(const hx_node *base, const hx_node *over)
{
  return base->kind == HN_MAP && over->kind == HN_MAP && !kind_changes(base, over);
}

/* lay `over` onto `dst` (both mappings): mappings merge key by key, anything else replaces */
static int tree_merge(hx_ld *ld, hx_node *dst, const hx_node *over)
{
  for (int k = 0; k < over->n; k++) {
    int i = map_find(dst, over->key[k]);
    if (i < 0) {
      if (node_append(ld, dst, over->key[k], over->key_line[k], over->item[k]) < 0) {
        return -1;
      }
      continue;
    }
    if (merges(dst->item[i], over->item[k])) {
      if (tree_merge(ld, dst->item[i], over->item[k]) < 0) {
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

/* ------------------------------------------------------ YAML text -> tree */

/* an anchor seen so far in the text being parsed */
typedef struct hx_anchor {
  struct hx_anchor *next;  /* the one defined before */
  const char *name;        /* its name, without '&' */
  const hx_node *node;     /* the node it marks */
} hx_anchor;

/* state of one parse: libfyaml's parser, the source, the anchors */
typedef struct {
  hx_ld *ld;
  struct fy_parser *fyp;
  struct fy_diag *diag;
  int src;            /* source index of the text */
  int fixed_line;     /* > 0: every node gets this line (a --set value) */
  const char *key;    /* key named by syntax errors */
  hx_anchor *anchors; /* anchors defined so far */
} hx_parse;

/* the syntax error libfyaml reported, as a message; returns -1 */
static int parse_syntax_error(hx_parse *ps)
{
  void *it = NULL;
  struct fy_diag_error *de = ps->diag ? fy_diag_errors_iterate(ps->diag, &it) : NULL;
  int line = ps->fixed_line > 0 ? ps->fixed_line : de ? de->line : 0;
  return ld_err_key(ps->ld, ps->src, line, ps->key, "YAML syntax error: %s",
                    de && de->msg ? de->msg : "invalid YAML");
}

/* the next event, or NULL with a syntax error reported */
static struct fy_event *parse_next(hx_parse *ps)
{
  struct fy_event *ev = fy_parser_parse(ps->fyp);
  if (!ev) {
    parse_syntax_error(ps);
  }
  return ev;
}

/* line of an event (1-based), or `hint` for events without a position (empty values) */
static int parse_line(const hx_parse *ps, struct fy_event *ev, int hint)
{
  if (ps->fixed_line > 0) {
    return ps->fixed_line;
  }
  const struct fy_mark *m = fy_event_start_mark(ev);
  return m ? m->line + 1 : hint;
}

/* text of a token as a pool string */
static char *parse_token_text(hx_parse *ps, struct fy_token *tok)
{
  size_t len = 0;
  const char *t = tok ? fy_token_get_text(tok, &len) : NULL;
  return ld_strndup(ps->ld, t ? t : "", t ? len : 0);
}

static hx_node *parse_node(hx_parse *ps, struct fy_event *ev, int hint);

/* the items of a sequence, up to its end event */
static int parse_seq_items(hx_parse *ps, hx_node *seq)
{
  for (;;) {
    struct fy_event *ev = parse_next(ps);
    if (!ev) {
      return -1;
    }
    if (ev->type == FYET_SEQUENCE_END) {
      fy_parser_event_free(ps->fyp, ev);
      return 0;
    }
    size_t mark = key_push_index(ps->ld, seq->n);
    hx_node *item = parse_node(ps, ev, seq->line);
    key_pop(ps->ld, mark);
    if (!item || node_append(ps->ld, seq, NULL, 0, item) < 0) {
      return -1;
    }
  }
}

/* the pairs of a mapping, up to its end event; keys must be distinct scalars */
static int parse_map_pairs(hx_parse *ps, hx_node *map)
{
  for (;;) {
    struct fy_event *ev = parse_next(ps);
    if (!ev) {
      return -1;
    }
    if (ev->type == FYET_MAPPING_END) {
      fy_parser_event_free(ps->fyp, ev);
      return 0;
    }
    int kline = parse_line(ps, ev, map->line);
    if (ev->type != FYET_SCALAR) {
      fy_parser_event_free(ps->fyp, ev);
      return ld_err_key(ps->ld, ps->src, kline, ps->ld->key, "mapping keys must be scalars");
    }
    char *key = parse_token_text(ps, ev->scalar.value);
    fy_parser_event_free(ps->fyp, ev);
    if (!key) {
      return -1;
    }
    size_t mark = key_push(ps->ld, key);
    if (map_find(map, key) >= 0) {
      ld_err_key(ps->ld, ps->src, kline, ps->ld->key, "duplicate key");
      key_pop(ps->ld, mark);
      return -1;
    }
    struct fy_event *vev = parse_next(ps);
    hx_node *val = vev ? parse_node(ps, vev, kline) : NULL;
    key_pop(ps->ld, mark);
    if (!val) {
      return -1;
    }
    // a block mapping or sequence starts on the line after its key: messages about it name the key's line
    if (val->kind != HN_SCALAR) {
      val->line = kline;
    }
    if (node_append(ps->ld, map, key, kline, val) < 0) {
      return -1;
    }
  }
}

/* remember an anchored node */
static int parse_anchor(hx_parse *ps, struct fy_token *tok, const hx_node *n)
{
  if (!tok) {
    return 0;
  }
  hx_anchor *a = ld_alloc(ps->ld, sizeof(*a));
  if (!a || !(a->name = parse_token_text(ps, tok))) {
    return -1;
  }
  a->node = n;
  a->next = ps->anchors;
  ps->anchors = a;
  return 0;
}

/* the node an alias names, copied */
static hx_node *parse_alias(hx_parse *ps, struct fy_event *ev, int line)
{
  char *name = parse_token_text(ps, ev->alias.anchor);
  fy_parser_event_free(ps->fyp, ev);
  if (!name) {
    return NULL;
  }
  for (const hx_anchor *a = ps->anchors; a; a = a->next) {
    if (strcmp(a->name, name) == 0) {
      return node_copy(ps->ld, a->node);
    }
  }
  ld_err_key(ps->ld, ps->src, line, ps->ld->key, "unknown anchor '%s'", name);
  return NULL;
}

/* one node from its first event (which this frees), children included */
static hx_node *parse_node(hx_parse *ps, struct fy_event *ev, int hint)
{
  int line = parse_line(ps, ev, hint);
  struct fy_token *tag = NULL, *anchor = NULL;
  hx_node *n = NULL;
  switch (ev->type) {
  case FYET_ALIAS:
    return parse_alias(ps, ev, line);
  case FYET_SCALAR:
    tag = ev->scalar.tag;
    anchor = ev->scalar.anchor;
    if ((n = node_new(ps->ld, HN_SCALAR, ps->src, line))) {
      n->plain = fy_token_scalar_style(ev->scalar.value) == FYSS_PLAIN;
      n->text = parse_token_text(ps, ev->scalar.value);
    }
    break;
  case FYET_SEQUENCE_START:
    tag = ev->sequence_start.tag;
    anchor = ev->sequence_start.anchor;
    n = node_new(ps->ld, HN_SEQ, ps->src, line);
    break;
  case FYET_MAPPING_START:
    tag = ev->mapping_start.tag;
    anchor = ev->mapping_start.anchor;
    n = node_new(ps->ld, HN_MAP, ps->src, line);
    break;
  default:
    break;
  }
  if (tag) {
    fy_parser_event_free(ps->fyp, ev);
    ld_err_key(ps->ld, ps->src, line, ps->ld->key, "YAML tags are not supported");
    return NULL;
  }
  if (!n || (n->kind == HN_SCALAR && !n->text)) {
    fy_parser_event_free(ps->fyp, ev);
    return NULL;
  }
  // the anchor token belongs to the event, so it is recorded before the event is freed
  if (parse_anchor(ps, anchor, n) < 0) {
    fy_parser_event_free(ps->fyp, ev);
    return NULL;
  }
  fy_parser_event_free(ps->fyp, ev);
  int rc = n->kind == HN_SEQ ? parse_seq_items(ps, n) : n->kind == HN_MAP ? parse_map_pairs(ps, n) : 0;
  return rc < 0 ? NULL : n;
}

/* expect an event of the given type and free it */
static int parse_expect(hx_parse *ps, enum fy_event_type type, const char *what)
{
  struct fy_event *ev = parse_next(ps);
  if (!ev) {
    return -1;
  }
  int ok = ev->type == type;
  int line = parse_line(ps, ev, 1);
  fy_parser_event_free(ps->fyp, ev);
  return ok ? 0 : ld_err_key(ps->ld, ps->src, line, ps->key, "%s", what);
}

/* the body of yaml_tree: stream, one document, its root node */
static hx_node *parse_stream(hx_parse *ps, int *empty)
{
  if (parse_expect(ps, FYET_STREAM_START, "not a YAML stream") < 0) {
    return NULL;
  }
  struct fy_event *ev = parse_next(ps);
  if (!ev) {
    return NULL;
  }
  if (ev->type == FYET_STREAM_END) {
    fy_parser_event_free(ps->fyp, ev);
    *empty = 1;
    return NULL;
  }
  fy_parser_event_free(ps->fyp, ev);
  if (!(ev = parse_next(ps))) {
    return NULL;
  }
  hx_node *root = parse_node(ps, ev, 1);
  if (!root || parse_expect(ps, FYET_DOCUMENT_END, "more than one node in the document") < 0 ||
      parse_expect(ps, FYET_STREAM_END, "more than one YAML document") < 0) {
    return NULL;
  }
  return root;
}

/* length of the well-formed UTF-8 sequence at s[0..n), or 0 if it is not one (overlong forms,
 * surrogates and code points above U+10FFFF are not) */
static size_t utf8_seq(const unsigned char *s, size_t n)
{
  size_t len = s[0] < 0x80 ? 1 : s[0] >= 0xc2 && s[0] <= 0xdf ? 2 : s[0] >= 0xe0 && s[0] <= 0xef ? 3
               : s[0] >= 0xf0 && s[0] <= 0xf4 ? 4 : 0;
  if (len == 0 || len > n) {
    return 0;
  }
  for (size_t i = 1; i < len; i++) {
    if ((s[i] & 0xc0) != 0x80) {
      return 0;
    }
  }
  unsigned lo = 0x80, hi = 0xbf;   // the range of the second byte, narrower after some leads
  if (s[0] == 0xe0) {
    lo = 0xa0;
  } else if (s[0] == 0xed) {
    hi = 0x9f;
  } else if (s[0] == 0xf0) {
    lo = 0x90;
  } else if (s[0] == 0xf4) {
    hi = 0x8f;
  }
  return len == 1 || (s[1] >= lo && s[1] <= hi) ? len : 0;
}

/* text that is not UTF-8 is refused before libfyaml sees it: YAML is Unicode text, and
 * libfyaml 0.7 loops forever on some invalid bytes (a directive line "%\x9b"); 0, or -1 with
 * the line of the first bad byte reported */
static int utf8_check(hx_ld *ld, const char *text, size_t len, int src, int fixed_line, const char *key)
{
  const unsigned char *s = (const unsigned char *)text;
  int line = 1;
  for (size_t i = 0; i < len;) {
    size_t n = utf8_seq(s + i, len - i);
    if (n == 0) {
      return ld_err_key(ld, src, fixed_line > 0 ? fixed_line : line, key,
                        "not UTF-8 text (byte 0x%02x)", s[i]);
    }
    line += s[i] == '\n';
    i += n;
  }
  return 0;
}

/* parse YAML text into a tree; NULL with a message, or NULL with *empty = 1 for no document */
static hx_node *yaml_tree(hx_ld *ld, const char *text, size_t len, int src, int fixed_line,
                          const char *key, int *empty)
{
  *empty = 0;
  if (utf8_check(ld, text, len, src, fixed_line, key) < 0) {
    return NULL;
  }
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;          // messages are collected and reported in our own format
  dcfg.colorize = false;
  hx_parse ps = {.ld = ld, .src = src, .fixed_line = fixed_line, .key = key};
  ps.diag = fy_diag_create(&dcfg);
  if (!ps.diag) {
    ld_err_key(ld, src, 0, key, "cannot start the YAML parser");
    return NULL;
  }
  fy_diag_set_collect_errors(ps.diag, true);
  struct fy_parse_cfg pcfg = {.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2, .diag = ps.diag};
  ps.fyp = fy_parser_create(&pcfg);
  hx_node *root = NULL;
  if (!ps.fyp || fy_parser_set_string(ps.fyp, text, len) != 0) {
    ld_err_key(ld, src, 0, key, "cannot start the YAML parser");
  } else {
    root = parse_stream(&ps, empty);
  }
  if (ps.fyp) {
    fy_parser_destroy(ps.fyp);
  }
  fy_diag_destroy(ps.diag);
  return root;
}

/* the whole file as a NUL-terminated malloc'd string, or NULL with errno set */
static char *read_file(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    return NULL;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    errno = 0;
    n += fread(buf + n, 1, cap - n - 1, f);
    if (ferror(f)) {
      int e = errno ? errno : EIO;   // a directory reads as EISDIR
      free(buf);
      buf = NULL;
      errno = e;
      break;
    }
    if (feof(f)) {
      buf[n] = '\0';
      break;
    }
    char *bigger = realloc(buf, 2 * cap);
    if (!bigger) {
      free(buf);
      buf = NULL;
      errno = ENOMEM;
      break;
    }
    buf = bigger;
    cap *= 2;
  }
  fclose(f);
  *len = n;
  return buf;
}

/* ------------------------------------------------------- bases and --set */

/* the chain of files being loaded, to detect base cycles */
typedef struct {
  int n;                            /* files on the chain */
  const char *name[HX_BASE_DEPTH + 1];  /* each as named */
  char *real[HX_BASE_DEPTH + 1];    /* each canonical (realpath), malloc'd */
} hx_chain;

/* path of a base file: relative to the directory of the file that names it */
static char *base_path(hx_ld *ld, const char *file, const char *base)
{
  const char *slash = strrchr(file, '/');
  if (base[0] == '/' || !slash) {
    return ld_strndup(ld, base, strlen(base));
  }
  size_t dir = (size_t)(slash - file) + 1, blen = strlen(base);
  char *p = ld_alloc(ld, dir + blen + 1);
  if (p) {
    memcpy(p, file, dir);
    memcpy(p + dir, base, blen);
  }
  return p;
}

/* "a -> b -> a" for a cycle message */
static void chain_text(const hx_chain *ch, int from, const char *last, char *buf, size_t len)
{
  size_t used = 0;
  buf[0] = '\0';
  for (int i = from; i < ch->n && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s -> ", ch->name[i]);
    used += w > 0 ? (size_t)w : 0;
  }
  if (used < len) {
    snprintf(buf + used, len - used, "%s", last);
  }
}

static hx_node *load_chain(hx_ld *ld, const char *path, hx_chain *ch, int from_src, int from_line);

/* the tree of the file a root's `base:` names, with the root laid over it */
static hx_node *load_base(hx_ld *ld, const char *path, hx_node *root, hx_chain *ch)
{
  int i = map_find(root, "base");
  hx_node *b = root->item[i];
  int bline = root->key_line[i];
  if (b->kind != HN_SCALAR || !b->text[0]) {
    return ld_err_key(ld, b->src, b->line, "base", "expected a file name"), NULL;
  }
  if (ch->n > HX_BASE_DEPTH) {
    return ld_err_key(ld, b->src, bline, "base", "more than %d nested bases", HX_BASE_DEPTH), NULL;
  }
  char *bpath = base_path(ld, path, b->text);
  hx_node *under = bpath ? load_chain(ld, bpath, ch, b->src, b->line) : NULL;
  if (!under) {
    return NULL;
  }
  map_remove(root, "base");
  return tree_merge(ld, under, root) < 0 ? NULL : under;
}

/* file -> tree with its bases merged under it; errors in reading a base are reported at `base:` */
static hx_node *load_chain(hx_ld *ld, const char *path, hx_chain *ch, int from_src, int from_line)
{
  size_t len = 0;
  char *text = read_file(path, &len);
  if (!text) {
    const char *why = strerror(errno);
    if (from_src < 0) {
      return ld_err_key(ld, ld_add_src(ld, path), 0, "(file)", "cannot read: %s", why), NULL;
    }
    return ld_err_key(ld, from_src, from_line, "base", "cannot read '%s': %s", path, why), NULL;
  }
  char *real = realpath(path, NULL);
  for (int i = 0; real && i < ch->n; i++) {
    if (ch->real[i] && strcmp(ch->real[i], real) == 0) {
      char cyc[HX_MSG_MAX / 2];
      chain_text(ch, i, path, cyc, sizeof(cyc));
      free(real);
      free(text);
      return ld_err_key(ld, from_src, from_line, "base", "cycle of bases: %s", cyc), NULL;
    }
  }
  int src = ld_add_src(ld, path);
  ch->name[ch->n] = src >= 0 ? ld->src[src] : path;
  ch->real[ch->n] = real;
  ch->n++;
  int empty = 0;
  hx_node *root = src >= 0 ? yaml_tree(ld, text, len, src, 0, "(syntax)", &empty) : NULL;
  free(text);
  if (!root && empty) {
    ld_err_key(ld, src, 1, "(root)", "expected a mapping, got an empty document");
  } else if (root && root->kind != HN_MAP) {
    ld_err_key(ld, root->src, root->line, "(root)", "expected a mapping");
    root = NULL;
  } else if (root && map_find(root, "base") >= 0) {
    root = load_base(ld, path, root, ch);
  }
  ch->n--;
  free(ch->real[ch->n]);
  return root;
}

/* one segment of a --set key: a name, or an index */
typedef struct {
  char name[HX_KEY_MAX];  /* the key (segments that are not indices) */
  int index;              /* the index (segments that are) */
  int is_index;           /* 1 for "[i]" */
} hx_seg;

/* split "a.b[2].c" into segments; returns the count, or -1 if malformed */
static int set_split(const char *key, size_t len, hx_seg *seg, int max)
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

/* lay a value at the place a --set key names (creating absent keys); `where` names it in messages */
static int set_place(hx_ld *ld, hx_node *root, const hx_seg *seg, int nseg, hx_node *val,
                     const char *where, int src, int line)
{
  hx_node *cur = root;
  for (int s = 0; s < nseg; s++) {
    hx_node **slot;
    int *kline = NULL;
    if (seg[s].is_index) {
      if (cur->kind != HN_SEQ) {
        return ld_err_key(ld, src, line, where, "cannot index: not a sequence");
      }
      if (seg[s].index >= cur->n) {
        return ld_err_key(ld, src, line, where, "index %d out of range (%d items)", seg[s].index, cur->n);
      }
      slot = &cur->item[seg[s].index];
    } else {
      if (cur->kind != HN_MAP) {
        return ld_err_key(ld, src, line, where, "cannot set '%s': its parent is not a mapping", seg[s].name);
      }
      int i = map_find(cur, seg[s].name);
      if (i < 0) {
        if (s + 1 < nseg && seg[s + 1].is_index) {
          return ld_err_key(ld, src, line, where, "cannot index '%s': no such key", seg[s].name);
        }
        // an absent key is added, with empty mappings on the way, so optional groups can be set
        hx_node *child = s == nseg - 1 ? val : node_new(ld, HN_MAP, src, line);
        char *k = ld_strndup(ld, seg[s].name, strlen(seg[s].name));
        if (!child || !k || node_append(ld, cur, k, line, child) < 0) {
          return -1;
        }
        i = cur->n - 1;
      }
      slot = &cur->item[i];
      kline = &cur->key_line[i];
    }
    if (s < nseg - 1) {
      cur = *slot;
      continue;
    }
    if (*slot != val) {
      // a mapping laid over a mapping merges, as a file over its base does; anything else replaces
      if (merges(*slot, val)) {
        if (tree_merge(ld, *slot, val) < 0) {
          return -1;
        }
      } else {
        *slot = val;
      }
    }
    if (kline) {
      *kline = line;
    }
  }
  return 0;
}

/* lay one KEY=VALUE setting (number k, 1-based) over the tree; its source is "--set", its line k */
static int set_apply(hx_ld *ld, hx_node *root, const char *set, int k)
{
  int src = ld_add_src(ld, "--set");
  if (src < 0) {
    return -1;
  }
  const char *eq = set ? strchr(set, '=') : NULL;
  if (!set) {
    return ld_err_key(ld, src, k, "(key)", "expected KEY=VALUE (got nothing)");
  }
  if (!eq) {
    return ld_err_key(ld, src, k, set, "expected KEY=VALUE (no '=')");
  }
  char where[HX_KEY_MAX];
  snprintf(where, sizeof(where), "%.*s", (int)(eq - set), set);
  hx_seg seg[32];
  int nseg = set_split(set, (size_t)(eq - set), seg, 32);
  if (nseg <= 0) {
    return ld_err_key(ld, src, k, where[0] ? where : "(empty)",
                      "malformed key: expected names joined by '.', each optionally followed by [index]");
  }
  int empty = 0;
  hx_node *val = yaml_tree(ld, eq + 1, strlen(eq + 1), src, k, where, &empty);
  if (!val && empty) {
    // "key=" is an empty (null) scalar, as "key:" is in a file
    if ((val = node_new(ld, HN_SCALAR, src, k))) {
      val->plain = 1;
      val->text = ld_strndup(ld, "", 0);
    }
  }
  if (!val || (val->kind == HN_SCALAR && !val->text)) {
    return -1;
  }
  return set_place(ld, root, seg, nseg, val, where, src, k);
}

/* ---------------------------------------------------------- scalar values */

/* what a node is, for "got ..." in messages */
static const char *node_what(const hx_node *n)
{
  return n->kind == HN_MAP ? "a mapping" : n->kind == HN_SEQ ? "a sequence" : "a scalar";
}

/* 1 if s is a YAML 1.2 core-schema decimal float or integer ([-+] digits [. digits] [e[-+]digits]) */
static int is_decimal(const char *s)
{
  const char *p = s + (*s == '-' || *s == '+');
  int digits = 0;
  while (*p >= '0' && *p <= '9') {
    p++, digits++;
  }
  if (*p == '.') {
    p++;
    while (*p >= '0' && *p <= '9') {
      p++, digits++;
    }
  }
  if (!digits) {
    return 0;
  }
  if (*p == 'e' || *p == 'E') {
    p++;
    p += *p == '-' || *p == '+';
    if (!(*p >= '0' && *p <= '9')) {
      return 0;
    }
    while (*p >= '0' && *p <= '9') {
      p++;
    }
  }
  return *p == '\0';
}

/* +1 / -1 for the YAML infinities (.inf, -.inf, +.Inf, ...), else 0 */
static int is_inf(const char *s)
{
  int sign = *s == '-' ? -1 : 1;
  s += *s == '-' || *s == '+';
  return strcmp(s, ".inf") == 0 || strcmp(s, ".Inf") == 0 || strcmp(s, ".INF") == 0 ? sign : 0;
}

/* a number from a plain scalar; infinities only if allow_inf */
static int val_number(hx_ld *ld, const hx_node *n, int allow_inf, double *v)
{
  if (n->kind != HN_SCALAR) {
    return ld_fail(ld, n, "expected a number, got %s", node_what(n));
  }
  if (!n->plain) {
    return ld_fail(ld, n, "expected a number, got the quoted string '%s'", n->text);
  }
  int inf = is_inf(n->text);
  if (inf) {
    if (!allow_inf) {
      return ld_fail(ld, n, "must be finite (got %s)", n->text);
    }
    *v = inf * INFINITY;
    return 0;
  }
  if (!is_decimal(n->text)) {
    return ld_fail(ld, n, "expected a number, got '%s'", n->text);
  }
  errno = 0;
  *v = strtod(n->text, NULL);
  if (!isfinite(*v)) {
    return ld_fail(ld, n, "number out of range (got %s)", n->text);
  }
  return 0;
}

/* an integer in [lo, hi] from a plain scalar */
static int val_integer(hx_ld *ld, const hx_node *n, long long lo, long long hi, long long *v)
{
  if (n->kind != HN_SCALAR) {
    return ld_fail(ld, n, "expected an integer, got %s", node_what(n));
  }
  const char *p = n->text + (n->text[0] == '-' || n->text[0] == '+');
  int ok = n->plain && *p;
  for (; ok && *p; p++) {
    ok = *p >= '0' && *p <= '9';
  }
  if (!ok) {
    return ld_fail(ld, n, "expected an integer, got '%s'", n->text);
  }
  errno = 0;
  *v = strtoll(n->text, NULL, 10);
  if (errno == ERANGE || *v < lo || *v > hi) {
    return ld_fail(ld, n, "integer out of range [%lld, %lld] (got %s)", lo, hi, n->text);
  }
  return 0;
}

/* true / false (YAML 1.2 core schema spellings) */
static int val_bool(hx_ld *ld, const hx_node *n, int *v)
{
  static const char *const t[] = {"true", "True", "TRUE"}, *const f[] = {"false", "False", "FALSE"};
  if (n->kind == HN_SCALAR && n->plain) {
    for (int i = 0; i < 3; i++) {
      if (strcmp(n->text, t[i]) == 0 || strcmp(n->text, f[i]) == 0) {
        *v = strcmp(n->text, t[i]) == 0;
        return 0;
      }
    }
  }
  return ld_fail(ld, n, "expected true or false, got %s%s%s", n->kind == HN_SCALAR ? "'" : "",
                 n->kind == HN_SCALAR ? n->text : node_what(n), n->kind == HN_SCALAR ? "'" : "");
}

/* a string of at most cap - 1 bytes */
static int val_string(hx_ld *ld, const hx_node *n, char *dst, size_t cap)
{
  if (n->kind != HN_SCALAR) {
    return ld_fail(ld, n, "expected a string, got %s", node_what(n));
  }
  if (strlen(n->text) >= cap) {
    return ld_fail(ld, n, "too long (at most %zu characters)", cap - 1);
  }
  snprintf(dst, cap, "%s", n->text);
  return 0;
}

/* the index of a name in a NULL-terminated list */
static int val_enum(hx_ld *ld, const hx_node *n, const char *const *names, int *v)
{
  if (n->kind == HN_SCALAR) {
    for (int i = 0; names[i]; i++) {
      if (strcmp(n->text, names[i]) == 0) {
        *v = i;
        return 0;
      }
    }
  }
  char valid[HX_MSG_MAX / 2] = "";
  size_t used = 0;
  for (int i = 0; names[i] && used < sizeof(valid); i++) {
    int w = snprintf(valid + used, sizeof(valid) - used, "%s%s", i ? ", " : "", names[i]);
    used += w > 0 ? (size_t)w : 0;
  }
  if (n->kind != HN_SCALAR) {
    return ld_fail(ld, n, "expected one of %s, got %s", valid, node_what(n));
  }
  return ld_fail(ld, n, "unknown value '%s' (valid: %s)", n->text, valid);
}

/* a sequence of exactly `count` numbers (count 0: 1..max numbers), each times scale */
static int val_numbers(hx_ld *ld, const hx_node *n, int count, int max, double scale, double *v)
{
  if (n->kind != HN_SEQ || (count && n->n != count) || (!count && (n->n < 1 || n->n > max))) {
    char range[32];
    snprintf(range, sizeof(range), count ? "%d" : "1 to %d", count ? count : max);
    if (n->kind == HN_SEQ) {
      return ld_fail(ld, n, "expected a list of %s numbers, got %d", range, n->n);
    }
    return ld_fail(ld, n, "expected a list of %s numbers, got %s", range, node_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    size_t mark = key_push_index(ld, i);
    int rc = val_number(ld, n->item[i], 0, &v[i]);
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    v[i] *= scale;
  }
  return 0;
}

/* a 3x3 matrix: three principal moments [a, b, c], or three rows of three */
static int val_mat3(hx_ld *ld, const hx_node *n, double m[9])
{
  hx_m3_zero(m);
  if (n->kind == HN_SEQ && n->n == 3 && n->item[0]->kind == HN_SCALAR) {
    double d[3];
    if (val_numbers(ld, n, 3, 3, 1, d) < 0) {
      return -1;
    }
    m[0] = d[0], m[4] = d[1], m[8] = d[2];
    return 0;
  }
  if (n->kind != HN_SEQ || n->n != 3) {
    return ld_fail(ld, n, "expected [Jxx, Jyy, Jzz] or three rows [[..], [..], [..]]");
  }
  for (int r = 0; r < 3; r++) {
    size_t mark = key_push_index(ld, r);
    int rc = val_numbers(ld, n->item[r], 3, 3, 1, m + 3 * r);
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return 0;
}

/* ------------------------------------------------------ the schema tables */

typedef enum {
  FT_NUM = 0,   /* double */
  FT_ANG,       /* double; degrees in the file, radians stored */
  FT_VAL,       /* double in the unit of the trajectory being read (ld->vscale) */
  FT_INT,       /* int */
  FT_UINT,      /* unsigned */
  FT_BOOL,      /* int, 0 or 1 */
  FT_STR,       /* char[cap] */
  FT_ENUM,      /* int, index in `names` */
  FT_VEC3,      /* double[3] */
  FT_ANG3,      /* double[3]; degrees in the file */
  FT_EULER,     /* double[9] rotation matrix from [roll, pitch, yaw] in degrees (ZYX) */
  FT_MAT3,      /* double[9] (val_mat3) */
  FT_SIZE,      /* double[3] from 1..3 numbers */
  FT_RANGE,     /* two adjacent doubles [lo, hi], degrees in the file, lo < hi */
  FT_POINTS,    /* hx_traj t[], v[] and n from [[t, value], ...]; the table's base is the hx_traj */
  FT_SUB,       /* a mapping read with table `sub` at base + off */
  FT_LIST,      /* a sequence described by `list` */
  FT_TRAJ,      /* hx_traj, values in metres */
  FT_TRAJ_ANG,  /* hx_traj, values in degrees */
  FT_CUSTOM     /* read by `custom` */
} hx_ftype;

typedef enum { CK_NONE = 0, CK_POS, CK_NONNEG, CK_GE1, CK_INF } hx_fcheck;

typedef struct hx_table hx_table;
typedef struct hx_list hx_list;

typedef struct {
  const char *key;            /* key in the file */
  hx_ftype type;              /* how the value is read and stored */
  size_t off;                 /* where it goes, bytes from the table's base */
  int req;                    /* 1: the key must be present */
  double def;                 /* default of an absent number (file units) / int / bool / enum */
  hx_fcheck check;            /* range rule of a number or integer */
  size_t cap;                 /* FT_STR: size of the char array */
  const char *defs;           /* FT_STR: default */
  const char *const *names;   /* FT_ENUM: valid names, NULL-terminated */
  const hx_table *sub;        /* FT_SUB: the mapping's fields */
  const hx_list *list;        /* FT_LIST: the sequence's layout */
  int (*custom)(hx_ld *ld, hx_node *n, const hx_node *parent, void *base); /* FT_CUSTOM */
} hx_field;

struct hx_table {
  const hx_field *f;          /* fields, in reading order */
  int n;                      /* how many */
  const char *what;           /* names the mapping in "unknown key" messages (NULL: plain) */
  /* cross-field rules, after every field is read; map may be NULL (absent, defaults) */
  int (*check)(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base);
};

struct hx_list {
  const hx_table *elem;       /* fields of one element */
  size_t size;                /* bytes of one stored element */
  int min, max;               /* element count range */
  size_t arr_off;             /* first element, bytes from the base */
  size_t count_off;           /* int count, bytes from the base */
  void (*store)(void *base, int i, const void *elem); /* NULL: elements are read in place */
};

#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define TABLE(f, what, check) {(f), NELEM(f), (what), (check)}
/* a required field / an optional one with its default */
#define REQ(k, t, S, m, ck, ...) \
  {.key = (k), .type = (t), .off = offsetof(S, m), .req = 1, .check = (ck), __VA_ARGS__}
#define OPT(k, t, S, m, ck, d, ...) \
  {.key = (k), .type = (t), .off = offsetof(S, m), .def = (d), .check = (ck), __VA_ARGS__}

static int read_map(hx_ld *ld, hx_node *map, const hx_node *parent, const hx_table *tab, void *base);

/* apply a range rule to a number (v in file units) */
static int check_num(hx_ld *ld, const hx_node *n, hx_fcheck ck, double v)
{
  if ((ck == CK_POS && !(v > 0)) || (ck == CK_NONNEG && !(v >= 0)) || (ck == CK_GE1 && !(v >= 1))) {
    return ld_fail(ld, n, "must be %s (got %g)", ck == CK_POS ? "> 0" : ck == CK_NONNEG ? ">= 0" : ">= 1", v);
  }
  return 0;
}

/* a number field: read, range-checked in file units, scaled and stored */
static int read_num(hx_ld *ld, const hx_field *f, const hx_node *n, double *dst)
{
  double v = f->def;
  if (n && val_number(ld, n, f->check == CK_INF, &v) < 0) {
    return -1;
  }
  if (n && check_num(ld, n, f->check, v) < 0) {
    return -1;
  }
  *dst = f->type == FT_ANG ? hx_deg2rad(v) : f->type == FT_VAL ? v * ld->vscale : v;
  return 0;
}

/* an integer field */
static int read_int(hx_ld *ld, const hx_field *f, const hx_node *n, void *dst)
{
  long long v = (long long)f->def;
  long long lo = f->type == FT_UINT ? 0 : INT_MIN, hi = f->type == FT_UINT ? UINT_MAX : INT_MAX;
  if (n && val_integer(ld, n, lo, hi, &v) < 0) {
    return -1;
  }
  if (n && check_num(ld, n, f->check, (double)v) < 0) {
    return -1;
  }
  if (f->type == FT_UINT) {
    *(unsigned *)dst = (unsigned)v;
  } else {
    *(int *)dst = (int)v;
  }
  return 0;
}

/* [lo, hi] in degrees to two adjacent doubles in radians */
static int read_range(hx_ld *ld, const hx_node *n, double *dst)
{
  double v[2];
  if (val_numbers(ld, n, 2, 2, 1, v) < 0) {
    return -1;
  }
  if (!(v[0] < v[1])) {
    return ld_fail(ld, n, "must be [min, max] with min < max (got [%g, %g])", v[0], v[1]);
  }
  dst[0] = hx_deg2rad(v[0]);
  dst[1] = hx_deg2rad(v[1]);
  return 0;
}

/* [[t, value], ...] into a trajectory's points */
static int read_points(hx_ld *ld, const hx_node *n, hx_traj *tr)
{
  if (n->kind != HN_SEQ || n->n < 1 || n->n > HX_TRAJ_MAX_POINTS) {
    return ld_fail(ld, n, "expected a list of 1 to %d points [t, value]", HX_TRAJ_MAX_POINTS);
  }
  for (int i = 0; i < n->n; i++) {
    double p[2];
    size_t mark = key_push_index(ld, i);
    int rc = val_numbers(ld, n->item[i], 2, 2, 1, p);
    if (rc == 0 && i > 0 && !(p[0] > tr->t[i - 1])) {
      rc = ld_fail(ld, n->item[i], "times must increase (%g s after %g s)", p[0], tr->t[i - 1]);
    }
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    tr->t[i] = p[0];
    tr->v[i] = p[1] * ld->vscale;
  }
  tr->n = n->n;
  return 0;
}

static int read_traj(hx_ld *ld, hx_node *n, const hx_node *parent, hx_traj *tr, double vscale);
static int read_list(hx_ld *ld, hx_node *n, const hx_list *ls, void *base);

/* the vector-like fields */
static int read_array(hx_ld *ld, const hx_field *f, const hx_node *n, void *dst)
{
  double *d = dst;
  switch (f->type) {
  case FT_VEC3:
  case FT_ANG3:
    if (!n) {
      hx_v3_zero(d);
      return 0;
    }
    return val_numbers(ld, n, 3, 3, f->type == FT_ANG3 ? hx_deg2rad(1) : 1, d);
  case FT_EULER: {
    double e[3] = {0, 0, 0};
    if (n && val_numbers(ld, n, 3, 3, hx_deg2rad(1), e) < 0) {
      return -1;
    }
    hx_m3_from_euler(d, e[0], e[1], e[2]);
    return 0;
  }
  case FT_MAT3:
    hx_m3_zero(d);
    return n ? val_mat3(ld, n, d) : 0;
  case FT_SIZE:
    hx_v3_zero(d);
    return n ? val_numbers(ld, n, 0, 3, 1, d) : 0;
  default:
    return ld_fail(ld, n, "internal: not an array field");
  }
}

/* one field from its node (NULL: absent, take the default) */
static int read_field(hx_ld *ld, const hx_field *f, hx_node *n, const hx_node *parent, void *base)
{
  void *dst = (char *)base + f->off;
  switch (f->type) {
  case FT_NUM:
  case FT_ANG:
  case FT_VAL:
    return read_num(ld, f, n, dst);
  case FT_INT:
  case FT_UINT:
    return read_int(ld, f, n, dst);
  case FT_BOOL:
    *(int *)dst = (int)f->def;
    return n ? val_bool(ld, n, dst) : 0;
  case FT_STR:
    if (!n) {
      snprintf(dst, f->cap, "%s", f->defs ? f->defs : "");
      return 0;
    }
    return val_string(ld, n, dst, f->cap);
  case FT_ENUM:
    *(int *)dst = (int)f->def;
    return n ? val_enum(ld, n, f->names, dst) : 0;
  case FT_RANGE:
    return read_range(ld, n, dst);
  case FT_POINTS:
    return read_points(ld, n, base);   // t[], v[] and n together: the base is the hx_traj
  case FT_SUB:
    return read_map(ld, n, parent, f->sub, dst);
  case FT_LIST:
    return n ? read_list(ld, n, f->list, base) : 0;
  case FT_TRAJ:
  case FT_TRAJ_ANG:
    return read_traj(ld, n, parent, dst, f->type == FT_TRAJ_ANG ? hx_deg2rad(1) : 1);
  case FT_CUSTOM:
    return f->custom(ld, n, parent, dst);
  default:
    return read_array(ld, f, n, dst);
  }
}

/* "unknown key" unless every key of the mapping is in the table */
static int check_keys(hx_ld *ld, const hx_node *map, const hx_table *tab)
{
  for (int i = 0; i < map->n; i++) {
    int known = 0;
    for (int j = 0; j < tab->n && !known; j++) {
      known = strcmp(map->key[i], tab->f[j].key) == 0;
    }
    if (known) {
      continue;
    }
    char valid[HX_MSG_MAX / 2] = "";
    size_t used = 0;
    for (int j = 0; j < tab->n && used < sizeof(valid); j++) {
      int w = snprintf(valid + used, sizeof(valid) - used, "%s%s", j ? ", " : "", tab->f[j].key);
      used += w > 0 ? (size_t)w : 0;
    }
    size_t mark = key_push(ld, map->key[i]);
    ld_err_key(ld, map->item[i]->src, map->key_line[i], ld->key, "unknown key%s%s (valid keys: %s)",
               tab->what ? " for " : "", tab->what ? tab->what : "", valid);
    key_pop(ld, mark);
    return -1;
  }
  return 0;
}

/* a mapping through its table; map NULL: absent (defaults, and missing keys reported at parent) */
static int read_map(hx_ld *ld, hx_node *map, const hx_node *parent, const hx_table *tab, void *base)
{
  if (map && map->kind != HN_MAP) {
    return ld_fail(ld, map, "expected a mapping, got %s", node_what(map));
  }
  if (map && check_keys(ld, map, tab) < 0) {
    return -1;
  }
  const hx_node *at = map ? map : parent;
  for (int j = 0; j < tab->n; j++) {
    const hx_field *f = &tab->f[j];
    hx_node *n = map_get(map, f->key);
    size_t mark = key_push(ld, f->key);
    int rc = !n && f->req ? ld_fail(ld, at, "missing key") : read_field(ld, f, n, at, base);
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return tab->check ? tab->check(ld, map, parent, base) : 0;
}

/* a sequence of table-described elements */
static int read_list(hx_ld *ld, hx_node *n, const hx_list *ls, void *base)
{
  if (n->kind != HN_SEQ) {
    return ld_fail(ld, n, "expected a sequence, got %s", node_what(n));
  }
  if (n->n < ls->min || n->n > ls->max) {
    return ld_fail(ld, n, "expected %d to %d items, got %d", ls->min, ls->max, n->n);
  }
  max_align_t tmp[64];   // one element of a list with a store function
  _Static_assert(sizeof(tmp) >= sizeof(hx_body_cfg), "list element scratch");
  for (int i = 0; i < n->n; i++) {
    void *elem = ls->store ? (void *)tmp : (char *)base + ls->arr_off + (size_t)i * ls->size;
    memset(elem, 0, ls->size);
    size_t mark = key_push_index(ld, i);
    int rc = read_map(ld, n->item[i], n, ls->elem, elem);
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    if (ls->store) {
      ls->store(base, i, elem);
    }
  }
  *(int *)((char *)base + ls->count_off) = n->n;
  return 0;
}

/* the node of key `key` in map, or the map (or parent) itself where the key is absent */
static const hx_node *at_key(const hx_node *map, const hx_node *parent, const char *key)
{
  const hx_node *n = map_get(map, key);
  return n ? n : map ? map : parent;
}

/* ------------------------------------------------------------ trajectories */

static const char *const traj_names[] = {"const", "sine", "steps", "waypoints", "random", NULL};

/* random: hi > lo */
static int check_traj(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  hx_traj *tr = base;
  if (tr->kind == HX_TRAJ_RANDOM && !(tr->hi > tr->lo)) {
    size_t mark = key_push(ld, "hi");
    ld_fail(ld, at_key(map, parent, "hi"), "must be > lo");
    key_pop(ld, mark);
    return -1;
  }
  return 0;
}

#define TKIND REQ("kind", FT_ENUM, hx_traj, kind, CK_NONE, .names = traj_names)
#define TT0 OPT("t0", FT_NUM, hx_traj, t0, CK_NONNEG, 0)
static const hx_field traj_const_f[] = {
  TKIND, REQ("value", FT_VAL, hx_traj, offset, CK_NONE), TT0,
};
static const hx_field traj_sine_f[] = {
  TKIND, REQ("offset", FT_VAL, hx_traj, offset, CK_NONE),
  REQ("amplitude", FT_VAL, hx_traj, amplitude, CK_NONE), REQ("freq", FT_NUM, hx_traj, freq, CK_NONNEG),
  OPT("phase", FT_ANG, hx_traj, phase, CK_NONE, 0), TT0,
};
static const hx_field traj_steps_f[] = {
  TKIND, REQ("points", FT_POINTS, hx_traj, n, CK_NONE),
  OPT("rise", FT_NUM, hx_traj, rise, CK_NONNEG, 0), TT0,
};
static const hx_field traj_waypoints_f[] = {
  TKIND, REQ("points", FT_POINTS, hx_traj, n, CK_NONE), TT0,
};
static const hx_field traj_random_f[] = {
  TKIND, REQ("lo", FT_VAL, hx_traj, lo, CK_NONE), REQ("hi", FT_VAL, hx_traj, hi, CK_NONE),
  REQ("freq", FT_NUM, hx_traj, freq, CK_POS), REQ("seed", FT_UINT, hx_traj, seed, CK_NONE), TT0,
};
/* indexed by hx_traj_kind */
static const hx_table traj_tabs[] = {
  TABLE(traj_const_f, "a const trajectory", check_traj),
  TABLE(traj_sine_f, "a sine trajectory", check_traj),
  TABLE(traj_steps_f, "a steps trajectory", check_traj),
  TABLE(traj_waypoints_f, "a waypoints trajectory", check_traj),
  TABLE(traj_random_f, "a random trajectory", check_traj),
};

/* a trajectory: a bare number (constant) or a mapping with `kind`; values times vscale */
static int read_traj(hx_ld *ld, hx_node *n, const hx_node *parent, hx_traj *tr, double vscale)
{
  memset(tr, 0, sizeof(*tr));
  if (!n) {
    return ld_fail(ld, parent, "missing key");
  }
  double saved = ld->vscale;
  ld->vscale = vscale;
  int rc;
  if (n->kind == HN_SCALAR) {
    // shorthand: `altitude: 10` is {kind: const, value: 10}
    rc = val_number(ld, n, 0, &tr->offset);
    tr->offset *= vscale;
    tr->kind = HX_TRAJ_CONST;
  } else if (n->kind != HN_MAP) {
    rc = ld_fail(ld, n, "expected a trajectory (a number, or a mapping with kind), got %s", node_what(n));
  } else {
    hx_node *kn = map_get(n, "kind");
    int kind = 0;
    size_t mark = key_push(ld, "kind");
    rc = !kn ? ld_fail(ld, n, "missing key") : val_enum(ld, kn, traj_names, &kind);
    key_pop(ld, mark);
    rc = rc < 0 ? -1 : read_map(ld, n, parent, &traj_tabs[kind], tr);
  }
  ld->vscale = saved;
  if (rc == 0) {
    hx_traj_prepare(tr);
  }
  return rc;
}

/* ------------------------------------------------------- airframe and arm */

static const char *const shape_names[] = {"point", "box", "cylinder", "sphere", "inertia", NULL};

/* a message naming `key` under the current key, located at that key's node (or the map) */
__attribute__((format(printf, 5, 6)))
static int fail_key(hx_ld *ld, const hx_node *map, const hx_node *parent, const char *key, const char *fmt, ...)
{
  size_t mark = key_push(ld, key);
  const hx_node *at = at_key(map, parent, key);
  va_list ap;
  va_start(ap, fmt);
  ld_msg(ld, at->src, at->line, ld->key, fmt, ap);
  va_end(ap);
  key_pop(ld, mark);
  return -1;
}

/* an inertia matrix is symmetric and positive definite */
static int check_inertia(hx_ld *ld, const hx_node *map, const hx_node *parent, const double J[9])
{
  double asym = hx_m3_asymmetry(J);
  if (asym > HX_ASYM_TOL) {
    return fail_key(ld, map, parent, "inertia", "must be symmetric (asymmetry %g)", asym);
  }
  if (!hx_m3_is_spd(J)) {
    return fail_key(ld, map, parent, "inertia", "must be positive definite");
  }
  return 0;
}

/* shape, size and inertia of a solid agree: size for box/cylinder/sphere, inertia for `inertia` */
static int check_solid(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  static const int nsize[] = {0, 3, 2, 1, 0};
  static const char *const need[] = {"", "[x, y, z]", "[radius, length]", "[radius]", ""};
  hx_body_cfg *b = base;
  const hx_node *sz = map_get(map, "size");
  if (nsize[b->shape] == 0 && sz) {
    return fail_key(ld, map, parent, "size", "not used by shape %s", shape_names[b->shape]);
  }
  if (nsize[b->shape] && !sz) {
    return fail_key(ld, map, parent, "size", "missing key (shape %s needs size: %s)",
                    shape_names[b->shape], need[b->shape]);
  }
  if (nsize[b->shape] && sz->n != nsize[b->shape]) {
    return fail_key(ld, map, parent, "size", "shape %s needs size: %s (got %d numbers)",
                    shape_names[b->shape], need[b->shape], sz->n);
  }
  for (int i = 0; i < nsize[b->shape]; i++) {
    if (!(b->size[i] > 0)) {
      return fail_key(ld, map, parent, "size", "every dimension must be > 0 (got %g)", b->size[i]);
    }
  }
  int has_j = map_get(map, "inertia") != NULL;
  if (b->shape == HX_SHAPE_INERTIA && !has_j) {
    return fail_key(ld, map, parent, "inertia", "missing key (shape inertia needs it)");
  }
  if (b->shape != HX_SHAPE_INERTIA && has_j) {
    return fail_key(ld, map, parent, "inertia", "only used with shape inertia (shape is %s)",
                    shape_names[b->shape]);
  }
  return b->shape == HX_SHAPE_INERTIA ? check_inertia(ld, map, parent, b->inertia) : 0;
}

#define SOLID_FIELDS \
  REQ("mass", FT_NUM, hx_body_cfg, mass, CK_POS), \
  REQ("shape", FT_ENUM, hx_body_cfg, shape, CK_NONE, .names = shape_names), \
  OPT("size", FT_SIZE, hx_body_cfg, size, CK_NONE, 0), \
  OPT("inertia", FT_MAT3, hx_body_cfg, inertia, CK_NONE, 0)

static const hx_field airframe_f[] = {SOLID_FIELDS};
static const hx_table airframe_tab = TABLE(airframe_f, NULL, check_solid);

/* the airframe: mass and a solid (or an explicit inertia) about O */
static int read_airframe(hx_ld *ld, hx_node *n, const hx_node *parent, void *base)
{
  hx_arm_cfg *arm = base;
  hx_body_cfg b;
  memset(&b, 0, sizeof(b));
  if (!n) {
    return ld_fail(ld, parent, "missing key");
  }
  if (read_map(ld, n, parent, &airframe_tab, &b) < 0) {
    return -1;
  }
  if (b.shape == HX_SHAPE_POINT) {
    return fail_key(ld, n, parent, "shape", "the airframe needs an inertia: a box, cylinder, sphere or inertia");
  }
  arm->airframe_mass = b.mass;
  if (b.shape == HX_SHAPE_INERTIA) {
    hx_m3_copy(arm->airframe_inertia, b.inertia);
  } else {
    hx_shape_inertia(arm->airframe_inertia, b.shape, b.size, b.mass);
  }
  return 0;
}

/* a joint's axis is not zero (it is normalised) */
static int check_joint(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  hx_joint_cfg *j = base;
  double len = hx_v3_norm(j->axis);
  if (!(len > 0)) {
    return fail_key(ld, map, parent, "axis", "must not be zero");
  }
  hx_v3_scale(j->axis, j->axis, 1 / len);
  if (!j->name[0]) {
    return fail_key(ld, map, parent, "name", "must not be empty");
  }
  return 0;
}

static const hx_field joint_f[] = {
  REQ("name", FT_STR, hx_joint_cfg, name, CK_NONE, .cap = HX_NAME_MAX),
  REQ("origin", FT_VEC3, hx_joint_cfg, origin, CK_NONE),
  REQ("axis", FT_VEC3, hx_joint_cfg, axis, CK_NONE),
  REQ("limits", FT_RANGE, hx_joint_cfg, q_min, CK_NONE),
};
_Static_assert(offsetof(hx_joint_cfg, q_max) == offsetof(hx_joint_cfg, q_min) + sizeof(double),
               "FT_RANGE stores two adjacent doubles");
static const hx_table joint_tab = TABLE(joint_f, NULL, check_joint);

static const hx_field body_f[] = {
  REQ("name", FT_STR, hx_body_cfg, name, CK_NONE, .cap = HX_NAME_MAX),
  REQ("frame", FT_INT, hx_body_cfg, frame, CK_NONNEG),
  REQ("pos", FT_VEC3, hx_body_cfg, pos, CK_NONE),
  OPT("rot", FT_EULER, hx_body_cfg, rot, CK_NONE, 0),
  SOLID_FIELDS,
};
static const hx_table body_tab = TABLE(body_f, NULL, check_solid);

static const hx_list joints_list = {&joint_tab, sizeof(hx_joint_cfg), 0, HX_MAX_JOINTS,
                                    offsetof(hx_arm_cfg, joint), offsetof(hx_arm_cfg, n_joints), NULL};
static const hx_list bodies_list = {&body_tab, sizeof(hx_body_cfg), 0, HX_MAX_BODIES,
                                    offsetof(hx_arm_cfg, body), offsetof(hx_arm_cfg, n_bodies), NULL};

/* distinct joint names; every body rides on an existing frame; then derive the shape inertias */
static int check_arm(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  hx_arm_cfg *arm = base;
  const hx_node *joints = map_get(map, "joints"), *bodies = map_get(map, "bodies");
  for (int i = 0; i < arm->n_joints; i++) {
    for (int k = 0; k < i; k++) {
      if (strcmp(arm->joint[i].name, arm->joint[k].name) == 0) {
        size_t mark = key_push(ld, "joints");
        key_push_index(ld, i);
        fail_key(ld, joints->item[i], joints, "name", "duplicate joint name '%s'", arm->joint[i].name);
        key_pop(ld, mark);
        return -1;
      }
    }
  }
  for (int i = 0; i < arm->n_bodies; i++) {
    if (arm->body[i].frame > arm->n_joints) {
      size_t mark = key_push(ld, "bodies");
      key_push_index(ld, i);
      fail_key(ld, bodies->item[i], bodies, "frame", "must be 0 (the airframe) to %d (after the last joint), got %d",
               arm->n_joints, arm->body[i].frame);
      key_pop(ld, mark);
      return -1;
    }
  }
  (void)parent;
  hx_arm_derive(arm);
  return 0;
}

static const hx_field arm_f[] = {
  REQ("joints", FT_LIST, hx_arm_cfg, joint, CK_NONE, .list = &joints_list),
  REQ("bodies", FT_LIST, hx_arm_cfg, body, CK_NONE, .list = &bodies_list),
};
static const hx_table arm_tab = TABLE(arm_f, NULL, check_arm);

/* ------------------------------------------------------------------ plant */

static const char *const coupling_names[] = {"full", "quasi-static", "none", NULL};
static const char *const hold_names[] = {"exact", "zoh", "foh", NULL};

/* one rotor of the geometry list, before it is stored in the parallel arrays */
typedef struct {
  double angle;  /* rad */
  int spin;      /* +1 / -1 */
} hx_rotor_entry;

/* spin is +1 or -1 */
static int check_rotor_pos(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  const hx_rotor_entry *r = base;
  if (r->spin != 1 && r->spin != -1) {
    return fail_key(ld, map, parent, "spin", "must be +1 or -1 (got %d)", r->spin);
  }
  return 0;
}

/* store one rotor of the list in hx_rotor_cfg's arrays */
static void store_rotor(void *base, int i, const void *elem)
{
  hx_rotor_cfg *rc = base;
  const hx_rotor_entry *r = elem;
  rc->angle[i] = r->angle;
  rc->spin[i] = r->spin;
}

static const hx_field rotor_pos_f[] = {
  REQ("angle", FT_ANG, hx_rotor_entry, angle, CK_NONE),
  REQ("spin", FT_INT, hx_rotor_entry, spin, CK_NONE),
};
static const hx_table rotor_pos_tab = TABLE(rotor_pos_f, NULL, check_rotor_pos);
static const hx_list rotors_list = {&rotor_pos_tab, sizeof(hx_rotor_entry), 3, HX_MAX_ROTORS, 0,
                                    offsetof(hx_rotor_cfg, n), store_rotor};

/* rotor limits: omega_min < omega_max */
static int check_rotors(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  const hx_rotor_cfg *r = base;
  if (!(r->omega_max > r->omega_min)) {
    return fail_key(ld, map, parent, "omega_max", "must be > omega_min (got %g <= %g)", r->omega_max,
                    r->omega_min);
  }
  return 0;
}

static const hx_field rotors_f[] = {
  REQ("geometry", FT_LIST, hx_rotor_cfg, angle, CK_NONE, .list = &rotors_list),
  REQ("arm_length", FT_NUM, hx_rotor_cfg, arm_length, CK_POS),
  REQ("z", FT_NUM, hx_rotor_cfg, z, CK_NONE),
  REQ("rho", FT_NUM, hx_rotor_cfg, rho, CK_POS),
  REQ("c_t", FT_NUM, hx_rotor_cfg, c_t, CK_POS),
  REQ("c_q", FT_NUM, hx_rotor_cfg, c_q, CK_POS),
  REQ("disc_area", FT_NUM, hx_rotor_cfg, disc_area, CK_POS),
  REQ("radius", FT_NUM, hx_rotor_cfg, radius, CK_POS),
  REQ("omega_min", FT_NUM, hx_rotor_cfg, omega_min, CK_NONNEG),
  REQ("omega_max", FT_NUM, hx_rotor_cfg, omega_max, CK_POS),
  REQ("tau_m", FT_NUM, hx_rotor_cfg, tau_m, CK_NONNEG),
};
static const hx_table rotors_tab = TABLE(rotors_f, NULL, check_rotors);

static const hx_field plant_f[] = {
  REQ("rotors", FT_SUB, hx_plant_cfg, rotor, CK_NONE, .sub = &rotors_tab),
  REQ("gravity", FT_NUM, hx_plant_cfg, gravity, CK_NONNEG),
  REQ("k_t", FT_NUM, hx_plant_cfg, k_t, CK_NONNEG),
  REQ("k_r", FT_NUM, hx_plant_cfg, k_r, CK_NONNEG),
  REQ("wind", FT_VEC3, hx_plant_cfg, wind, CK_NONE),
  OPT("coupling", FT_ENUM, hx_plant_cfg, coupling, CK_NONE, HX_COUPLING_FULL, .names = coupling_names),
  OPT("arm_hold", FT_ENUM, hx_plant_cfg, arm_hold, CK_NONE, HX_HOLD_EXACT, .names = hold_names),
};
static const hx_table plant_tab = TABLE(plant_f, NULL, NULL);

static const char *const integ_names[] = {"cvode", "rk2", "rk4", NULL};
static const hx_field integ_f[] = {
  REQ("kind", FT_ENUM, hx_integ_cfg, kind, CK_NONE, .names = integ_names),
  OPT("rtol", FT_NUM, hx_integ_cfg, rtol, CK_POS, 1e-8),
  OPT("atol", FT_NUM, hx_integ_cfg, atol, CK_POS, 1e-10),
  OPT("max_steps", FT_INT, hx_integ_cfg, max_steps, CK_GE1, 10000),
  OPT("substeps", FT_INT, hx_integ_cfg, substeps, CK_GE1, 1),
};
static const hx_table integ_tab = TABLE(integ_f, NULL, NULL);

/* --------------------------------------------------- run, motion, control */

/* duration is a whole number of steps of dt */
static int check_run(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  hx_scenario *sc = base;
  double r = sc->duration / sc->dt;
  if (!(r < 1e15)) {
    return fail_key(ld, map, parent, "duration", "too many steps of dt (%g)", r);
  }
  double steps = round(r);
  if (fabs(r - steps) > HX_STEPS_TOL * (steps > 1 ? steps : 1)) {
    return fail_key(ld, map, parent, "duration", "must be a multiple of dt = %g s (got %g s = %.6g steps)",
                    sc->dt, sc->duration, r);
  }
  sc->steps = (long)steps;
  return 0;
}

static const hx_field run_f[] = {
  REQ("dt", FT_NUM, hx_scenario, dt, CK_POS),
  REQ("duration", FT_NUM, hx_scenario, duration, CK_POS),
  REQ("log_every", FT_INT, hx_scenario, log_every, CK_GE1),
  OPT("seed", FT_UINT, hx_scenario, seed, CK_NONE, 1),
};
static const hx_table run_tab = TABLE(run_f, NULL, check_run);

/* a joint trajectory stays within its joint's limits over the run */
static int check_motion_limits(hx_ld *ld, const hx_node *n, const hx_scenario *sc, int j)
{
  const hx_joint_cfg *jc = &sc->arm.joint[j];
  double lo, hi;
  hx_traj_bounds(&sc->joint[j], 0, sc->duration, &lo, &hi);
  if (lo < jc->q_min - HX_LIMIT_TOL || hi > jc->q_max + HX_LIMIT_TOL) {
    return ld_fail(ld, n, "range [%.6g, %.6g] deg over [0, %g] s leaves the limits [%.6g, %.6g] deg of joint '%s'",
                   hx_rad2deg(lo), hx_rad2deg(hi), sc->duration, hx_rad2deg(jc->q_min),
                   hx_rad2deg(jc->q_max), jc->name);
  }
  return 0;
}

/* motion: one trajectory per joint, keyed by joint name, degrees */
static int read_motion(hx_ld *ld, hx_node *n, const hx_node *parent, void *base)
{
  hx_scenario *sc = base;
  if (!n) {
    return sc->arm.n_joints ? ld_fail(ld, parent, "missing key") : 0;
  }
  if (n->kind != HN_MAP) {
    return ld_fail(ld, n, "expected a mapping of joint name to trajectory, got %s", node_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    int found = 0;
    for (int j = 0; j < sc->arm.n_joints && !found; j++) {
      found = strcmp(n->key[i], sc->arm.joint[j].name) == 0;
    }
    if (!found) {
      size_t mark = key_push(ld, n->key[i]);
      ld_err_key(ld, n->item[i]->src, n->key_line[i], ld->key, "no joint of that name in arm.joints");
      key_pop(ld, mark);
      return -1;
    }
  }
  for (int j = 0; j < sc->arm.n_joints; j++) {
    hx_node *t = map_get(n, sc->arm.joint[j].name);
    size_t mark = key_push(ld, sc->arm.joint[j].name);
    int rc = read_traj(ld, t, n, &sc->joint[j], hx_deg2rad(1));
    rc = rc < 0 ? -1 : check_motion_limits(ld, t, sc, j);
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return 0;
}

/* ------------------------------------------------------------ cascade */

/* a cascade key's value as numbers: a bool (for a bool key), a number, a list of numbers or a
 * list of rows of numbers; returns the count, or -1 with a message */
static int cascade_numbers(hx_ld *ld, const hx_node *n, const hx_cascade_key *k, double *v)
{
  int b = 0, count = 0;
  if (n->kind == HN_SCALAR && k->kind == HX_CKEY_BOOL) {
    return val_bool(ld, n, &b) < 0 ? -1 : (v[0] = b, 1);
  }
  if (n->kind == HN_SCALAR) {
    return val_number(ld, n, 0, v) < 0 ? -1 : 1;
  }
  if (n->kind != HN_SEQ || n->n == 0) {
    return ld_fail(ld, n, "expected a number or a list of numbers, got %s", node_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    const hx_node *row = n->item[i];
    int cells = row->kind == HN_SEQ ? row->n : 1;
    size_t mark = key_push_index(ld, i);
    int rc = count + cells > HX_CASC_MAX_VALUES ? ld_fail(ld, row, "more than %d numbers", HX_CASC_MAX_VALUES) : 0;
    for (int j = 0; rc == 0 && j < cells; j++) {
      rc = val_number(ld, row->kind == HN_SEQ ? row->item[j] : row, 0, &v[count++]);
    }
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return count;
}

/* cascade: the cascade controller's settings (docs/controllers.md), each key checked here and
 * kept as given; hx_cascade_apply_scenario lays them over the gains derived from the vehicle */
static int read_cascade(hx_ld *ld, hx_node *n, const hx_node *parent, void *base)
{
  hx_scenario *sc = base;
  (void)parent;
  sc->n_cascade = 0;
  if (!n) {
    return 0;
  }
  if (n->kind != HN_MAP) {
    return ld_fail(ld, n, "expected a mapping, got %s", node_what(n));
  }
  if (n->n > HX_CASC_MAX_SETTINGS) {
    return ld_fail(ld, n, "more than %d keys", HX_CASC_MAX_SETTINGS);
  }
  for (int i = 0; i < n->n; i++) {
    const hx_cascade_key *k = hx_cascade_key_find(n->key[i]);
    hx_cascade_setting *set = &sc->cascade[i];
    size_t mark = key_push(ld, n->key[i]);
    int rc = 0;
    char msg[HX_MSG_MAX / 2];
    if (!k) {
      hx_cascade_key_list(msg, sizeof(msg));
      rc = ld_err_key(ld, n->item[i]->src, n->key_line[i], ld->key, "unknown key (valid keys: %s)", msg);
    } else if ((set->nv = cascade_numbers(ld, n->item[i], k, set->v)) < 0) {
      rc = -1;
    } else if (hx_cascade_key_check(k, set->v, set->nv, msg, sizeof(msg)) != 0) {
      rc = ld_fail(ld, n->item[i], "%s", msg);
    }
    key_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    snprintf(set->key, sizeof(set->key), "%s", k->name);
    set->line = n->key_line[i];
    sc->n_cascade = i + 1;
  }
  return 0;
}

/* output limits in order */
static int check_pid(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  const hx_pid_cfg *p = base;
  if (!(p->u_max > p->u_min)) {
    return fail_key(ld, map, parent, "u_max", "must be > u_min (got %g <= %g)", p->u_max, p->u_min);
  }
  return 0;
}

static const hx_field pid_f[] = {
  REQ("kc", FT_NUM, hx_pid_cfg, kc, CK_NONE),
  REQ("ti", FT_NUM, hx_pid_cfg, ti, CK_NONNEG),
  REQ("td", FT_NUM, hx_pid_cfg, td, CK_NONNEG),
  OPT("n_filter", FT_NUM, hx_pid_cfg, n_filter, CK_NONNEG, 0),
  OPT("u_min", FT_NUM, hx_pid_cfg, u_min, CK_INF, -INFINITY),
  OPT("u_max", FT_NUM, hx_pid_cfg, u_max, CK_INF, INFINITY),
};
static const hx_table pid_tab = TABLE(pid_f, NULL, check_pid);

#define LOOP(k, i) REQ(k, FT_SUB, hx_scenario, pid.loop[i], CK_NONE, .sub = &pid_tab)
static const hx_field ctl_f[] = {
  OPT("name", FT_STR, hx_scenario, controller, CK_NONE, 0, .cap = HX_NAME_MAX, .defs = "pid"),
  REQ("period", FT_INT, hx_scenario, ctrl_period, CK_GE1),
  REQ("attitude_in_degrees", FT_BOOL, hx_scenario, pid.attitude_in_degrees, CK_NONE),
  LOOP("altitude", HX_LOOP_ALT), LOOP("roll", HX_LOOP_ROLL), LOOP("pitch", HX_LOOP_PITCH),
  LOOP("yaw", HX_LOOP_YAW),
};
static const hx_table ctl_tab = TABLE(ctl_f, NULL, NULL);

/* an optional trajectory in metres; absent: kind const with a NaN value, which check_root
 * replaces by the initial position (read after the references) */
static int read_opt_traj(hx_ld *ld, hx_node *n, const hx_node *parent, void *base)
{
  hx_traj *tr = base;
  if (n) {
    return read_traj(ld, n, parent, tr, 1);
  }
  memset(tr, 0, sizeof(*tr));
  tr->kind = HX_TRAJ_CONST;
  tr->offset = NAN;
  return 0;
}

static const hx_field ref_f[] = {
  REQ("altitude", FT_TRAJ, hx_scenario, ref[HX_LOOP_ALT], CK_NONE),
  REQ("roll", FT_TRAJ_ANG, hx_scenario, ref[HX_LOOP_ROLL], CK_NONE),
  REQ("pitch", FT_TRAJ_ANG, hx_scenario, ref[HX_LOOP_PITCH], CK_NONE),
  REQ("yaw", FT_TRAJ_ANG, hx_scenario, ref[HX_LOOP_YAW], CK_NONE),
  {.key = "north", .type = FT_CUSTOM, .off = offsetof(hx_scenario, ref_ne[0]), .custom = read_opt_traj},
  {.key = "east", .type = FT_CUSTOM, .off = offsetof(hx_scenario, ref_ne[1]), .custom = read_opt_traj},
};
static const hx_table ref_tab = TABLE(ref_f, NULL, NULL);

static const hx_field band_f[] = {
  OPT("altitude", FT_NUM, hx_scenario, metric_band[HX_LOOP_ALT], CK_POS, 0.01),
  OPT("roll", FT_ANG, hx_scenario, metric_band[HX_LOOP_ROLL], CK_POS, 0.05),
  OPT("pitch", FT_ANG, hx_scenario, metric_band[HX_LOOP_PITCH], CK_POS, 0.05),
  OPT("yaw", FT_ANG, hx_scenario, metric_band[HX_LOOP_YAW], CK_POS, 0.05),
};
static const hx_table band_tab = TABLE(band_f, NULL, NULL);

static const hx_field init_f[] = {
  REQ("position", FT_VEC3, hx_scenario, init_pos, CK_NONE),
  REQ("euler", FT_ANG3, hx_scenario, init_euler, CK_NONE),
  OPT("trim", FT_BOOL, hx_scenario, init_trim, CK_NONE, 1),
};
static const hx_table init_tab = TABLE(init_f, NULL, NULL);

/* a mapping that only groups keys: its fields' offsets are from the scenario itself */
#define GROUP(k, t) {.key = (k), .type = FT_SUB, .off = 0, .req = 1, .sub = (t)}
static const hx_field root_f[] = {
  REQ("name", FT_STR, hx_scenario, name, CK_NONE, .cap = HX_NAME_MAX * 2),
  OPT("description", FT_STR, hx_scenario, description, CK_NONE, 0, .cap = HX_TEXT_MAX),
  REQ("airframe", FT_CUSTOM, hx_scenario, arm, CK_NONE, .custom = read_airframe),
  REQ("arm", FT_SUB, hx_scenario, arm, CK_NONE, .sub = &arm_tab),
  REQ("plant", FT_SUB, hx_scenario, plant, CK_NONE, .sub = &plant_tab),
  REQ("integrator", FT_SUB, hx_scenario, integ, CK_NONE, .sub = &integ_tab),
  GROUP("run", &run_tab),
  {.key = "motion", .type = FT_CUSTOM, .off = 0, .custom = read_motion},
  GROUP("controller", &ctl_tab),
  GROUP("references", &ref_tab),
  {.key = "settling_band", .type = FT_SUB, .off = 0, .sub = &band_tab},
  GROUP("initial", &init_tab),
  {.key = "cascade", .type = FT_CUSTOM, .off = 0, .custom = read_cascade},
};

/* absent north / east references hold the initial position */
static int check_root(hx_ld *ld, const hx_node *map, const hx_node *parent, void *base)
{
  hx_scenario *sc = base;
  (void)ld, (void)map, (void)parent;
  for (int i = 0; i < 2; i++) {
    if (sc->ref_ne[i].kind == HX_TRAJ_CONST && isnan(sc->ref_ne[i].offset)) {
      sc->ref_ne[i].offset = sc->init_pos[i];
      hx_traj_prepare(&sc->ref_ne[i]);
    }
  }
  return 0;
}
static const hx_table root_tab = TABLE(root_f, NULL, check_root);

/* ----------------------------------------------------------- entry points */

/* the scenario from a merged tree */
static int read_scenario(hx_ld *ld, hx_node *root, const char *path, hx_scenario *sc)
{
  memset(sc, 0, sizeof(*sc));
  if (root->kind != HN_MAP) {
    return ld_fail(ld, root, "expected a mapping, got %s", node_what(root));
  }
  if (read_map(ld, root, root, &root_tab, sc) < 0) {
    return -1;
  }
  snprintf(sc->path, sizeof(sc->path), "%s", path);
  return 0;
}

/* file + bases + settings -> one merged tree, or NULL with a message */
static hx_node *load_tree(hx_ld *ld, const char *path, const char *const *sets, int nsets)
{
  hx_chain ch;
  memset(&ch, 0, sizeof(ch));
  hx_node *root = load_chain(ld, path, &ch, -1, 0);
  for (int k = 0; root && k < nsets; k++) {
    if (set_apply(ld, root, sets[k], k + 1) < 0) {
      root = NULL;
    }
  }
  return root;
}

/* load, merge and validate a scenario file with settings laid over it */
int hx_scenario_load(const char *path, const char *const *sets, int nsets, hx_scenario *sc,
                     char *err, size_t errlen)
{
  hx_ld ld;
  ld_init(&ld, err, errlen);
  hx_node *root = load_tree(&ld, path, sets, nsets);
  int rc = root ? read_scenario(&ld, root, path, sc) : -1;
  ld_free(&ld);
  return rc;
}

/* the same from text in memory (no base) */
int hx_scenario_load_string(const char *text, size_t len, const char *name, hx_scenario *sc,
                            char *err, size_t errlen)
{
  hx_ld ld;
  ld_init(&ld, err, errlen);
  int src = ld_add_src(&ld, name ? name : "<string>");
  int empty = 0;
  hx_node *root = src >= 0 ? yaml_tree(&ld, text, len, src, 0, "(syntax)", &empty) : NULL;
  int rc = -1;
  if (!root && empty) {
    ld_err_key(&ld, src, 1, "(root)", "expected a mapping, got an empty document");
  } else if (root && map_find(root, "base") >= 0) {
    int i = map_find(root, "base");
    ld_err_key(&ld, src, root->key_line[i], "base", "not allowed in a scenario given as text (flatten it first)");
  } else if (root) {
    rc = read_scenario(&ld, root, "<string>", sc);
  }
  ld_free(&ld);
  return rc;
}

/* ---------------------------------------------------------------- flatten */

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
static struct fy_node *emit_node(struct fy_document *fyd, const hx_node *n)
{
  if (n->kind == HN_SCALAR) {
    return emit_scalar(fyd, n->text, n->plain);
  }
  struct fy_node *c = n->kind == HN_SEQ ? fy_node_create_sequence(fyd) : fy_node_create_mapping(fyd);
  for (int i = 0; c && i < n->n; i++) {
    struct fy_node *v = emit_node(fyd, n->item[i]);
    struct fy_node *k = n->kind == HN_MAP ? emit_scalar(fyd, n->key[i], 1) : NULL;
    int rc = !v || (n->kind == HN_MAP && !k) ? -1
             : n->kind == HN_SEQ ? fy_node_sequence_append(c, v) : fy_node_mapping_append(c, k, v);
    if (rc != 0) {
      return NULL;   // the document owns every created node and frees them with itself
    }
  }
  return c;
}

/* one self-contained YAML text of a file with its bases and settings merged */
char *hx_scenario_flatten(const char *path, const char *const *sets, int nsets, char *err,
                          size_t errlen)
{
  hx_ld ld;
  ld_init(&ld, err, errlen);
  hx_scenario *sc = malloc(sizeof(*sc));
  hx_node *root = sc ? load_tree(&ld, path, sets, nsets) : NULL;
  char *text = NULL;
  // only a valid scenario is flattened, so a receiving host never sees a text that fails
  if (root && read_scenario(&ld, root, path, sc) == 0) {
    struct fy_document *fyd = fy_document_create(NULL);
    struct fy_node *fr = fyd ? emit_node(fyd, root) : NULL;
    // no line width: libfyaml 0.7 folds a long double-quoted scalar with escapes at a space
    // and drops that space, so the text would load to another scenario
    char *body = fr && fy_document_set_root(fyd, fr) == 0 ? fy_emit_document_to_string(fyd, FYECF_MODE_BLOCK | FYECF_WIDTH_INF) : NULL;
    if (body) {
      const char *head = "# flattened scenario: bases and settings merged\n";
      text = malloc(strlen(head) + strlen(body) + 1);
      if (text) {
        strcpy(text, head);
        strcat(text, body);
      }
      free(body);
    }
    if (!text) {
      ld_err_key(&ld, 0, 0, "(flatten)", "cannot emit the YAML text");
    }
    if (fyd) {
      fy_document_destroy(fyd);
    }
  } else if (!sc) {
    ld_err_key(&ld, 0, 0, "(memory)", "out of memory");
  }
  free(sc);
  ld_free(&ld);
  return text;
}

int hx_scenario_hold(const hx_scenario *sc)
{
  return sc->ctrl_period > 0 ? sc->ctrl_period : 1;
}
