/* hx_cascade_cfg: the cascade's configuration as data, its gains from the vehicle.
 *
 * Gains formula (cascade_bandwidths + hx_cascade_derive), for controller
 * period T_s and motor lag tau_m:
 *   tau_a  = tau_m + T_s / 2          actuator delay the rate loop sees (lag + half a hold)
 *   w_r    = min(1 / (2 tau_a), 30)   rate-loop crossover, rad/s
 *   w_a    = w_r / 3                  attitude bandwidth
 *   w_p    = w_a / 3                  position triple pole
 * The rate loop acts on angular acceleration (the torque is J alpha), so the
 * plant it sees is about e^(-s T_s/2) / (s (tau_m s + 1)) whatever the
 * vehicle, and
 *   rate:      k_p = w_r, k_i = w_r^2 / 2 (the PI zero an octave below
 *              crossover: the integrator is what carries an unknown CG
 *              offset), k_d = w_r tau_a (phase lead that offsets the lag's
 *              atan(w_r tau_a) at crossover), filter tau_d = max(T_s, tau_a / 4);
 *              phase margin about 61 deg and gain margin 12.7 dB at T_s = 50 ms,
 *              tau_m = 50 ms (33 dB at 4 ms), from the frequency response of
 *              that loop;
 *   attitude:  k = w_a on every axis;
 *   position:  (s + w_p)^3 = s^3 + k_d s^2 + k_p s + k_i on the double
 *              integrator: k_d = 3 w_p, k_p = 3 w_p^2, k_i = w_p^3.
 * Limits from the vehicle: the thrust tilt is at most
 * min(35 deg, acos(M g / (0.8 n T_max))), keeping a fifth of the thrust for
 * moments; the rate integrators are bounded by the angular acceleration the
 * rotors can give at hover (hx_alloc_max_moment / J), the rate setpoint by
 * w_a x 30 deg, the position integrators by g tan(tilt_max) / 2 (horizontal)
 * and 0.3 g (vertical). ff_lead defaults to tau_a.
 */
#include <libfyaml.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cascade.h"
#include "hx_math.h"
#include "hx_traj.h"

#define RATE_BW_MAX 30.0         /* rad/s, cap of the rate-loop crossover */
#define TILT_MAX_DEG 35.0        /* deg, cap of the thrust tilt */
#define CASC_MAX_VALUES 9        /* most numbers one key takes (an inertia as rows) */

/* the design bandwidths from the period and the actuator lag */
static void cascade_bandwidths(hx_cascade_cfg *cfg)
{
  double tau_a = fmax(cfg->tau_act, 0.0) + 0.5 * fmax(cfg->period, 0.0);
  cfg->bw_rate = tau_a > 0 ? fmin(1.0 / (2.0 * tau_a), RATE_BW_MAX) : RATE_BW_MAX;
  cfg->bw_att = cfg->bw_rate / 3.0;
  cfg->bw_pos = cfg->bw_att / 3.0;
  cfg->ff_lead = tau_a;
}

/* largest thrust tilt that leaves a fifth of the rotors' total thrust for moments */
static double tilt_limit(const hx_cascade_cfg *cfg)
{
  double kt = hx_rotor_kt(&cfg->rotor);
  double t_all = cfg->rotor.n * kt * cfg->rotor.omega_max * cfg->rotor.omega_max;
  double c = cfg->mass * cfg->gravity / (0.8 * t_all);
  double tilt = hx_deg2rad(TILT_MAX_DEG);
  return (c > 0 && c < 1) ? fmin(tilt, acos(c)) : (c >= 1 ? 0.0 : tilt);
}

/* bound of each rate integrator: the smaller angular acceleration the rotors give about that
 * axis, either way, at the hover collective about O */
static void rate_int_limits(hx_cascade_cfg *cfg)
{
  hx_alloc al;
  double hover = cfg->mass * cfg->gravity;
  int ok = hx_alloc_build(&al, &cfg->rotor, NULL) == 0;
  for (int k = 0; k < 3; k++) {
    double m = 0, j = cfg->inertia[4 * k];
    if (ok)
      m = fmin(hx_alloc_max_moment(&al, hover, HX_AX_MX + k, +1),
               hx_alloc_max_moment(&al, hover, HX_AX_MX + k, -1));
    cfg->rate_int_lim[k] = j > 0 ? m / j : 0;
  }
}

