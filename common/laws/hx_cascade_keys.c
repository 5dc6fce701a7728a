/* hx_cascade_keys: the keys of a `cascade:` section (see the header). */
#include "hx_cascade_keys.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_math.h"

#define DEG (HX_PI / 180.0)
#define F(field) offsetof(hx_cascade_cfg, field)
#define T HX_CKEY_TIMING
#define V HX_CKEY_VEHICLE
#define B HX_CKEY_BANDWIDTH
#define G HX_CKEY_GAIN
static const hx_cascade_key casc_keys[] = {
  {"use_massprops", V, HX_CKEY_BOOL, F(use_massprops), 1, 0, 0},
  {"alloc_about_cg", V, HX_CKEY_BOOL, F(alloc_about_cg), 1, 0, 0},
  {"period", T, HX_CKEY_SCALAR, F(period), 1, 0, 1},
  {"tau_act", T, HX_CKEY_SCALAR, F(tau_act), 1, 0, 0},
  {"mass", V, HX_CKEY_SCALAR, F(mass), 1, 0, 1},
  {"inertia", V, HX_CKEY_INERTIA, F(inertia), 1, -INFINITY, 0},
  {"bw_rate", B, HX_CKEY_SCALAR, F(bw_rate), 1, 0, 1},
  {"bw_att", B, HX_CKEY_SCALAR, F(bw_att), 1, 0, 1},
  {"bw_pos", B, HX_CKEY_SCALAR, F(bw_pos), 1, 0, 1},
  {"ff_lead", G, HX_CKEY_SCALAR, F(ff_lead), 1, 0, 0},
  {"pos_kp", G, HX_CKEY_VEC3, F(pos_kp), 1, 0, 0},
  {"pos_ki", G, HX_CKEY_VEC3, F(pos_ki), 1, 0, 0},
  {"pos_kd", G, HX_CKEY_VEC3, F(pos_kd), 1, 0, 0},
  {"pos_int_lim", G, HX_CKEY_VEC3, F(pos_int_lim), 1, 0, 0},
  {"tilt_max", G, HX_CKEY_SCALAR, F(tilt_max), DEG, 0, 1},
  {"thrust_min", G, HX_CKEY_SCALAR, F(thrust_min), 1, 0, 0},
  {"att_kp", G, HX_CKEY_VEC3, F(att_kp), 1, 0, 0},
  {"rate_max", G, HX_CKEY_VEC3, F(rate_max), DEG, 0, 1},
  {"att_ff", G, HX_CKEY_SCALAR, F(att_ff), 1, 0, 0},
  {"att_ff_tau", G, HX_CKEY_SCALAR, F(att_ff_tau), 1, 0, 0},
  {"rate_kp", G, HX_CKEY_VEC3, F(rate_kp), 1, 0, 0},
  {"rate_ki", G, HX_CKEY_VEC3, F(rate_ki), 1, 0, 0},
  {"rate_kd", G, HX_CKEY_VEC3, F(rate_kd), 1, 0, 0},
  {"rate_d_tau", G, HX_CKEY_SCALAR, F(rate_d_tau), 1, 0, 0},
  {"rate_int_lim", G, HX_CKEY_VEC3, F(rate_int_lim), 1, 0, 0},
};
#undef F
#undef T
#undef V
#undef B
#undef G
#define N_KEYS ((int)(sizeof(casc_keys) / sizeof(casc_keys[0])))

const hx_cascade_key *hx_cascade_key_find(const char *name)
{
  for (int i = 0; name && i < N_KEYS; i++)
    if (strcmp(casc_keys[i].name, name) == 0)
      return &casc_keys[i];
  return NULL;
}

void hx_cascade_key_list(char *buf, size_t len)
{
  size_t used = 0;
  if (len == 0)
    return;
  buf[0] = 0;
  for (int i = 0; i < N_KEYS && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", casc_keys[i].name);
    used += w > 0 ? (size_t)w : 0;
  }
}

/* an inertia given as three moments or three rows, as a full matrix */
static void inertia_matrix(const double *v, int nv, double J[9])
{
  for (int i = 0; i < 9; i++)
    J[i] = nv == 3 ? (i % 4 == 0 ? v[i / 4] : 0) : v[i];
}

int hx_cascade_key_check(const hx_cascade_key *k, const double *v, int nv, char *msg, size_t len)
{
  int count_ok = (k->kind == HX_CKEY_BOOL || k->kind == HX_CKEY_SCALAR) ? nv == 1
                 : k->kind == HX_CKEY_VEC3 ? (nv == 1 || nv == 3)
                                           : (nv == 3 || nv == 9);
  if (!count_ok) {
    const char *want = k->kind == HX_CKEY_VEC3 ? "a number or [x, y, z]"
                       : k->kind == HX_CKEY_INERTIA ? "[Jxx, Jyy, Jzz] or three rows"
                       : k->kind == HX_CKEY_BOOL ? "true or false" : "a number";
    snprintf(msg, len, "expected %s (got %d numbers)", want, nv);
    return -1;
  }
  for (int i = 0; i < nv; i++) {
    if (!isfinite(v[i]) || (k->strict ? !(v[i] > k->lo) : !(v[i] >= k->lo))) {
      snprintf(msg, len, "must be %s %g (got %g)", k->strict ? ">" : ">=", k->lo, v[i]);
      return -1;
    }
  }
  if (k->kind == HX_CKEY_INERTIA) {
    double J[9];
    inertia_matrix(v, nv, J);
    if (hx_m3_asymmetry(J) > 1e-9 || !hx_m3_is_spd(J)) {
      snprintf(msg, len, "must be symmetric and positive definite");
      return -1;
    }
  }
  return 0;
}

void hx_cascade_key_store(hx_cascade_cfg *cfg, const hx_cascade_key *k, const double *v, int nv)
{
  char *base = (char *)cfg + k->offset;
  double *d = (double *)base;
  if (k->kind == HX_CKEY_BOOL)
    *(int *)base = v[0] != 0;
  else if (k->kind == HX_CKEY_SCALAR)
    d[0] = v[0] * k->scale;
  else if (k->kind == HX_CKEY_VEC3)
    for (int i = 0; i < 3; i++)
      d[i] = v[nv == 1 ? 0 : i] * k->scale;
  else
    inertia_matrix(v, nv, d);
}

int hx_cascade_key_unknown(const char *key, char *msg, size_t len)
{
  char keys[512];
  hx_cascade_key_list(keys, sizeof(keys));
  snprintf(msg, len, "%s: unknown key (valid keys: %s)", key ? key : "?", keys);
  return -1;
}
