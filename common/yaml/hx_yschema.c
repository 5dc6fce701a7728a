/* hx_yschema: scalar values, and the table-driven reader of mappings and sequences. */
#include "hx_yschema.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_math.h"

/* ---------------------------------------------------------- scalar values */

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
int hx_yval_number(hx_yld *ld, const hx_ynode *n, int allow_inf, double *v)
{
  if (n->kind != HX_YSCALAR) {
    return hx_yfail(ld, n, "expected a number, got %s", hx_ynode_what(n));
  }
  if (!n->plain) {
    return hx_yfail(ld, n, "expected a number, got the quoted string '%s'", n->text);
  }
  int inf = is_inf(n->text);
  if (inf) {
    if (!allow_inf) {
      return hx_yfail(ld, n, "must be finite (got %s)", n->text);
    }
    *v = inf * INFINITY;
    return 0;
  }
  if (!is_decimal(n->text)) {
    return hx_yfail(ld, n, "expected a number, got '%s'", n->text);
  }
  errno = 0;
  *v = strtod(n->text, NULL);
  if (!isfinite(*v)) {
    return hx_yfail(ld, n, "number out of range (got %s)", n->text);
  }
  return 0;
}

/* an integer in [lo, hi] from a plain scalar */
int hx_yval_integer(hx_yld *ld, const hx_ynode *n, long long lo, long long hi, long long *v)
{
  if (n->kind != HX_YSCALAR) {
    return hx_yfail(ld, n, "expected an integer, got %s", hx_ynode_what(n));
  }
  const char *p = n->text + (n->text[0] == '-' || n->text[0] == '+');
  int ok = n->plain && *p;
  for (; ok && *p; p++) {
    ok = *p >= '0' && *p <= '9';
  }
  if (!ok) {
    return hx_yfail(ld, n, "expected an integer, got '%s'", n->text);
  }
  errno = 0;
  *v = strtoll(n->text, NULL, 10);
  if (errno == ERANGE || *v < lo || *v > hi) {
    return hx_yfail(ld, n, "integer out of range [%lld, %lld] (got %s)", lo, hi, n->text);
  }
  return 0;
}

/* true / false (YAML 1.2 core schema spellings) */
int hx_yval_bool(hx_yld *ld, const hx_ynode *n, int *v)
{
  static const char *const t[] = {"true", "True", "TRUE"}, *const f[] = {"false", "False", "FALSE"};
  if (n->kind == HX_YSCALAR && n->plain) {
    for (int i = 0; i < 3; i++) {
      if (strcmp(n->text, t[i]) == 0 || strcmp(n->text, f[i]) == 0) {
        *v = strcmp(n->text, t[i]) == 0;
        return 0;
      }
    }
  }
  return hx_yfail(ld, n, "expected true or false, got %s%s%s", n->kind == HX_YSCALAR ? "'" : "",
                  n->kind == HX_YSCALAR ? n->text : hx_ynode_what(n), n->kind == HX_YSCALAR ? "'" : "");
}

/* a string of at most cap - 1 bytes */
int hx_yval_string(hx_yld *ld, const hx_ynode *n, char *dst, size_t cap)
{
  if (n->kind != HX_YSCALAR) {
    return hx_yfail(ld, n, "expected a string, got %s", hx_ynode_what(n));
  }
  if (strlen(n->text) >= cap) {
    return hx_yfail(ld, n, "too long (at most %zu characters)", cap - 1);
  }
  snprintf(dst, cap, "%s", n->text);
  return 0;
}

/* the index of a name in a NULL-terminated list */
int hx_yval_enum(hx_yld *ld, const hx_ynode *n, const char *const *names, int *v)
{
  if (n->kind == HX_YSCALAR) {
    for (int i = 0; names[i]; i++) {
      if (strcmp(n->text, names[i]) == 0) {
        *v = i;
        return 0;
      }
    }
  }
  char valid[HX_YMSG_MAX / 2] = "";
  size_t used = 0;
  for (int i = 0; names[i] && used < sizeof(valid); i++) {
    int w = snprintf(valid + used, sizeof(valid) - used, "%s%s", i ? ", " : "", names[i]);
    used += w > 0 ? (size_t)w : 0;
  }
  if (n->kind != HX_YSCALAR) {
    return hx_yfail(ld, n, "expected one of %s, got %s", valid, hx_ynode_what(n));
  }
  return hx_yfail(ld, n, "unknown value '%s' (valid: %s)", n->text, valid);
}

