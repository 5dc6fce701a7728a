/* test_yparse: YAML text to a tree: the line of every node, styles, aliases, refusals (tags,
 * duplicate and non-scalar keys, more than one document, syntax, not UTF-8) and the parse's
 * limits (text size, nesting, keys of a mapping, aliases' copies).
 */
#include "hx_check.h"
#include "hx_testyaml.h"
#include "hx_yparse.h"

/* parse text and expect a refusal with exactly this message */
static void expect_error(const char *text, const char *want)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  CHECK(ty_parse(&ld, err, text) == NULL);
  CHECK_STR(err, want);
  hx_yld_free(&ld);
}

/* each node's line: a scalar's own, a block collection's that of its key; styles */
static void test_positions(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err,
                            "# a comment\n"
                            "a: 1\n"
                            "b:\n"
                            "  c: 'quoted'\n"
                            "  d:\n"
                            "    - x\n"
                            "    - \"y\"\n"
                            "e: [1,\n"
                            "    2]\n"
                            "f:\n");
  CHECK(root && root->kind == HX_YMAP && root->line == 2 && root->n == 4);
  if (root) {
    CHECK(root->key_line[0] == 2 && root->item[0]->line == 2 && root->item[0]->plain == 1);
    hx_ynode *b = hx_ymap_get(root, "b");
    CHECK(b->line == 3 && b->n == 2 && b->key_line[0] == 4);
    hx_ynode *c = hx_ymap_get(b, "c");
    CHECK(c->plain == 0 && strcmp(c->text, "quoted") == 0 && c->line == 4);
    hx_ynode *d = hx_ymap_get(b, "d");
    CHECK(d->kind == HX_YSEQ && d->line == 5 && d->n == 2 && d->item[1]->line == 7 && !d->item[1]->plain);
    hx_ynode *e = hx_ymap_get(root, "e");
    CHECK(e->line == 8 && e->item[1]->line == 9);
    hx_ynode *f = hx_ymap_get(root, "f");
    CHECK(f->kind == HX_YSCALAR && strcmp(f->text, "") == 0 && f->line == 10);   // an empty value
    CHECK(ld.src[root->src] && strcmp(ld.src[root->src], "t.yaml") == 0);
  }
  hx_yld_free(&ld);
  // a setting's value: every node on the setting's line, its key naming syntax errors
  hx_yld_init(&ld, err, sizeof(err));
  int src = hx_yld_add_src(&ld, "--set"), empty = 0;
  hx_ynode *v = hx_yparse(&ld, "{a: [1,\n 2]}", 12, src, 3, "x.y", &empty);
  CHECK(v && v->line == 3 && v->item[0]->item[1]->line == 3);
  CHECK(hx_yparse(&ld, "[1", 2, src, 3, "x.y", &empty) == NULL);
  CHECK_STR(err, "--set:3: x.y: YAML syntax error: flow sequence without a closing bracket");
  hx_yld_free(&ld);
  // no document at all
  hx_yld_init(&ld, err, sizeof(err));
  src = hx_yld_add_src(&ld, "t.yaml");
  CHECK(hx_yparse(&ld, "# nothing\n", 10, src, 0, "(syntax)", &empty) == NULL && empty == 1 && err[0] == '\0');
  hx_yld_free(&ld);
}

/* an alias is a copy of its anchor's node */
static void test_aliases(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "a: &g {kc: 1, ti: 2}\nb: *g\n");
  hx_ynode *a = root ? hx_ymap_get(root, "a") : NULL, *b = root ? hx_ymap_get(root, "b") : NULL;
  CHECK(a && b && a != b && b->n == 2 && strcmp(hx_ymap_get(b, "ti")->text, "2") == 0);
  CHECK(ld.alias_nodes == 3);
  hx_yld_free(&ld);
  expect_error("a: *nope\n", "t.yaml:1: a: unknown anchor 'nope'");
}

/* what the tree does not take */
static void test_refusals(void)
{
  expect_error("a: !!str 1\n", "t.yaml:1: a: YAML tags are not supported");
  expect_error("a: 1\nb:\n  c: 1\n  c: 2\n", "t.yaml:4: b.c: duplicate key");
  expect_error("? [1, 2]\n: x\n", "t.yaml:1: (root): mapping keys must be scalars");
  expect_error("a: 1\n---\nb: 2\n", "t.yaml:2: (syntax): more than one YAML document");
  expect_error("a: [1, 2\n", "t.yaml:2: (syntax): YAML syntax error: flow sequence without a closing bracket");
  expect_error("a: 1\nb: caf\xe9\n", "t.yaml:2: (syntax): not UTF-8 text (byte 0xe9)");
}

/* the limits of one parse: text size, nesting, keys of a mapping, aliases' copies */
static void test_limits(void)
{
  // text: one byte over the limit is refused before it is parsed; at the limit it is parsed
  size_t n = (size_t)HX_YTEXT_MAX + 1;
  char *big = malloc(n + 1);
  if (big) {
    memset(big, '#', n);
    big[n] = '\0';
    expect_error(big, "t.yaml:0: (syntax): 262145 bytes, more than the limit of 262144 bytes");
    memcpy(big, "a: 1\n", 5);
    big[n - 1] = '\0';
    char err[TY_ERRLEN];
    hx_yld ld;
    CHECK(ty_parse(&ld, err, big) != NULL);
    hx_yld_free(&ld);
    free(big);
  }
  // nesting: the document's mapping is the first level
  char deep[512] = "a: ";
  for (int i = 0; i < 2 * HX_YDEPTH_MAX; i++) {
    strcat(deep, i < HX_YDEPTH_MAX ? "[" : "]");
  }
  char want[512] = "t.yaml:1: a";
  for (int i = 0; i < HX_YDEPTH_MAX - 1; i++) {
    strcat(want, "[0]");
  }
  strcat(want, ": more than the limit of 64 nested levels");
  expect_error(deep, want);
  char ok[512] = "a: ";   // 63 brackets: 64 levels with the document's mapping
  for (int i = 0; i < 2 * (HX_YDEPTH_MAX - 1); i++) {
    strcat(ok, i < HX_YDEPTH_MAX - 1 ? "[" : "]");
  }
  char err[TY_ERRLEN];
  hx_yld ld;
  CHECK(ty_parse(&ld, err, ok) != NULL);
  hx_yld_free(&ld);
  // keys of one mapping
  size_t cap = 16 * (HX_YKEYS_MAX + 1);
  char *keys = malloc(cap);
  if (keys) {
    size_t used = 0;
    for (int i = 0; i <= HX_YKEYS_MAX; i++) {
      used += (size_t)snprintf(keys + used, cap - used, "k%d: 0\n", i);
    }
    expect_error(keys, "t.yaml:1001: k1000: more than the limit of 1000 keys in one mapping");
    *strstr(keys, "k1000:") = '\0';
    CHECK(ty_parse(&ld, err, keys) != NULL);
    hx_yld_free(&ld);
    free(keys);
  }
  // aliases: counted before they are copied, so nested levels stop at once
  expect_error("l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n"
               "l1: &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]\n"
               "l2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]\n"
               "l3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]\n"
               "l4: &l4 [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]\n",
               "t.yaml:4: l3[7]: aliases expand to more than the limit of 10000 nodes");
}

int main(void)
{
  test_positions();
  test_aliases();
  test_refusals();
  test_limits();
  return hx_check_done();
}
