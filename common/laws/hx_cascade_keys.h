/* hx_cascade_keys: the keys of a `cascade:` section, as data.
 *
 * The one table of the cascade's settable keys (name, unit scale, range, how
 * many numbers), shared by the scenario loader (which validates a scenario's
 * `cascade:` section with file:line:key messages) and by hx_cascade_cfg
 * (which lays a section over a config). It lives apart from hx_cascade_cfg.c
 * so that the scenario library can check keys without linking the
 * controllers. No derivation here: storing a key changes that field only.
 */
#ifndef HX_CASCADE_KEYS_H
#define HX_CASCADE_KEYS_H

#include <stddef.h>

#include "hx_cascade.h"

#define HX_CASC_MAX_VALUES 9      /* most numbers one key takes (an inertia as three rows) */
#define HX_CASC_MAX_SETTINGS 32   /* keys of one `cascade:` section */
#define HX_CASC_KEY_MAX 32        /* bytes of one such key's name */

/* One key of a `cascade:` section as given, already checked. */
typedef struct {
  char key[HX_CASC_KEY_MAX];      /* key name */
  double v[HX_CASC_MAX_VALUES];   /* its numbers in file units (degrees where the key says; bools 0/1) */
  int nv;                         /* how many of them */
  int line;                       /* line of the key in its file, for messages */
} hx_cascade_setting;

typedef enum { HX_CKEY_BOOL, HX_CKEY_SCALAR, HX_CKEY_VEC3, HX_CKEY_INERTIA } hx_cascade_key_kind;
/* when a key is applied and what it re-derives: timing (bandwidths, gains), vehicle and
 * bandwidth (gains), gain (nothing) */
typedef enum { HX_CKEY_TIMING, HX_CKEY_VEHICLE, HX_CKEY_BANDWIDTH, HX_CKEY_GAIN } hx_cascade_key_class;

/* One key of the `cascade:` section. */
typedef struct {
  const char *name;             /* key in the file */
  hx_cascade_key_class cls;     /* when it is applied and what it re-derives */
  hx_cascade_key_kind kind;     /* how many numbers it takes */
  size_t offset;                /* bytes, field in hx_cascade_cfg */
  double scale;                 /* file units to config units (deg to rad) */
  double lo;                    /* smallest value allowed (file units) */
  int strict;                   /* 1: the value must be > lo; 0: >= lo */
} hx_cascade_key;

/* the key of that name, or NULL */
const hx_cascade_key *hx_cascade_key_find(const char *name);

/* the valid keys, comma-separated, into buf (for "unknown key" messages) */
void hx_cascade_key_list(char *buf, size_t len);

/* check nv numbers (file units; bools as 0/1) for key k: count, range, and for an inertia
 * symmetric positive definite. Returns 0, or -1 with a message (without the key) in msg */
int hx_cascade_key_check(const hx_cascade_key *k, const double *v, int nv, char *msg, size_t len);

/* store checked numbers into their field of cfg (scaled to config units; nothing re-derived) */
void hx_cascade_key_store(hx_cascade_cfg *cfg, const hx_cascade_key *k, const double *v, int nv);

/* "KEY: unknown key (valid keys: ...)" into msg; returns -1 */
int hx_cascade_key_unknown(const char *key, char *msg, size_t len);

/* lay settings (a `cascade:` section as given, n of them, from file `name`) over cfg in classes:
 * timing (then bandwidths follow), vehicle and bandwidths (then the gains follow), then explicit
 * gains; returns 0, or -1 with "name:line: cascade.key: message" in err and cfg unchanged
 * (defined in hx_cascade_cfg.c, with the other functions that re-derive gains) */
int hx_cascade_apply_settings(const hx_cascade_setting *set, int n, hx_cascade_cfg *cfg,
                              const char *name, char *err, size_t errlen);

#endif
