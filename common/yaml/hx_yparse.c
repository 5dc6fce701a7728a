/* hx_yparse: libfyaml parser events to tree nodes, each with its source and line. */
#include "hx_yparse.h"

#include <libfyaml.h>
#include <string.h>

/* an anchor seen so far in the text being parsed */
typedef struct hx_anchor {
  struct hx_anchor *next;  /* the one defined before */
  const char *name;        /* its name, without '&' */
  const hx_ynode *node;    /* the node it marks */
} hx_anchor;

/* state of one parse: libfyaml's parser, the source, the anchors */
typedef struct {
  hx_yld *ld;
  struct fy_parser *fyp;
  struct fy_diag *diag;
  int src;            /* source index of the text */
  int fixed_line;     /* > 0: every node gets this line (a --set value) */
  const char *key;    /* key named by syntax errors */
  hx_anchor *anchors; /* anchors defined so far */
  int depth;          /* sequences and mappings open around the node being parsed */
} hx_parse;

/* the syntax error libfyaml reported, as a message; returns -1 */
static int parse_syntax_error(hx_parse *ps)
{
  void *it = NULL;
  struct fy_diag_error *de = ps->diag ? fy_diag_errors_iterate(ps->diag, &it) : NULL;
  int line = ps->fixed_line > 0 ? ps->fixed_line : de ? de->line : 0;
  return hx_yerr_at(ps->ld, ps->src, line, ps->key, "YAML syntax error: %s",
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
  return hx_ystrndup(ps->ld, t ? t : "", t ? len : 0);
}

static hx_ynode *parse_node(hx_parse *ps, struct fy_event *ev, int hint);

/* the items of a sequence, up to its end event */
static int parse_seq_items(hx_parse *ps, hx_ynode *seq)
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
    size_t mark = hx_ykey_push_index(ps->ld, seq->n);
    hx_ynode *item = parse_node(ps, ev, seq->line);
    hx_ykey_pop(ps->ld, mark);
    if (!item || hx_ynode_append(ps->ld, seq, NULL, 0, item) < 0) {
      return -1;
    }
  }
}

/* the pairs of a mapping, up to its end event; keys must be distinct scalars */
static int parse_map_pairs(hx_parse *ps, hx_ynode *map)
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
      return hx_yerr_at(ps->ld, ps->src, kline, ps->ld->key, "mapping keys must be scalars");
    }
    char *key = parse_token_text(ps, ev->scalar.value);
    fy_parser_event_free(ps->fyp, ev);
    if (!key) {
      return -1;
    }
    size_t mark = hx_ykey_push(ps->ld, key);
    if (map->n >= HX_YKEYS_MAX) {
      hx_yerr_at(ps->ld, ps->src, kline, ps->ld->key, "more than the limit of %d keys in one mapping",
                 HX_YKEYS_MAX);
      hx_ykey_pop(ps->ld, mark);
      return -1;
    }
    if (hx_ymap_find(map, key) >= 0) {
      hx_yerr_at(ps->ld, ps->src, kline, ps->ld->key, "duplicate key");
      hx_ykey_pop(ps->ld, mark);
      return -1;
    }
    struct fy_event *vev = parse_next(ps);
    hx_ynode *val = vev ? parse_node(ps, vev, kline) : NULL;
    hx_ykey_pop(ps->ld, mark);
    if (!val) {
      return -1;
    }
    // a block mapping or sequence starts on the line after its key: messages about it name the key's line
    if (val->kind != HX_YSCALAR) {
      val->line = kline;
    }
    if (hx_ynode_append(ps->ld, map, key, kline, val) < 0) {
      return -1;
    }
  }
}

/* remember an anchored node */
static int parse_anchor(hx_parse *ps, struct fy_token *tok, const hx_ynode *n)
{
  if (!tok) {
    return 0;
  }
  hx_anchor *a = hx_yalloc(ps->ld, sizeof(*a));
  if (!a || !(a->name = parse_token_text(ps, tok))) {
    return -1;
  }
  a->node = n;
  a->next = ps->anchors;
  ps->anchors = a;
  return 0;
}

/* nodes in a tree (a tree is at most HX_YDEPTH_MAX deep) */
static long count_nodes(const hx_ynode *n)
{
  long c = 1;
  for (int i = 0; i < n->n; i++) {
    c += count_nodes(n->item[i]);
  }
  return c;
}

/* the node an alias names, copied */
static hx_ynode *parse_alias(hx_parse *ps, struct fy_event *ev, int line)
{
  char *name = parse_token_text(ps, ev->alias.anchor);
  fy_parser_event_free(ps->fyp, ev);
  if (!name) {
    return NULL;
  }
  for (const hx_anchor *a = ps->anchors; a; a = a->next) {
    if (strcmp(a->name, name) == 0) {
      // counted before copying: nested aliases grow exponentially ("billion laughs")
      ps->ld->alias_nodes += count_nodes(a->node);
      if (ps->ld->alias_nodes > HX_YALIAS_MAX) {
        hx_yerr_at(ps->ld, ps->src, line, ps->ld->key, "aliases expand to more than the limit of %ld nodes",
                   HX_YALIAS_MAX);
        return NULL;
      }
      return hx_ynode_copy(ps->ld, a->node);
    }
  }
  hx_yerr_at(ps->ld, ps->src, line, ps->ld->key, "unknown anchor '%s'", name);
  return NULL;
}