/* gains from the design inputs and the nominal vehicle */
void hx_cascade_derive(hx_cascade_cfg *cfg)
{
  double tau_a = fmax(cfg->tau_act, 0.0) + 0.5 * fmax(cfg->period, 0.0);
  double wr = cfg->bw_rate, wa = cfg->bw_att, wp = cfg->bw_pos;

  for (int k = 0; k < 3; k++) {
    cfg->rate_kp[k] = wr;
    cfg->rate_ki[k] = 0.5 * wr * wr;
    cfg->rate_kd[k] = wr * tau_a;
    cfg->att_kp[k] = wa;
    cfg->rate_max[k] = wa * hx_deg2rad(30.0);
    cfg->pos_kp[k] = 3 * wp * wp;
    cfg->pos_ki[k] = wp * wp * wp;
    cfg->pos_kd[k] = 3 * wp;
  }
  cfg->rate_d_tau = fmax(cfg->period, 0.25 * tau_a);
  cfg->tilt_max = tilt_limit(cfg);
  cfg->thrust_min = 0.1 * cfg->mass * cfg->gravity;
  cfg->pos_int_lim[0] = cfg->pos_int_lim[1] = 0.5 * cfg->gravity * tan(cfg->tilt_max);
  cfg->pos_int_lim[2] = 0.3 * cfg->gravity;
  rate_int_limits(cfg);
}

/* fill cfg from a scenario */
int hx_cascade_defaults(const hx_scenario *sc, hx_cascade_cfg *cfg)
{
  double q0[HX_MAX_JOINTS] = {0};
  hx_massprops mp;

  memset(cfg, 0, sizeof(*cfg));
  cfg->rotor = sc->plant.rotor;
  cfg->gravity = sc->plant.gravity;
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval(&sc->joint[j], 0.0, &q0[j], NULL, NULL);
  hx_arm_massprops(&sc->arm, q0, NULL, NULL, &mp);
  cfg->mass = mp.mass;
  hx_m3_copy(cfg->inertia, mp.J_c);
  cfg->use_massprops = 0;
  cfg->alloc_about_cg = 1;
  cfg->period = sc->dt * sc->ctrl_period;
  cfg->tau_act = sc->plant.rotor.tau_m;
  cascade_bandwidths(cfg);
  hx_cascade_derive(cfg);

  double kt = hx_rotor_kt(&cfg->rotor);
  double t_all = cfg->rotor.n * kt * cfg->rotor.omega_max * cfg->rotor.omega_max;
  return (cfg->mass * cfg->gravity < t_all && cfg->rotor.n >= 4) ? 0 : -1;
}

/* ---------------------------------------------------------------- keys */

typedef enum { KEY_BOOL, KEY_SCALAR, KEY_VEC3, KEY_INERTIA } key_kind;
typedef enum { CLASS_TIMING, CLASS_VEHICLE, CLASS_BANDWIDTH, CLASS_GAIN } key_class;

/* One key of the `cascade:` section. */
typedef struct {
  const char *name;   /* key in the file */
  key_class cls;      /* when it is applied and what it re-derives */
  key_kind kind;      /* how many numbers it takes */
  size_t offset;      /* field in hx_cascade_cfg */
  double scale;       /* file units to config units (deg to rad) */
  double lo;          /* smallest value allowed */
  int strict;         /* 1: the value must be > lo; 0: >= lo */
} casc_key;

