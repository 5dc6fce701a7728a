/* hx_ytree: a YAML document as a small tree that remembers where every node came from.
 *
 * Each node keeps its source (a file, or a `--set` setting) and its 1-based line, so that
 * every message a reader gives names "FILE:LINE: KEY: message". The loader (hx_yld) owns the
 * memory of every tree it builds (one pool, freed at once), the list of sources, the dotted
 * key of the node being read, and the first message written (the first error wins).
 */
#ifndef HX_YTREE_H
#define HX_YTREE_H

#include <stdarg.h>
#include <stddef.h>

#define HX_YKEY_MAX 256       /* longest dotted key in a message */
#define HX_YMSG_MAX 768       /* longest message body */
#define HX_YKEY_SEGS 32       /* most segments of a dotted key */

/* The loader's limits, so that no input costs more than a few tens of MB and a fraction of a
 * second before its message (docs/scenario.md, "Limits"); each refusal names the file, the line
 * and the limit. */
#define HX_YTEXT_MAX (256L << 10) /* bytes of one file or text (256 KiB) */
#define HX_YNODES_MAX 100000L     /* nodes of one load: every file, base and setting, aliases' copies */
#define HX_YALIAS_MAX 10000L      /* nodes copied by aliases in one load */
#define HX_YDEPTH_MAX 64          /* nested sequences and mappings */
#define HX_YKEYS_MAX 1000         /* keys of one mapping (duplicates are looked for among them) */

/* one segment of a dotted key ("a.b[2].c" has four): a name, or an index */
typedef struct {
  char name[HX_YKEY_MAX];  /* the key (segments that are not indices) */
  int index;               /* the index (segments that are), >= 0 */
  int is_index;            /* 1 for "[i]" */
} hx_ykey_seg;

typedef enum { HX_YSCALAR = 0, HX_YSEQ, HX_YMAP } hx_ykind;

typedef struct hx_ynode hx_ynode;
struct hx_ynode {
  hx_ykind kind;     /* scalar, sequence or mapping */
  int src;           /* index of the source (file or --set) it came from */
  int line;          /* 1-based line in that source */
  int plain;         /* scalar: 1 if written plain (unquoted); numbers must be */
  char *text;        /* scalar: its content (NUL-terminated, never modified) */
  int n, cap;        /* sequence / mapping: number of items, room */
  hx_ynode **item;   /* sequence: items; mapping: values (n of them) */
  char **key;        /* mapping: keys (n of them) */
  int *key_line;     /* mapping: 1-based line of each key (in the value's source) */
};

union hx_ychunk;

/* the loader: messages, memory, sources, and the key being read */
typedef struct {
  char *err;                  /* message buffer of the caller (may be NULL) */
  size_t errlen;              /* its size, bytes */
  int failed;                 /* 1 once a message is written: the first error wins */
  union hx_ychunk *pool;      /* every allocation, freed by hx_yld_free */
  const char **src;           /* name of each source, as the user named it (nsrc of them) */
  int nsrc, srccap;           /* sources so far, room */
  char key[HX_YKEY_MAX];      /* dotted key of the node being read ("a.b[2].c") */
  size_t klen;                /* its length, bytes */
  double vscale;              /* unit of the values being read (1, or deg -> rad); HX_FT_VAL */
  long nodes;                 /* nodes built so far, aliases' copies included (HX_YNODES_MAX) */
  long alias_nodes;           /* nodes copied by aliases so far (HX_YALIAS_MAX) */
} hx_yld;

/* start a loader writing its messages to err (err may be NULL) */
void hx_yld_init(hx_yld *ld, char *err, size_t errlen);

/* free everything the loader allocated (every tree it built) */
void hx_yld_free(hx_yld *ld);

/* record "SRC:LINE: KEY: ..." unless a message is recorded already; returns -1 */
int hx_yld_vmsg(hx_yld *ld, int src, int line, const char *key, const char *fmt, va_list ap);

/* a message at a source and line, naming `key` (not the current key); returns -1 */
__attribute__((format(printf, 5, 6)))
int hx_yerr_at(hx_yld *ld, int src, int line, const char *key, const char *fmt, ...);

/* a message about the current key, located at node `at`; returns -1 */
__attribute__((format(printf, 3, 4)))
int hx_yfail(hx_yld *ld, const hx_ynode *at, const char *fmt, ...);

/* zeroed memory from the loader's pool, or NULL with a message */
void *hx_yalloc(hx_yld *ld, size_t n);

/* a NUL-terminated copy of s (len bytes) in the pool, or NULL with a message */
char *hx_ystrndup(hx_yld *ld, const char *s, size_t len);

/* register a source name (a file, "--set"); returns its index, or -1 */
int hx_yld_add_src(hx_yld *ld, const char *name);

/* append ".key" to the current key; returns the length to restore with hx_ykey_pop */
size_t hx_ykey_push(hx_yld *ld, const char *key);

/* append "[i]" to the current key; returns the length to restore with hx_ykey_pop */
size_t hx_ykey_push_index(hx_yld *ld, int i);

/* restore the current key to an earlier length */
void hx_ykey_pop(hx_yld *ld, size_t mark);

/* a new empty node of the given kind at a source and line, or NULL (with a message past
 * HX_YNODES_MAX nodes) */
hx_ynode *hx_ynode_new(hx_yld *ld, hx_ykind kind, int src, int line);

/* append an item (key NULL) to a sequence, or a key/value pair to a mapping */
int hx_ynode_append(hx_yld *ld, hx_ynode *n, char *key, int key_line, hx_ynode *val);

/* a deep copy of a node (for YAML aliases), or NULL */
hx_ynode *hx_ynode_copy(hx_yld *ld, const hx_ynode *n);

/* what a node is, for "got ..." in messages ("a mapping", "a sequence", "a scalar") */
const char *hx_ynode_what(const hx_ynode *n);

/* index of key in a mapping, or -1 (also when map is NULL or not a mapping) */
int hx_ymap_find(const hx_ynode *map, const char *key);

/* value of key in a mapping, or NULL */
hx_ynode *hx_ymap_get(const hx_ynode *map, const char *key);

/* drop key from a mapping (no-op if absent) */
void hx_ymap_remove(hx_ynode *map, const char *key);

/* 1 if `over` laid onto `base` merges into it (two mappings of the same `kind` / `shape`), 0 if
 * it replaces it */
int hx_ymerges(const hx_ynode *base, const hx_ynode *over);

/* lay `over` onto `dst` (both mappings): mappings merge key by key, anything else replaces */
int hx_ytree_merge(hx_yld *ld, hx_ynode *dst, const hx_ynode *over);

/* split a dotted key with [i] indices ("a.b[2].c", len bytes) into at most max segments;
 * returns the count, or -1 if malformed */
int hx_ykey_split(const char *key, size_t len, hx_ykey_seg *seg, int max);

/* the node a dotted key with [i] indices names under root ("arm.joints[2].origin[0]"), or NULL */
hx_ynode *hx_yat_path(const hx_ynode *root, const char *key);

#endif