/* one node from its first event (which this frees), children included */
static hx_ynode *parse_node(hx_parse *ps, struct fy_event *ev, int hint)
{
  int line = parse_line(ps, ev, hint);
  struct fy_token *tag = NULL, *anchor = NULL;
  hx_ynode *n = NULL;
  switch (ev->type) {
  case FYET_ALIAS:
    return parse_alias(ps, ev, line);
  case FYET_SCALAR:
    tag = ev->scalar.tag;
    anchor = ev->scalar.anchor;
    if ((n = hx_ynode_new(ps->ld, HX_YSCALAR, ps->src, line))) {
      n->plain = fy_token_scalar_style(ev->scalar.value) == FYSS_PLAIN;
      n->text = parse_token_text(ps, ev->scalar.value);
    }
    break;
  case FYET_SEQUENCE_START:
    tag = ev->sequence_start.tag;
    anchor = ev->sequence_start.anchor;
    n = hx_ynode_new(ps->ld, HX_YSEQ, ps->src, line);
    break;
  case FYET_MAPPING_START:
    tag = ev->mapping_start.tag;
    anchor = ev->mapping_start.anchor;
    n = hx_ynode_new(ps->ld, HX_YMAP, ps->src, line);
    break;
  default:
    break;
  }
  if (tag) {
    fy_parser_event_free(ps->fyp, ev);
    hx_yerr_at(ps->ld, ps->src, line, ps->ld->key, "YAML tags are not supported");
    return NULL;
  }
  if (!n || (n->kind == HX_YSCALAR && !n->text)) {
    fy_parser_event_free(ps->fyp, ev);
    return NULL;
  }
  // the anchor token belongs to the event, so it is recorded before the event is freed
  if (parse_anchor(ps, anchor, n) < 0) {
    fy_parser_event_free(ps->fyp, ev);
    return NULL;
  }
  fy_parser_event_free(ps->fyp, ev);
  if (n->kind != HX_YSCALAR && ++ps->depth > HX_YDEPTH_MAX) {
    hx_yerr_at(ps->ld, ps->src, line, ps->ld->key, "more than the limit of %d nested levels", HX_YDEPTH_MAX);
    return NULL;
  }
  int rc = n->kind == HX_YSEQ ? parse_seq_items(ps, n) : n->kind == HX_YMAP ? parse_map_pairs(ps, n) : 0;
  ps->depth -= n->kind != HX_YSCALAR;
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
  return ok ? 0 : hx_yerr_at(ps->ld, ps->src, line, ps->key, "%s", what);
}

/* the body of hx_yparse: stream, one document, its root node */
static hx_ynode *parse_stream(hx_parse *ps, int *empty)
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
  hx_ynode *root = parse_node(ps, ev, 1);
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
static int utf8_check(hx_yld *ld, const char *text, size_t len, int src, int fixed_line, const char *key)
{
  const unsigned char *s = (const unsigned char *)text;
  int line = 1;
  for (size_t i = 0; i < len;) {
    size_t n = utf8_seq(s + i, len - i);
    if (n == 0) {
      return hx_yerr_at(ld, src, fixed_line > 0 ? fixed_line : line, key,
                        "not UTF-8 text (byte 0x%02x)", s[i]);
    }
    line += s[i] == '\n';
    i += n;
  }
  return 0;
}

/* parse YAML text into a tree; NULL with a message, or NULL with *empty = 1 for no document */
hx_ynode *hx_yparse(hx_yld *ld, const char *text, size_t len, int src, int fixed_line,
                    const char *key, int *empty)
{
  *empty = 0;
  if (len > (size_t)HX_YTEXT_MAX) {
    hx_yerr_at(ld, src, fixed_line > 0 ? fixed_line : 0, key, "%zu bytes, more than the limit of %ld bytes",
               len, HX_YTEXT_MAX);
    return NULL;
  }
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
    hx_yerr_at(ld, src, 0, key, "cannot start the YAML parser");
    return NULL;
  }
  fy_diag_set_collect_errors(ps.diag, true);
  struct fy_parse_cfg pcfg = {.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2, .diag = ps.diag};
  ps.fyp = fy_parser_create(&pcfg);
  hx_ynode *root = NULL;
  if (!ps.fyp || fy_parser_set_string(ps.fyp, text, len) != 0) {
    hx_yerr_at(ld, src, 0, key, "cannot start the YAML parser");
  } else {
    root = parse_stream(&ps, empty);
  }
  if (ps.fyp) {
    fy_parser_destroy(ps.fyp);
  }
  fy_diag_destroy(ps.diag);
  return root;
}

