/* test_yemit: a tree written as YAML text parses back to the same tree: every scalar's text
 * and plain / quoted style, every key, the shape; aliases come out expanded.
 */
#include "hx_check.h"
#include "hx_testyaml.h"
#include "hx_yemit.h"

/* 1 if two trees have the same shape, keys, texts and styles */
static int same_tree(const hx_ynode *a, const hx_ynode *b)
{
  if (a->kind != b->kind || a->n != b->n) {
    return 0;
  }
  if (a->kind == HX_YSCALAR) {
    return strcmp(a->text, b->text) == 0 && (a->plain == b->plain || !a->text[0]);
  }
  for (int i = 0; i < a->n; i++) {
    if ((a->kind == HX_YMAP && strcmp(a->key[i], b->key[i]) != 0) || !same_tree(a->item[i], b->item[i])) {
      return 0;
    }
  }
  return 1;
}

/* parse, emit, parse again: the same tree */
static void check_round_trip(const char *text)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *first = ty_parse(&ld, err, text);
  char *emitted = first ? hx_yemit(first) : NULL;
  CHECK(emitted != NULL);
  if (emitted) {
    int src = hx_yld_add_src(&ld, "emitted"), empty = 0;
    hx_ynode *again = hx_yparse(&ld, emitted, strlen(emitted), src, 0, "(syntax)", &empty);
    CHECK(again && same_tree(first, again));
    if (!again || !same_tree(first, again)) {
      fprintf(stderr, "  text:\n%s\n  emitted:\n%s\n", text, emitted);
    }
    free(emitted);
  }
  hx_yld_free(&ld);
}

static void test_round_trips(void)
{
  check_round_trip("a: 1\nb: [1, 2.5e-3, -.inf]\nc: {d: x, e: [[1, 2], [3, 4]]}\n");
  check_round_trip("q: '9.806'\nr: \"true\"\ns: 'it''s'\nt: \"a: b\"\nu: \"#not a comment\"\n");
  check_round_trip("esc: \"tab\\there\\nnewline \\\"quote\\\" back\\\\slash \\x14\"\n");
  check_round_trip("empty:\nnull_word: null\nlist: []\nmap: {}\n");
  check_round_trip("long: \"" "a very long quoted text with spaces and an escape \\x14 that must not fold "
                   "where a line would be too long for the emitter's default width, which once lost a "
                   "space\"\n");
  check_round_trip("u: \"caf\xc3\xa9 \xf0\x9f\x9a\x81\"\n");
}

/* aliases are expanded when parsing, so the text has none and parses to the expanded tree */
static void test_aliases(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "a: &g {kc: 1}\nb: *g\n");
  char *text = root ? hx_yemit(root) : NULL;
  CHECK(text && !strchr(text, '*') && !strchr(text, '&'));
  free(text);
  hx_yld_free(&ld);
  check_round_trip("a: &g {kc: 1}\nb: *g\n");
}

int main(void)
{
  test_round_trips();
  test_aliases();
  return hx_check_done();
}
