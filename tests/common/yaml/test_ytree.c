/* test_ytree: the loader's messages, the current key, the tree's operations (find, remove,
 * copy, merge), dotted keys and the node limit.
 */
#include "hx_check.h"
#include "hx_testyaml.h"
#include "hx_ytree.h"

/* "SRC:LINE: KEY: message", the first message winning; "(root)" for an empty key */
static void test_messages(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof(err));
  CHECK_STR(err, "");
  int a = hx_yld_add_src(&ld, "a.yaml"), b = hx_yld_add_src(&ld, "--set");
  CHECK(a == 0 && b == 1 && ld.nsrc == 2);
  CHECK(hx_yerr_at(&ld, b, 2, "run.dt", "must be > 0 (got %d)", -1) == -1);
  CHECK_STR(err, "--set:2: run.dt: must be > 0 (got -1)");
  CHECK(hx_yerr_at(&ld, a, 5, "x", "a second error") == -1);
  CHECK_STR(err, "--set:2: run.dt: must be > 0 (got -1)");   // the first error wins
  hx_yld_free(&ld);

  hx_yld_init(&ld, err, sizeof(err));
  hx_yld_add_src(&ld, "a.yaml");
  hx_yerr_at(&ld, 0, 1, "", "empty key");
  CHECK_STR(err, "a.yaml:1: (root): empty key");
  hx_yld_free(&ld);
  hx_yld_init(&ld, err, sizeof(err));
  hx_yerr_at(&ld, 7, 1, "k", "unknown source");
  CHECK_STR(err, "?:1: k: unknown source");
  hx_yld_free(&ld);
  hx_yld_init(&ld, NULL, 0);   // no buffer: errors are still counted as failures
  CHECK(hx_yerr_at(&ld, 0, 1, "k", "nowhere") == -1 && ld.failed == 1);
  hx_yld_free(&ld);
}

/* the current key: names joined by '.', indices as [i], restored by mark */
static void test_key(void)
{
  hx_yld ld;
  hx_yld_init(&ld, NULL, 0);
  size_t m0 = hx_ykey_push(&ld, "arm");
  size_t m1 = hx_ykey_push(&ld, "bodies");
  size_t m2 = hx_ykey_push_index(&ld, 2);
  hx_ykey_push(&ld, "mass");
  CHECK_STR(ld.key, "arm.bodies[2].mass");
  hx_ykey_pop(&ld, m2);
  CHECK_STR(ld.key, "arm.bodies");
  hx_ykey_pop(&ld, m1);
  CHECK_STR(ld.key, "arm");
  hx_ykey_pop(&ld, m0);
  CHECK_STR(ld.key, "");
  // a key longer than the buffer is cut, never overflows
  char long_name[2 * HX_YKEY_MAX];
  memset(long_name, 'k', sizeof(long_name) - 1);
  long_name[sizeof(long_name) - 1] = '\0';
  hx_ykey_push(&ld, long_name);
  CHECK(strlen(ld.key) == HX_YKEY_MAX - 1 && ld.klen == HX_YKEY_MAX - 1);
  hx_yld_free(&ld);
}

/* find, get, remove; what a node is */
static void test_map(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "a: 1\nb: [x, y]\nc: {d: 2}\n");
  CHECK(root && root->kind == HX_YMAP && root->n == 3);
  if (root) {
    CHECK(hx_ymap_find(root, "b") == 1 && hx_ymap_find(root, "z") == -1);
    CHECK(hx_ymap_find(NULL, "a") == -1 && hx_ymap_find(root->item[0], "a") == -1);
    CHECK_STR(hx_ynode_what(hx_ymap_get(root, "a")), "a scalar");
    CHECK_STR(hx_ynode_what(hx_ymap_get(root, "b")), "a sequence");
    CHECK_STR(hx_ynode_what(hx_ymap_get(root, "c")), "a mapping");
    hx_ymap_remove(root, "a");
    hx_ymap_remove(root, "nope");
    CHECK(root->n == 2 && strcmp(root->key[0], "b") == 0 && root->key_line[0] == 2);
  }
  hx_yld_free(&ld);
}

/* a copy is deep: changing it leaves the original */
static void test_copy(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "a: {b: [1, 2], c: x}\n");
  hx_ynode *c = root ? hx_ynode_copy(&ld, root) : NULL;
  CHECK(c && c != root && c->n == 1 && c->item[0] != root->item[0]);
  if (c) {
    hx_ymap_remove(c->item[0], "b");
    CHECK(c->item[0]->n == 1 && root->item[0]->n == 2);
    CHECK(ld.nodes == 12);   // 6 parsed, 6 copied
  }
  hx_yld_free(&ld);
}

