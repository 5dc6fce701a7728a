/* test_yschema: the table-driven reader on a struct of its own: every field type, defaults,
 * range rules, required and unknown keys, nested mappings, lists (read in place and through a
 * store function), custom readers and check hooks, and the value readers' messages.
 */
#include <math.h>
#include <stddef.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_testyaml.h"
#include "hx_yschema.h"

/* one element of a list read in place */
typedef struct {
  char name[8];   /* label */
  int count;      /* >= 1 */
} ts_item;

/* an element stored into two parallel arrays */
typedef struct {
  double x;       /* m */
} ts_point;

/* a nested mapping */
typedef struct {
  double lo, hi;  /* lo < hi (check hook) */
} ts_band;

/* every field type */
typedef struct {
  double num, ang, val;         /* -, rad (deg in the file), times vscale */
  int i;                        /* integer >= 0 */
  unsigned u;                   /* unsigned */
  int flag;                     /* bool */
  char label[8];                /* string */
  int mode;                     /* index in mode_names */
  double v3[3], a3[3];          /* vector, angles (rad) */
  double rot[9], mat[9];        /* rotation from Euler degrees, matrix */
  double size[3];               /* 1..3 numbers */
  double range[2];              /* rad, [lo, hi] in degrees */
  ts_band band;                 /* nested mapping */
  int n_items;                  /* items read */
  ts_item item[3];              /* the list read in place */
  int n_points;                 /* points read */
  double px[4];                 /* x of each point, stored by a function */
  int twice;                    /* custom: an integer, doubled */
} ts_all;

static const char *const mode_names[] = {"off", "on", "auto", NULL};

/* band: lo < hi */
static int check_band(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const ts_band *b = base;
  return b->lo < b->hi ? 0 : hx_yfail_key(ld, map, parent, "hi", "must be > lo (got %g <= %g)", b->hi, b->lo);
}

static const hx_yfield band_f[] = {
  HX_YREQ("lo", HX_FT_NUM, ts_band, lo, HX_CK_NONE),
  HX_YOPT("hi", HX_FT_NUM, ts_band, hi, HX_CK_NONE, 100),
};
static const hx_ytable band_tab = HX_YTABLE(band_f, "a band", check_band);

static const hx_yfield item_f[] = {
  HX_YREQ("name", HX_FT_STR, ts_item, name, HX_CK_NONE, .cap = 8),
  HX_YOPT("count", HX_FT_INT, ts_item, count, HX_CK_GE1, 1),
};
static const hx_ytable item_tab = HX_YTABLE(item_f, NULL, NULL);
static const hx_ylist item_list = {&item_tab, sizeof(ts_item), 1, 3, offsetof(ts_all, item),
                                   offsetof(ts_all, n_items), NULL};

static const hx_yfield point_f[] = {HX_YREQ("x", HX_FT_NUM, ts_point, x, HX_CK_NONE)};
static const hx_ytable point_tab = HX_YTABLE(point_f, NULL, NULL);

/* store one point into the px array */
static void store_point(void *base, int i, const void *elem)
{
  ((ts_all *)base)->px[i] = ((const ts_point *)elem)->x;
}
static const hx_ylist point_list = {&point_tab, sizeof(ts_point), 0, 4, 0, offsetof(ts_all, n_points),
                                    store_point};

/* custom: an integer, stored doubled; absent: 0 */
static int read_twice(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  long long v = 0;
  (void)parent;
  if (n && hx_yval_integer(ld, n, 0, 100, &v) < 0) {
    return -1;
  }
  *(int *)base = (int)(2 * v);
  return 0;
}

static const hx_yfield all_f[] = {
  HX_YREQ("num", HX_FT_NUM, ts_all, num, HX_CK_POS),
  HX_YOPT("ang", HX_FT_ANG, ts_all, ang, HX_CK_NONE, 90),
  HX_YOPT("val", HX_FT_VAL, ts_all, val, HX_CK_INF, 2),
  HX_YOPT("i", HX_FT_INT, ts_all, i, HX_CK_NONNEG, 3),
  HX_YOPT("u", HX_FT_UINT, ts_all, u, HX_CK_NONE, 4),
  HX_YOPT("flag", HX_FT_BOOL, ts_all, flag, HX_CK_NONE, 1),
  HX_YOPT("label", HX_FT_STR, ts_all, label, HX_CK_NONE, 0, .cap = 8, .defs = "none"),
  HX_YOPT("mode", HX_FT_ENUM, ts_all, mode, HX_CK_NONE, 2, .names = mode_names),
  HX_YOPT("v3", HX_FT_VEC3, ts_all, v3, HX_CK_NONE, 0),
  HX_YOPT("a3", HX_FT_ANG3, ts_all, a3, HX_CK_NONE, 0),
  HX_YOPT("rot", HX_FT_EULER, ts_all, rot, HX_CK_NONE, 0),
  HX_YOPT("mat", HX_FT_MAT3, ts_all, mat, HX_CK_NONE, 0),
  HX_YOPT("size", HX_FT_SIZE, ts_all, size, HX_CK_NONE, 0),
  HX_YREQ("range", HX_FT_RANGE, ts_all, range, HX_CK_NONE),
  HX_YREQ("band", HX_FT_SUB, ts_all, band, HX_CK_NONE, .sub = &band_tab),
  HX_YREQ("items", HX_FT_LIST, ts_all, item, HX_CK_NONE, .list = &item_list),
  HX_YOPT("points", HX_FT_LIST, ts_all, px, HX_CK_NONE, 0, .list = &point_list),
  {.key = "twice", .type = HX_FT_CUSTOM, .off = offsetof(ts_all, twice), .custom = read_twice},
};
static const hx_ytable all_tab = HX_YTABLE(all_f, NULL, NULL);