/* a sequence of exactly `count` numbers (count 0: 1..max numbers), each times scale */
int hx_yval_numbers(hx_yld *ld, const hx_ynode *n, int count, int max, double scale, double *v)
{
  if (n->kind != HX_YSEQ || (count && n->n != count) || (!count && (n->n < 1 || n->n > max))) {
    char range[32];
    snprintf(range, sizeof(range), count ? "%d" : "1 to %d", count ? count : max);
    if (n->kind == HX_YSEQ) {
      return hx_yfail(ld, n, "expected a list of %s numbers, got %d", range, n->n);
    }
    return hx_yfail(ld, n, "expected a list of %s numbers, got %s", range, hx_ynode_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    size_t mark = hx_ykey_push_index(ld, i);
    int rc = hx_yval_number(ld, n->item[i], 0, &v[i]);
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    v[i] *= scale;
  }
  return 0;
}

/* a 3x3 matrix: three principal moments [a, b, c], or three rows of three */
int hx_yval_mat3(hx_yld *ld, const hx_ynode *n, double m[9])
{
  hx_m3_zero(m);
  if (n->kind == HX_YSEQ && n->n == 3 && n->item[0]->kind == HX_YSCALAR) {
    double d[3];
    if (hx_yval_numbers(ld, n, 3, 3, 1, d) < 0) {
      return -1;
    }
    m[0] = d[0], m[4] = d[1], m[8] = d[2];
    return 0;
  }
  if (n->kind != HX_YSEQ || n->n != 3) {
    return hx_yfail(ld, n, "expected [Jxx, Jyy, Jzz] or three rows [[..], [..], [..]]");
  }
  for (int r = 0; r < 3; r++) {
    size_t mark = hx_ykey_push_index(ld, r);
    int rc = hx_yval_numbers(ld, n->item[r], 3, 3, 1, m + 3 * r);
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return 0;
}

/* ------------------------------------------------------ the schema tables */

/* apply a range rule to a number (v in file units) */
static int check_num(hx_yld *ld, const hx_ynode *n, hx_ycheck ck, double v)
{
  if ((ck == HX_CK_POS && !(v > 0)) || (ck == HX_CK_NONNEG && !(v >= 0)) || (ck == HX_CK_GE1 && !(v >= 1))) {
    return hx_yfail(ld, n, "must be %s (got %g)", ck == HX_CK_POS ? "> 0" : ck == HX_CK_NONNEG ? ">= 0" : ">= 1", v);
  }
  return 0;
}

/* a number field: read, range-checked in file units, scaled and stored */
static int read_num(hx_yld *ld, const hx_yfield *f, const hx_ynode *n, double *dst)
{
  double v = f->def;
  if (n && hx_yval_number(ld, n, f->check == HX_CK_INF, &v) < 0) {
    return -1;
  }
  if (n && check_num(ld, n, f->check, v) < 0) {
    return -1;
  }
  *dst = f->type == HX_FT_ANG ? hx_deg2rad(v) : f->type == HX_FT_VAL ? v * ld->vscale : v;
  return 0;
}

/* an integer field */
static int read_int(hx_yld *ld, const hx_yfield *f, const hx_ynode *n, void *dst)
{
  long long v = (long long)f->def;
  long long lo = f->type == HX_FT_UINT ? 0 : INT_MIN, hi = f->type == HX_FT_UINT ? UINT_MAX : INT_MAX;
  if (n && hx_yval_integer(ld, n, lo, hi, &v) < 0) {
    return -1;
  }
  if (n && check_num(ld, n, f->check, (double)v) < 0) {
    return -1;
  }
  if (f->type == HX_FT_UINT) {
    *(unsigned *)dst = (unsigned)v;
  } else {
    *(int *)dst = (int)v;
  }
  return 0;
}

/* [lo, hi] in degrees to two adjacent doubles in radians */
static int read_range(hx_yld *ld, const hx_ynode *n, double *dst)
{
  double v[2];
  if (hx_yval_numbers(ld, n, 2, 2, 1, v) < 0) {
    return -1;
  }
  if (!(v[0] < v[1])) {
    return hx_yfail(ld, n, "must be [min, max] with min < max (got [%g, %g])", v[0], v[1]);
  }
  dst[0] = hx_deg2rad(v[0]);
  dst[1] = hx_deg2rad(v[1]);
  return 0;
}


/* the vector-like fields */
static int read_array(hx_yld *ld, const hx_yfield *f, const hx_ynode *n, void *dst)
{
  double *d = dst;
  switch (f->type) {
  case HX_FT_VEC3:
  case HX_FT_ANG3:
    if (!n) {
      hx_v3_zero(d);
      return 0;
    }
    return hx_yval_numbers(ld, n, 3, 3, f->type == HX_FT_ANG3 ? hx_deg2rad(1) : 1, d);
  case HX_FT_EULER: {
    double e[3] = {0, 0, 0};
    if (n && hx_yval_numbers(ld, n, 3, 3, hx_deg2rad(1), e) < 0) {
      return -1;
    }
    hx_m3_from_euler(d, e[0], e[1], e[2]);
    return 0;
  }
  case HX_FT_MAT3:
    hx_m3_zero(d);
    return n ? hx_yval_mat3(ld, n, d) : 0;
  case HX_FT_SIZE:
    hx_v3_zero(d);
    return n ? hx_yval_numbers(ld, n, 0, 3, 1, d) : 0;
  default:
    return hx_yfail(ld, n, "internal: not an array field");
  }
}

/* one field from its node (NULL: absent, take the default) */
static int read_field(hx_yld *ld, const hx_yfield *f, hx_ynode *n, const hx_ynode *parent, void *base)
{
  void *dst = (char *)base + f->off;
  switch (f->type) {
  case HX_FT_NUM:
  case HX_FT_ANG:
  case HX_FT_VAL:
    return read_num(ld, f, n, dst);
  case HX_FT_INT:
  case HX_FT_UINT:
    return read_int(ld, f, n, dst);
  case HX_FT_BOOL:
    *(int *)dst = (int)f->def;
    return n ? hx_yval_bool(ld, n, dst) : 0;
  case HX_FT_STR:
    if (!n) {
      snprintf(dst, f->cap, "%s", f->defs ? f->defs : "");
      return 0;
    }
    return hx_yval_string(ld, n, dst, f->cap);
  case HX_FT_ENUM:
    *(int *)dst = (int)f->def;
    return n ? hx_yval_enum(ld, n, f->names, dst) : 0;
  case HX_FT_RANGE:
    return read_range(ld, n, dst);
  case HX_FT_SUB:
    return hx_yread_map(ld, n, parent, f->sub, dst);
  case HX_FT_LIST:
    return n ? hx_yread_list(ld, n, f->list, base) : 0;
  case HX_FT_CUSTOM:
    return f->custom(ld, n, parent, dst);
  default:
    return read_array(ld, f, n, dst);
  }
}

/* "unknown key" unless every key of the mapping is in the table */
static int check_keys(hx_yld *ld, const hx_ynode *map, const hx_ytable *tab)
{
  for (int i = 0; i < map->n; i++) {
    int known = 0;
    for (int j = 0; j < tab->n && !known; j++) {
      known = strcmp(map->key[i], tab->f[j].key) == 0;
    }
    if (known) {
      continue;
    }
    char valid[HX_YMSG_MAX / 2] = "";
    size_t used = 0;
    for (int j = 0; j < tab->n && used < sizeof(valid); j++) {
      int w = snprintf(valid + used, sizeof(valid) - used, "%s%s", j ? ", " : "", tab->f[j].key);
      used += w > 0 ? (size_t)w : 0;
    }
    size_t mark = hx_ykey_push(ld, map->key[i]);
    hx_yerr_at(ld, map->item[i]->src, map->key_line[i], ld->key, "unknown key%s%s (valid keys: %s)",
               tab->what ? " for " : "", tab->what ? tab->what : "", valid);
    hx_ykey_pop(ld, mark);
    return -1;
  }
  return 0;
}

/* a mapping through its table; map NULL: absent (defaults, and missing keys reported at parent) */
int hx_yread_map(hx_yld *ld, hx_ynode *map, const hx_ynode *parent, const hx_ytable *tab, void *base)
{
  if (map && map->kind != HX_YMAP) {
    return hx_yfail(ld, map, "expected a mapping, got %s", hx_ynode_what(map));
  }
  if (map && check_keys(ld, map, tab) < 0) {
    return -1;
  }
  const hx_ynode *at = map ? map : parent;
  for (int j = 0; j < tab->n; j++) {
    const hx_yfield *f = &tab->f[j];
    hx_ynode *n = hx_ymap_get(map, f->key);
    size_t mark = hx_ykey_push(ld, f->key);
    int rc = !n && f->req ? hx_yfail(ld, at, "missing key") : read_field(ld, f, n, at, base);
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return tab->check ? tab->check(ld, map, parent, base) : 0;
}

/* a sequence of table-described elements */
int hx_yread_list(hx_yld *ld, hx_ynode *n, const hx_ylist *ls, void *base)
{
  if (n->kind != HX_YSEQ) {
    return hx_yfail(ld, n, "expected a sequence, got %s", hx_ynode_what(n));
  }
  if (n->n < ls->min || n->n > ls->max) {
    return hx_yfail(ld, n, "expected %d to %d items, got %d", ls->min, ls->max, n->n);
  }
  max_align_t tmp[HX_YLIST_SCRATCH / sizeof(max_align_t)];   // one element of a list with a store function
  if (ls->store && ls->size > sizeof(tmp)) {
    return hx_yfail(ld, n, "internal: list element larger than %zu bytes", sizeof(tmp));
  }
  for (int i = 0; i < n->n; i++) {
    void *elem = ls->store ? (void *)tmp : (char *)base + ls->arr_off + (size_t)i * ls->size;
    memset(elem, 0, ls->size);
    size_t mark = hx_ykey_push_index(ld, i);
    int rc = hx_yread_map(ld, n->item[i], n, ls->elem, elem);
    hx_ykey_pop(ld, mark);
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
const hx_ynode *hx_yat_key(const hx_ynode *map, const hx_ynode *parent, const char *key)
{
  const hx_ynode *n = hx_ymap_get(map, key);
  return n ? n : map ? map : parent;
}

/* a message naming `key` under the current key, located at that key's node (or the map) */
int hx_yfail_key(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, const char *key,
                 const char *fmt, ...)
{
  size_t mark = hx_ykey_push(ld, key);
  const hx_ynode *at = hx_yat_key(map, parent, key);
  va_list ap;
  va_start(ap, fmt);
  hx_yld_vmsg(ld, at->src, at->line, ld->key, fmt, ap);
  va_end(ap);
  hx_ykey_pop(ld, mark);
  return -1;
}