#define DEG (HX_PI / 180.0)
#define F(field) offsetof(hx_cascade_cfg, field)
static const casc_key casc_keys[] = {
  {"use_massprops", CLASS_VEHICLE, KEY_BOOL, F(use_massprops), 1, 0, 0},
  {"alloc_about_cg", CLASS_VEHICLE, KEY_BOOL, F(alloc_about_cg), 1, 0, 0},
  {"period", CLASS_TIMING, KEY_SCALAR, F(period), 1, 0, 1},
  {"tau_act", CLASS_TIMING, KEY_SCALAR, F(tau_act), 1, 0, 0},
  {"mass", CLASS_VEHICLE, KEY_SCALAR, F(mass), 1, 0, 1},
  {"inertia", CLASS_VEHICLE, KEY_INERTIA, F(inertia), 1, -INFINITY, 0},
  {"bw_rate", CLASS_BANDWIDTH, KEY_SCALAR, F(bw_rate), 1, 0, 1},
  {"bw_att", CLASS_BANDWIDTH, KEY_SCALAR, F(bw_att), 1, 0, 1},
  {"bw_pos", CLASS_BANDWIDTH, KEY_SCALAR, F(bw_pos), 1, 0, 1},
  {"ff_lead", CLASS_GAIN, KEY_SCALAR, F(ff_lead), 1, 0, 0},
  {"pos_kp", CLASS_GAIN, KEY_VEC3, F(pos_kp), 1, 0, 0},
  {"pos_ki", CLASS_GAIN, KEY_VEC3, F(pos_ki), 1, 0, 0},
  {"pos_kd", CLASS_GAIN, KEY_VEC3, F(pos_kd), 1, 0, 0},
  {"pos_int_lim", CLASS_GAIN, KEY_VEC3, F(pos_int_lim), 1, 0, 0},
  {"tilt_max", CLASS_GAIN, KEY_SCALAR, F(tilt_max), DEG, 0, 1},
  {"thrust_min", CLASS_GAIN, KEY_SCALAR, F(thrust_min), 1, 0, 0},
  {"att_kp", CLASS_GAIN, KEY_VEC3, F(att_kp), 1, 0, 0},
  {"rate_max", CLASS_GAIN, KEY_VEC3, F(rate_max), DEG, 0, 1},
  {"att_ff", CLASS_GAIN, KEY_SCALAR, F(att_ff), 1, 0, 0},
  {"att_ff_tau", CLASS_GAIN, KEY_SCALAR, F(att_ff_tau), 1, 0, 0},
  {"rate_kp", CLASS_GAIN, KEY_VEC3, F(rate_kp), 1, 0, 0},
  {"rate_ki", CLASS_GAIN, KEY_VEC3, F(rate_ki), 1, 0, 0},
  {"rate_kd", CLASS_GAIN, KEY_VEC3, F(rate_kd), 1, 0, 0},
  {"rate_d_tau", CLASS_GAIN, KEY_SCALAR, F(rate_d_tau), 1, 0, 0},
  {"rate_int_lim", CLASS_GAIN, KEY_VEC3, F(rate_int_lim), 1, 0, 0},
};
#undef F
#define N_KEYS ((int)(sizeof(casc_keys) / sizeof(casc_keys[0])))

/* the key of that name, or NULL */
static const casc_key *find_key(const char *name)
{
  for (int i = 0; i < N_KEYS; i++)
    if (strcmp(casc_keys[i].name, name) == 0)
      return &casc_keys[i];
  return NULL;
}

/* the valid keys, comma-separated, for a message */
static void key_list(char *buf, size_t len)
{
  size_t used = 0;
  buf[0] = 0;
  for (int i = 0; i < N_KEYS && used < len; i++)
    used += snprintf(buf + used, len - used, "%s%s", i ? ", " : "", casc_keys[i].name);
}

/* check the count and range of the numbers a key is given */
static int check_values(const casc_key *k, const double *v, int nv, char *err, size_t errlen)
{
  int want_ok = (k->kind == KEY_BOOL || k->kind == KEY_SCALAR) ? nv == 1
                : k->kind == KEY_VEC3 ? (nv == 1 || nv == 3)
                                      : (nv == 3 || nv == 9);
  if (!want_ok) {
    const char *want = k->kind == KEY_VEC3 ? "a number or [x, y, z]"
                       : k->kind == KEY_INERTIA ? "[Jxx, Jyy, Jzz] or three rows"
                       : k->kind == KEY_BOOL ? "true or false" : "a number";
    snprintf(err, errlen, "%s: expected %s (got %d numbers)", k->name, want, nv);
    return -1;
  }
  for (int i = 0; i < nv; i++) {
    if (!isfinite(v[i]) || (k->strict ? !(v[i] > k->lo) : !(v[i] >= k->lo))) {
      snprintf(err, errlen, "%s: must be %s %g (got %g)", k->name, k->strict ? ">" : ">=", k->lo, v[i]);
      return -1;
    }
  }
  return 0;
}

