/* test_yoverlay: files with their `base:` chains and KEY=VALUE settings laid over them, and
 * the files the loader refuses to read: anything but a regular file, anything over the size
 * limit (each refused without waiting and without reading).
 */
#include <sys/stat.h>
#include <unistd.h>

#include "hx_check.h"
#include "hx_testyaml.h"
#include "hx_yoverlay.h"

#define TY_DIR 256    /* the scratch directory's path */
#define TY_PATH 512   /* a file's path in it */

/* load path with settings and expect a refusal with exactly this message */
static void expect_error(const char *path, const char *const *sets, int nsets, const char *want)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof(err));
  CHECK(hx_yload_tree(&ld, path, sets, nsets) == NULL);
  CHECK_STR(err, want);
  hx_yld_free(&ld);
}

/* a chain of bases: relative to the naming file, merged under it; settings over everything */
static void test_chain(const char *dir)
{
  char sub[TY_PATH], p[TY_PATH], top[TY_PATH];
  snprintf(sub, sizeof(sub), "%s/sub", dir);
  CHECK(mkdir(sub, 0700) == 0);
  ty_write(sub, "root.yaml", "name: root\nrun: {dt: 0.01, duration: 5}\nlist: [1, 2]\n", p, sizeof(p));
  ty_write(sub, "mid.yaml", "base: root.yaml\nrun: {duration: 10}\n", p, sizeof(p));
  ty_write(dir, "top.yaml", "base: sub/mid.yaml\nname: top\n", top, sizeof(top));
  const char *sets[] = {"run.dt=0.02", "extra.deep.key=3", "list[1]=7"};
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof(err));
  hx_ynode *root = hx_yload_tree(&ld, top, sets, 3);
  CHECK(root != NULL);
  if (root) {
    CHECK(hx_ymap_find(root, "base") < 0);
    CHECK_STR(hx_yat_path(root, "name")->text, "top");
    CHECK_STR(hx_yat_path(root, "run.duration")->text, "10");
    CHECK_STR(hx_yat_path(root, "run.dt")->text, "0.02");
    CHECK_STR(hx_yat_path(root, "extra.deep.key")->text, "3");
    CHECK_STR(hx_yat_path(root, "list[1]")->text, "7");
    hx_ynode *dt = hx_yat_path(root, "run.dt");
    CHECK(strcmp(ld.src[dt->src], "--set") == 0 && dt->line == 1);   // the first setting
    hx_ynode *dur = hx_yat_path(root, "run.duration");
    snprintf(p, sizeof(p), "%s/sub/mid.yaml", dir);
    CHECK(strcmp(ld.src[dur->src], p) == 0 && dur->line == 2);
  }
  hx_yld_free(&ld);
  // a file alone: its `base:` is an ordinary key
  hx_yld_init(&ld, err, sizeof(err));
  root = hx_yload_file(&ld, top);
  CHECK(root && hx_ymap_find(root, "base") == 0 && root->n == 2);
  hx_yld_free(&ld);
  // settings that cannot be laid
  const char *bad1[] = {"list[5]=1"}, *bad2[] = {"name.x=1"}, *bad3[] = {"name"}, *bad4[] = {"a..b=1"};
  expect_error(top, bad1, 1, "--set:1: list[5]: index 5 out of range (2 items)");
  expect_error(top, bad2, 1, "--set:1: name.x: cannot set 'x': its parent is not a mapping");
  expect_error(top, bad3, 1, "--set:1: name: expected KEY=VALUE (no '=')");
  expect_error(top, bad4, 1,
               "--set:1: a..b: malformed key: expected names joined by '.', each optionally followed by [index]");
}