/* mappings merge key by key; scalars and sequences replace; another kind replaces whole */
static void test_merge(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *base = ty_parse(&ld, err,
                            "a: 1\n"
                            "m: {x: 1, y: 2}\n"
                            "s: [1, 2, 3]\n"
                            "t: {kind: sine, amplitude: 1, freq: 2}\n"
                            "u: {kind: sine, amplitude: 1, freq: 2}\n");
  int src = hx_yld_add_src(&ld, "over.yaml"), empty = 0;
  const char *over_text = "m: {y: 20, z: 30}\ns: [9]\nt: {kind: const, value: 4}\nu: {amplitude: 5}\nnew: 1\n";
  hx_ynode *over = hx_yparse(&ld, over_text, strlen(over_text), src, 0, "(syntax)", &empty);
  CHECK(base && over);
  if (!base || !over) {
    hx_yld_free(&ld);
    return;
  }
  CHECK(hx_ymerges(base->item[1], over->item[0]) == 1);
  CHECK(hx_ymerges(base->item[3], over->item[2]) == 0);   // another kind
  CHECK(hx_ymerges(base->item[2], over->item[1]) == 0);   // sequences replace
  CHECK(hx_ytree_merge(&ld, base, over) == 0);
  CHECK(base->n == 6);
  CHECK_STR(hx_ymap_get(base, "a")->text, "1");
  hx_ynode *m = hx_ymap_get(base, "m");
  CHECK(m->n == 3 && strcmp(hx_ymap_get(m, "x")->text, "1") == 0 && strcmp(hx_ymap_get(m, "y")->text, "20") == 0);
  CHECK(hx_ymap_get(base, "s")->n == 1);
  hx_ynode *t = hx_ymap_get(base, "t");
  CHECK(t->n == 2 && hx_ymap_get(t, "freq") == NULL);   // the sine's keys do not leak into the const
  hx_ynode *u = hx_ymap_get(base, "u");
  CHECK(u->n == 3 && strcmp(hx_ymap_get(u, "amplitude")->text, "5") == 0);
  // the merged mapping now belongs to the overlay: its source and line, and the key's line
  CHECK(base->src == src && m->src == src && m->line == 1 && base->key_line[1] == 1);
  hx_yld_free(&ld);
}

/* dotted keys with indices: split, and the node they name */
static void test_paths(void)
{
  hx_ykey_seg seg[HX_YKEY_SEGS];
  const char *k = "arm.joints[2].origin[0]";
  CHECK(hx_ykey_split(k, strlen(k), seg, HX_YKEY_SEGS) == 5);
  CHECK(strcmp(seg[0].name, "arm") == 0 && !seg[0].is_index && seg[2].is_index && seg[2].index == 2);
  CHECK(seg[4].is_index && seg[4].index == 0 && strcmp(seg[3].name, "origin") == 0);
  static const char *const bad[] = {"a..b", "[1]", "a[", "a[-1]", "a[x]", ".a", "a.", "a]", ""};
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    CHECK(hx_ykey_split(bad[i], strlen(bad[i]), seg, HX_YKEY_SEGS) <= 0);
  }
  CHECK(hx_ykey_split("a.b.c", 5, seg, 2) == -1);   // more segments than room

  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "arm:\n  joints:\n    - {origin: [1, 2, 3]}\n    - {origin: [4, 5, 6]}\n");
  hx_ynode *n = root ? hx_yat_path(root, "arm.joints[1].origin[2]") : NULL;
  CHECK(n && strcmp(n->text, "6") == 0);
  CHECK(hx_yat_path(root, "arm.joints[2]") == NULL && hx_yat_path(root, "arm.legs") == NULL);
  CHECK(hx_yat_path(root, "arm[0]") == NULL && hx_yat_path(root, "arm..joints") == NULL);
  CHECK(hx_yat_path(NULL, "arm") == NULL);
  hx_yld_free(&ld);
}

/* more than HX_YNODES_MAX nodes in one load: refused with the node's place and the limit */
static void test_node_limit(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof(err));
  int src = hx_yld_add_src(&ld, "t.yaml");
  size_t mark = hx_ykey_push(&ld, "big");
  long made = 0;
  while (hx_ynode_new(&ld, HX_YSCALAR, src, 3)) {
    made++;
  }
  hx_ykey_pop(&ld, mark);
  CHECK(made == HX_YNODES_MAX);
  CHECK_STR(err, "t.yaml:3: big: more than the limit of 100000 YAML nodes");
  hx_yld_free(&ld);
}

int main(void)
{
  test_messages();
  test_key();
  test_map();
  test_copy();
  test_merge();
  test_paths();
  test_node_limit();
  return hx_check_done();
}