/* write a key's numbers into the config */
static int store_values(hx_cascade_cfg *cfg, const casc_key *k, const double *v, int nv, char *err,
                        size_t errlen)
{
  char *base = (char *)cfg + k->offset;
  if (k->kind == KEY_BOOL) {
    *(int *)base = v[0] != 0;
    return 0;
  }
  double *d = (double *)base;
  if (k->kind == KEY_SCALAR) {
    d[0] = v[0] * k->scale;
  } else if (k->kind == KEY_VEC3) {
    for (int i = 0; i < 3; i++)
      d[i] = v[nv == 1 ? 0 : i] * k->scale;
  } else {
    double J[9] = {0};
    for (int i = 0; i < 9; i++)
      J[i] = nv == 3 ? (i % 4 == 0 ? v[i / 4] : 0) : v[i];
    if (hx_m3_asymmetry(J) > 1e-9 || !hx_m3_is_spd(J)) {
      snprintf(err, errlen, "%s: must be symmetric and positive definite", k->name);
      return -1;
    }
    hx_m3_copy(d, J);
  }
  return 0;
}

/* set one key without re-deriving anything */
static int set_raw(hx_cascade_cfg *cfg, const casc_key *k, const double *v, int nv, char *err,
                   size_t errlen)
{
  if (check_values(k, v, nv, err, errlen) != 0)
    return -1;
  return store_values(cfg, k, v, nv, err, errlen);
}

/* set one key; design keys re-derive the gains */
int hx_cascade_set(hx_cascade_cfg *cfg, const char *key, const double *v, int nv, char *err,
                   size_t errlen)
{
  const casc_key *k = find_key(key);
  if (!k) {
    char keys[512];
    key_list(keys, sizeof(keys));
    snprintf(err, errlen, "%s: unknown key (valid keys: %s)", key, keys);
    return -1;
  }
  if (set_raw(cfg, k, v, nv, err, errlen) != 0)
    return -1;
  if (k->cls == CLASS_TIMING)
    cascade_bandwidths(cfg);
  if (k->cls != CLASS_GAIN && k->kind != KEY_BOOL)
    hx_cascade_derive(cfg);
  return 0;
}

/* ---------------------------------------------------------------- YAML section */

/* line (1-based) of a node's scalar token, or of the first scalar inside it; 0 if none */
static int node_line(struct fy_node *n)
{
  if (!n)
    return 0;
  if (fy_node_is_scalar(n)) {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    return m ? m->line + 1 : 0;
  }
  void *it = NULL;
  if (fy_node_is_sequence(n))
    return node_line(fy_node_sequence_iterate(n, &it));
  struct fy_node_pair *p = fy_node_is_mapping(n) ? fy_node_mapping_iterate(n, &it) : NULL;
  return p ? node_line(fy_node_pair_key(p)) : 0;
}

/* one plain scalar as a number (true / false as 1 / 0); returns 0, or -1 */
static int scalar_number(struct fy_node *n, double *v)
{
  size_t len;
  const char *s = fy_node_get_scalar(n, &len);
  char buf[64];
  if (!s || len == 0 || len >= sizeof(buf))
    return -1;
  memcpy(buf, s, len);
  buf[len] = 0;
  if (strcmp(buf, "true") == 0 || strcmp(buf, "false") == 0) {
    *v = buf[0] == 't';
    return 0;
  }
  if (fy_node_get_style(n) != FYNS_PLAIN)
    return -1;
  char *end;
  *v = strtod(buf, &end);
  return (*end == 0 && end != buf) ? 0 : -1;
}