/* bases that cannot be: a cycle, a missing file, a chain too deep, a root that is no mapping */
static void test_bad_bases(const char *dir)
{
  char a[TY_PATH], b[TY_PATH], p[TY_PATH], want[4 * TY_PATH];
  ty_write(dir, "ca.yaml", "base: cb.yaml\n", a, sizeof(a));
  ty_write(dir, "cb.yaml", "x: 1\nbase: ca.yaml\n", b, sizeof(b));
  snprintf(want, sizeof(want), "%s:2: base: cycle of bases: %s -> %s -> %s/ca.yaml", b, a, b, dir);
  expect_error(a, NULL, 0, want);
  ty_write(dir, "missing.yaml", "base: none.yaml\n", p, sizeof(p));
  snprintf(want, sizeof(want), "%s:1: base: cannot read '%s/none.yaml': No such file or directory", p, dir);
  expect_error(p, NULL, 0, want);
  for (int i = 0; i <= HX_YBASE_DEPTH + 1; i++) {
    char name[32], text[64];
    snprintf(name, sizeof(name), "d%d.yaml", i);
    snprintf(text, sizeof(text), "base: d%d.yaml\n", i + 1);
    ty_write(dir, name, text, p, sizeof(p));
  }
  snprintf(want, sizeof(want), "%s/d16.yaml:1: base: more than 16 nested bases", dir);
  snprintf(p, sizeof(p), "%s/d0.yaml", dir);
  expect_error(p, NULL, 0, want);
  ty_write(dir, "list.yaml", "- 1\n", p, sizeof(p));
  snprintf(want, sizeof(want), "%s:1: (root): expected a mapping", p);
  expect_error(p, NULL, 0, want);
  ty_write(dir, "empty.yaml", "# nothing\n", p, sizeof(p));
  snprintf(want, sizeof(want), "%s:1: (root): expected a mapping, got an empty document", p);
  expect_error(p, NULL, 0, want);
}

/* only regular files, of at most HX_YTEXT_MAX bytes: a FIFO is refused without waiting for a
 * writer, a device without reading it */
static void test_files(const char *dir)
{
  char fifo[TY_PATH], p[TY_PATH], want[4 * TY_PATH];
  snprintf(fifo, sizeof(fifo), "%s/fifo", dir);
  CHECK(mkfifo(fifo, 0600) == 0);
  snprintf(want, sizeof(want), "%s:0: (file): not a regular file (a FIFO)", fifo);
  expect_error(fifo, NULL, 0, want);
  ty_write(dir, "fifo-base.yaml", "name: x\nbase: fifo\n", p, sizeof(p));
  snprintf(want, sizeof(want), "%s:2: base: '%s': not a regular file (a FIFO)", p, fifo);
  expect_error(p, NULL, 0, want);
  expect_error("/dev/zero", NULL, 0, "/dev/zero:0: (file): not a regular file (a character device)");
  ty_write(dir, "zero.yaml", "base: /dev/zero\n", p, sizeof(p));
  snprintf(want, sizeof(want), "%s:1: base: '/dev/zero': not a regular file (a character device)", p);
  expect_error(p, NULL, 0, want);
  snprintf(want, sizeof(want), "%s:0: (file): not a regular file (a directory)", dir);
  expect_error(dir, NULL, 0, want);
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof(err));
  CHECK(hx_yload_file(&ld, "/dev/null") == NULL);
  CHECK_STR(err, "/dev/null:0: (file): not a regular file (a character device)");
  hx_yld_free(&ld);
  // the size: at the limit it loads, one byte more is refused before it is read
  size_t n = (size_t)HX_YTEXT_MAX;
  char *text = malloc(n + 2);
  if (text) {
    memset(text, '#', n + 1);
    memcpy(text, "a: 1\n", 5);
    text[n] = '\0';
    ty_write(dir, "max.yaml", text, p, sizeof(p));
    hx_yld_init(&ld, err, sizeof(err));
    CHECK(hx_yload_file(&ld, p) != NULL);
    hx_yld_free(&ld);
    text[n] = '#';
    text[n + 1] = '\0';
    ty_write(dir, "over.yaml", text, p, sizeof(p));
    snprintf(want, sizeof(want), "%s:0: (file): 262145 bytes, more than the limit of 262144 bytes", p);
    expect_error(p, NULL, 0, want);
    free(text);
  }
}

int main(void)
{
  char dir[TY_DIR];
  CHECK(ty_tmpdir(dir, sizeof(dir)) == 0);
  test_chain(dir);
  test_bad_bases(dir);
  test_files(dir);
  char cmd[2 * TY_PATH];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0);
  return hx_check_done();
}
