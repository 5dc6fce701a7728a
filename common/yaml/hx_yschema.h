/* hx_yschema: a tree read into a C struct through tables of fields.
 *
 * A table lists a mapping's keys: for each, how its value is read (number, angle in degrees,
 * integer, bool, string, name from a list, vector, matrix, nested mapping, sequence of
 * mappings, or a custom reader), where it is stored (an offset from the table's base), whether
 * it is required, its default and its range rule. hx_yread_map refuses unknown keys (naming
 * the valid ones), reports missing ones, applies the defaults and then the table's check hook
 * for the rules across fields. The value readers (hx_yval_*) are for custom readers; they
 * name the loader's current key in messages.
 */
#ifndef HX_YSCHEMA_H
#define HX_YSCHEMA_H

#include <stddef.h>
#include "hx_ytree.h"

/* how a field's value is read and stored */
typedef enum {
  HX_FT_NUM = 0,   /* double */
  HX_FT_ANG,       /* double; degrees in the file, radians stored */
  HX_FT_VAL,       /* double in the unit of the values being read (ld->vscale) */
  HX_FT_INT,       /* int */
  HX_FT_UINT,      /* unsigned */
  HX_FT_BOOL,      /* int, 0 or 1 */
  HX_FT_STR,       /* char[cap] */
  HX_FT_ENUM,      /* int, index in `names` */
  HX_FT_VEC3,      /* double[3] */
  HX_FT_ANG3,      /* double[3]; degrees in the file */
  HX_FT_EULER,     /* double[9] rotation matrix from [roll, pitch, yaw] in degrees (ZYX) */
  HX_FT_MAT3,      /* double[9] (hx_yval_mat3) */
  HX_FT_SIZE,      /* double[3] from 1..3 numbers */
  HX_FT_RANGE,     /* two adjacent doubles [lo, hi], degrees in the file, lo < hi */
  HX_FT_SUB,       /* a mapping read with table `sub` at base + off */
  HX_FT_LIST,      /* a sequence described by `list` */
  HX_FT_CUSTOM     /* read by `custom` */
} hx_yftype;

/* the range rule of a number or integer field: none, > 0, >= 0, >= 1, infinities allowed */
typedef enum { HX_CK_NONE = 0, HX_CK_POS, HX_CK_NONNEG, HX_CK_GE1, HX_CK_INF } hx_ycheck;

typedef struct hx_ytable hx_ytable;
typedef struct hx_ylist hx_ylist;

/* one key of a mapping */
typedef struct {
  const char *key;            /* key in the file */
  hx_yftype type;             /* how the value is read and stored */
  size_t off;                 /* where it goes, bytes from the table's base */
  int req;                    /* 1: the key must be present */
  double def;                 /* default of an absent number (file units) / int / bool / enum */
  hx_ycheck check;            /* range rule of a number or integer */
  size_t cap;                 /* HX_FT_STR: size of the char array */
  const char *defs;           /* HX_FT_STR: default */
  const char *const *names;   /* HX_FT_ENUM: valid names, NULL-terminated */
  const hx_ytable *sub;       /* HX_FT_SUB: the mapping's fields */
  const hx_ylist *list;       /* HX_FT_LIST: the sequence's layout */
  int (*custom)(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base); /* HX_FT_CUSTOM */
} hx_yfield;

/* the keys of a mapping */
struct hx_ytable {
  const hx_yfield *f;         /* fields, in reading order */
  int n;                      /* how many */
  const char *what;           /* names the mapping in "unknown key" messages (NULL: plain) */
  /* cross-field rules, after every field is read; map may be NULL (absent, defaults) */
  int (*check)(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base);
};

/* a sequence of mappings: where its elements and their count are stored */
struct hx_ylist {
  const hx_ytable *elem;      /* fields of one element */
  size_t size;                /* bytes of one stored element */
  int min, max;               /* element count range */
  size_t arr_off;             /* first element, bytes from the base */
  size_t count_off;           /* int count, bytes from the base */
  void (*store)(void *base, int i, const void *elem); /* NULL: elements are read in place */
};

/* bytes of one element of a list read through a store function (hx_ylist.store) */
#define HX_YLIST_SCRATCH (64 * sizeof(max_align_t))

/* a table of a static field array */
#define HX_YNELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define HX_YTABLE(f, what, check) {(f), HX_YNELEM(f), (what), (check)}
/* a required field / an optional one with its default */
#define HX_YREQ(k, t, S, m, ck, ...) \
  {.key = (k), .type = (t), .off = offsetof(S, m), .req = 1, .check = (ck), __VA_ARGS__}
#define HX_YOPT(k, t, S, m, ck, d, ...) \
  {.key = (k), .type = (t), .off = offsetof(S, m), .def = (d), .check = (ck), __VA_ARGS__}

/* a number from a plain scalar; infinities (.inf) only if allow_inf */
int hx_yval_number(hx_yld *ld, const hx_ynode *n, int allow_inf, double *v);

/* an integer in [lo, hi] from a plain scalar */
int hx_yval_integer(hx_yld *ld, const hx_ynode *n, long long lo, long long hi, long long *v);

/* true / false (YAML 1.2 core schema spellings) into *v as 1 / 0 */
int hx_yval_bool(hx_yld *ld, const hx_ynode *n, int *v);

/* a string of at most cap - 1 bytes into dst */
int hx_yval_string(hx_yld *ld, const hx_ynode *n, char *dst, size_t cap);

/* the index of the scalar's text in a NULL-terminated list of names */
int hx_yval_enum(hx_yld *ld, const hx_ynode *n, const char *const *names, int *v);

/* a sequence of exactly `count` numbers (count 0: 1..max numbers), each times scale */
int hx_yval_numbers(hx_yld *ld, const hx_ynode *n, int count, int max, double scale, double *v);

/* a 3x3 matrix (row-major): three principal moments [a, b, c], or three rows of three */
int hx_yval_mat3(hx_yld *ld, const hx_ynode *n, double m[9]);

/* a mapping through its table into base; map NULL: absent (defaults, and missing keys
 * reported at parent) */
int hx_yread_map(hx_yld *ld, hx_ynode *map, const hx_ynode *parent, const hx_ytable *tab, void *base);

/* a sequence of table-described elements into base (hx_ylist says where) */
int hx_yread_list(hx_yld *ld, hx_ynode *n, const hx_ylist *ls, void *base);

/* the node of key `key` in map, or the map (or parent) itself where the key is absent */
const hx_ynode *hx_yat_key(const hx_ynode *map, const hx_ynode *parent, const char *key);

/* a message naming `key` under the current key, located at that key's node (or the map) */
__attribute__((format(printf, 5, 6)))
int hx_yfail_key(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, const char *key,
                 const char *fmt, ...);

#endif