/* flatten a scalar or a (nested) sequence of scalars into numbers; returns the count, or -1 */
static int node_numbers(struct fy_node *n, double *v, int max)
{
  if (fy_node_is_scalar(n))
    return (max >= 1 && scalar_number(n, v) == 0) ? 1 : -1;
  if (!fy_node_is_sequence(n))
    return -1;
  int count = 0;
  void *it = NULL;
  struct fy_node *item;
  while ((item = fy_node_sequence_iterate(n, &it)) != NULL) {
    int got = node_numbers(item, v + count, max - count);
    if (got < 0)
      return -1;
    count += got;
  }
  return count;
}

/* "name:line: cascade.<message>" into err */
static int section_error(char *err, size_t errlen, const char *name, int line, const char *msg)
{
  snprintf(err, errlen, "%s:%d: cascade.%s", name, line, msg);
  return -1;
}

/* apply the keys of one class from the mapping; returns 0, or -1 with a message */
static int apply_class(struct fy_node *map, key_class cls, hx_cascade_cfg *cfg, const char *name,
                       char *err, size_t errlen)
{
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it)) != NULL) {
    struct fy_node *kn = fy_node_pair_key(p), *vn = fy_node_pair_value(p);
    const char *key = kn ? fy_node_get_scalar0(kn) : NULL;
    const casc_key *k = key ? find_key(key) : NULL;
    char msg[640];
    if (!k) {
      char keys[512];
      key_list(keys, sizeof(keys));
      snprintf(msg, sizeof(msg), "%s: unknown key (valid keys: %s)", key ? key : "?", keys);
      return section_error(err, errlen, name, node_line(kn), msg);
    }
    if (k->cls != cls)
      continue;
    double v[CASC_MAX_VALUES];
    int nv = vn ? node_numbers(vn, v, CASC_MAX_VALUES) : -1;
    if (nv < 0) {
      snprintf(msg, sizeof(msg), "%s: expected plain numbers", key);
      return section_error(err, errlen, name, node_line(vn ? vn : kn), msg);
    }
    if (set_raw(cfg, k, v, nv, msg, sizeof(msg)) != 0)
      return section_error(err, errlen, name, node_line(vn), msg);
  }
  return 0;
}

/* lay the section over cfg: timing (then bandwidths follow), vehicle and bandwidths (then the
 * gains follow), then explicit gains */
static int apply_section(struct fy_node *map, hx_cascade_cfg *cfg, const char *name, char *err,
                         size_t errlen)
{
  double period = cfg->period, tau = cfg->tau_act;
  if (apply_class(map, CLASS_TIMING, cfg, name, err, errlen) != 0)
    return -1;
  if (cfg->period != period || cfg->tau_act != tau)
    cascade_bandwidths(cfg);
  if (apply_class(map, CLASS_VEHICLE, cfg, name, err, errlen) != 0 ||
      apply_class(map, CLASS_BANDWIDTH, cfg, name, err, errlen) != 0)
    return -1;
  hx_cascade_derive(cfg);
  return apply_class(map, CLASS_GAIN, cfg, name, err, errlen);
}

/* lay the `cascade:` mapping of a YAML text over cfg */
int hx_cascade_load_section(const char *text, size_t len, const char *name, hx_cascade_cfg *cfg,
                            char *err, size_t errlen)
{
  struct fy_parse_cfg pcfg = {.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2};
  struct fy_document *doc = fy_document_build_from_string(&pcfg, text, len);
  if (!doc) {
    snprintf(err, errlen, "%s:0: (syntax): not valid YAML", name);
    return -1;
  }
  struct fy_node *root = fy_document_root(doc);
  struct fy_node *map = NULL;
  if (root && fy_node_is_mapping(root))
    map = fy_node_mapping_lookup_by_string(root, "cascade", 7);
  int rc = 0;
  if (map && !fy_node_is_mapping(map)) {
    snprintf(err, errlen, "%s:%d: cascade: expected a mapping", name, node_line(map));
    rc = -1;
  } else if (map) {
    hx_cascade_cfg tmp = *cfg;
    rc = apply_section(map, &tmp, name, err, errlen);
    if (rc == 0)
      *cfg = tmp;
  }
  fy_document_destroy(doc);
  return rc;
}