static const char *const minimal = "num: 1\nrange: [-90, 90]\nband: {lo: 1}\nitems: [{name: a}]\n";

/* read text through all_tab; 0 or -1 with the message in err */
static int read_text(const char *text, ts_all *out, double vscale, char *err)
{
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, text);
  memset(out, 0, sizeof(*out));
  ld.vscale = vscale;
  int rc = root ? hx_yread_map(&ld, root, root, &all_tab, out) : -1;
  hx_yld_free(&ld);
  return rc;
}

/* every field given */
static void test_full(void)
{
  ts_all a;
  char err[TY_ERRLEN];
  const char *text = "num: 2.5\nang: 180\nval: 3\ni: 7\nu: 4000000000\nflag: false\nlabel: abc\nmode: on\n"
                     "v3: [1, 2, 3]\na3: [90, 0, -90]\nrot: [0, 0, 90]\nmat: [[2, 0, 0], [0, 3, 0], [0, 0, 4]]\n"
                     "size: [0.5]\nrange: [-180, 180]\nband: {lo: -1, hi: 1}\n"
                     "items: [{name: a, count: 2}, {name: b}]\npoints: [{x: 1.5}, {x: -2}]\ntwice: 21\n";
  CHECK(read_text(text, &a, 10, err) == 0);
  CHECK_STR(err, "");
  CHECK(a.num == 2.5 && a.i == 7 && a.u == 4000000000u && a.flag == 0 && a.mode == 1 && a.twice == 42);
  CHECK_NEAR(a.ang, HX_PI, 1e-15);
  CHECK(a.val == 30);   // the unit of the values being read
  CHECK_STR(a.label, "abc");
  CHECK(a.v3[2] == 3 && a.mat[4] == 3 && a.mat[1] == 0 && a.size[0] == 0.5 && a.size[1] == 0);
  CHECK_NEAR(a.a3[2], -HX_PI / 2, 1e-15);
  CHECK_NEAR(a.rot[1], -1, 1e-15);   // yaw 90 deg: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
  CHECK_NEAR(a.range[0], -HX_PI, 1e-15);
  CHECK(a.band.lo == -1 && a.band.hi == 1);
  CHECK(a.n_items == 2 && a.item[0].count == 2 && a.item[1].count == 1 && strcmp(a.item[1].name, "b") == 0);
  CHECK(a.n_points == 2 && a.px[0] == 1.5 && a.px[1] == -2);
}

/* absent optional keys take their defaults */
static void test_defaults(void)
{
  ts_all a;
  char err[TY_ERRLEN];
  CHECK(read_text(minimal, &a, 1, err) == 0);
  CHECK_NEAR(a.ang, HX_PI / 2, 1e-15);
  CHECK(a.val == 2 && a.i == 3 && a.u == 4 && a.flag == 1 && a.mode == 2 && a.twice == 0);
  CHECK_STR(a.label, "none");
  CHECK(a.v3[0] == 0 && a.mat[0] == 0 && a.n_points == 0 && a.band.hi == 100);
  CHECK(a.rot[0] == 1 && a.rot[4] == 1 && a.rot[8] == 1);   // no rotation
}

/* one key replaced in the minimal text: the exact message */
static void expect_error(const char *extra, const char *want)
{
  char text[1024];
  snprintf(text, sizeof(text), "%s%s", minimal, extra);
  ts_all a;
  char err[TY_ERRLEN];
  CHECK(read_text(text, &a, 1, err) == -1);
  CHECK_STR(err, want);
}

static void test_errors(void)
{
  expect_error("num2: 1\n", "t.yaml:5: num2: unknown key (valid keys: num, ang, val, i, u, flag, label, mode, v3, a3, "
               "rot, mat, size, range, band, items, points, twice)");
  expect_error("mode: maybe\n", "t.yaml:5: mode: unknown value 'maybe' (valid: off, on, auto)");
  expect_error("mode: [on]\n", "t.yaml:5: mode: expected one of off, on, auto, got a sequence");
  expect_error("i: -1\n", "t.yaml:5: i: must be >= 0 (got -1)");
  expect_error("i: 1.5\n", "t.yaml:5: i: expected an integer, got '1.5'");
  expect_error("i: 99999999999\n", "t.yaml:5: i: integer out of range [-2147483648, 2147483647] (got 99999999999)");
  expect_error("u: -1\n", "t.yaml:5: u: integer out of range [0, 4294967295] (got -1)");
  expect_error("ang: .inf\n", "t.yaml:5: ang: must be finite (got .inf)");
  expect_error("ang: '5'\n", "t.yaml:5: ang: expected a number, got the quoted string '5'");
  expect_error("ang: 1e999\n", "t.yaml:5: ang: number out of range (got 1e999)");
  expect_error("ang: 0x10\n", "t.yaml:5: ang: expected a number, got '0x10'");
  expect_error("flag: yes\n", "t.yaml:5: flag: expected true or false, got 'yes'");
  expect_error("label: toolongtext\n", "t.yaml:5: label: too long (at most 7 characters)");
  expect_error("label: [a]\n", "t.yaml:5: label: expected a string, got a sequence");
  expect_error("v3: [1, 2]\n", "t.yaml:5: v3: expected a list of 3 numbers, got 2");
  expect_error("v3: [1, x, 3]\n", "t.yaml:5: v3[1]: expected a number, got 'x'");
  expect_error("size: []\n", "t.yaml:5: size: expected a list of 1 to 3 numbers, got 0");
  expect_error("mat: [1, 2]\n", "t.yaml:5: mat: expected [Jxx, Jyy, Jzz] or three rows [[..], [..], [..]]");
  expect_error("mat: [[1, 0, 0], [0, 1], [0, 0, 1]]\n", "t.yaml:5: mat[1]: expected a list of 3 numbers, got 2");
  expect_error("twice: 101\n", "t.yaml:5: twice: integer out of range [0, 100] (got 101)");
  expect_error("points: [{x: 1}, {x: 2}, {x: 3}, {x: 4}, {x: 5}]\n", "t.yaml:5: points: expected 0 to 4 items, got 5");
  expect_error("points: {x: 1}\n", "t.yaml:5: points: expected a sequence, got a mapping");
  // replaced keys of the minimal text: it comes first, so a second `band` or `range` is a duplicate;
  // these use texts of their own
  ts_all a;
  char err[TY_ERRLEN];
  CHECK(read_text("num: 0\nrange: [1, 2]\nband: {lo: 1}\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:1: num: must be > 0 (got 0)");
  CHECK(read_text("num: 1\nrange: [2, 1]\nband: {lo: 1}\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:2: range: must be [min, max] with min < max (got [2, 1])");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband:\n  lo: 5\n  hi: 2\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:5: band.hi: must be > lo (got 2 <= 5)");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband: {lo: 1, mid: 2}\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:3: band.mid: unknown key for a band (valid keys: lo, hi)");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband:\n  hi: 2\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:3: band.lo: missing key");   // a missing key: the line of its mapping
  CHECK(read_text("range: [1, 2]\nband: {lo: 1}\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:1: num: missing key");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband: {lo: 1}\nitems: []\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:4: items: expected 1 to 3 items, got 0");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband: {lo: 1}\nitems:\n  - {name: a}\n  - {count: 0, name: b}\n", &a, 1,
                  err) == -1);
  CHECK_STR(err, "t.yaml:6: items[1].count: must be >= 1 (got 0)");
  CHECK(read_text("num: 1\nrange: [1, 2]\nband: 3\nitems: [{name: a}]\n", &a, 1, err) == -1);
  CHECK_STR(err, "t.yaml:3: band: expected a mapping, got a scalar");
}

/* hx_yat_key: the key's node, or where it would be */
static void test_at_key(void)
{
  char err[TY_ERRLEN];
  hx_yld ld;
  hx_ynode *root = ty_parse(&ld, err, "a:\n  b: 1\n");
  hx_ynode *a = root ? hx_ymap_get(root, "a") : NULL;
  CHECK(a && hx_yat_key(a, root, "b") == a->item[0] && hx_yat_key(a, root, "c") == a);
  CHECK(hx_yat_key(NULL, root, "c") == root);
  hx_yld_free(&ld);
}

int main(void)
{
  test_full();
  test_defaults();
  test_errors();
  test_at_key();
  return hx_check_done();
}
