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
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cascade.h"
#include "hx_cascade_keys.h"
#include "hx_math.h"

#define RATE_BW_MAX 30.0         /* rad/s, cap of the rate-loop crossover */
#define TILT_MAX_DEG 35.0        /* deg, cap of the thrust tilt */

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

/* fill cfg for a vehicle */
int hx_cascade_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                        double period, hx_cascade_cfg *cfg)
{
  memset(cfg, 0, sizeof(*cfg));
  cfg->rotor = *rotor;
  cfg->gravity = gravity;
  cfg->mass = mp0->mass;
  hx_m3_copy(cfg->inertia, mp0->J_c);
  cfg->use_massprops = 0;
  cfg->alloc_about_cg = 1;
  cfg->period = period;
  cfg->tau_act = rotor->tau_m;
  cascade_bandwidths(cfg);
  hx_cascade_derive(cfg);

  double kt = hx_rotor_kt(&cfg->rotor);
  double t_all = cfg->rotor.n * kt * cfg->rotor.omega_max * cfg->rotor.omega_max;
  return (cfg->mass * cfg->gravity < t_all && cfg->rotor.n >= 4) ? 0 : -1;
}

/* ---------------------------------------------------------------- keys */

/* set one key without re-deriving anything */
static int set_raw(hx_cascade_cfg *cfg, const hx_cascade_key *k, const double *v, int nv, char *err,
                   size_t errlen)
{
  char msg[256];
  if (hx_cascade_key_check(k, v, nv, msg, sizeof(msg)) != 0) {
    snprintf(err, errlen, "%s: %s", k->name, msg);
    return -1;
  }
  hx_cascade_key_store(cfg, k, v, nv);
  return 0;
}

/* set one key; design keys re-derive the gains */
int hx_cascade_set(hx_cascade_cfg *cfg, const char *key, const double *v, int nv, char *err,
                   size_t errlen)
{
  const hx_cascade_key *k = hx_cascade_key_find(key);
  if (!k)
    return hx_cascade_key_unknown(key, err, errlen);
  if (set_raw(cfg, k, v, nv, err, errlen) != 0)
    return -1;
  if (k->cls == HX_CKEY_TIMING)
    cascade_bandwidths(cfg);
  if (k->cls != HX_CKEY_GAIN && k->kind != HX_CKEY_BOOL)
    hx_cascade_derive(cfg);
  return 0;
}

/* "name:line: cascade.<message>" into err */
static int section_error(char *err, size_t errlen, const char *name, int line, const char *msg)
{
  snprintf(err, errlen, "%s:%d: cascade.%s", name, line, msg);
  return -1;
}

/* apply the settings of one class, in order; returns 0, or -1 with a message */
static int apply_class(const hx_cascade_setting *set, int n, hx_cascade_key_class cls,
                       hx_cascade_cfg *cfg, const char *name, char *err, size_t errlen)
{
  for (int i = 0; i < n; i++) {
    const hx_cascade_key *k = hx_cascade_key_find(set[i].key);
    char msg[640];
    if (!k) {
      hx_cascade_key_unknown(set[i].key, msg, sizeof(msg));
      return section_error(err, errlen, name, set[i].line, msg);
    }
    if (k->cls == cls && set_raw(cfg, k, set[i].v, set[i].nv, msg, sizeof(msg)) != 0)
      return section_error(err, errlen, name, set[i].line, msg);
  }
  return 0;
}

/* lay settings over cfg: timing (then bandwidths follow), vehicle and bandwidths (then the
 * gains follow), then explicit gains; nothing is changed on an error */
int hx_cascade_apply_settings(const hx_cascade_setting *set, int n, hx_cascade_cfg *cfg,
                          const char *name, char *err, size_t errlen)
{
  hx_cascade_cfg tmp = *cfg;
  if (n == 0)
    return 0;
  if (apply_class(set, n, HX_CKEY_TIMING, &tmp, name, err, errlen) != 0)
    return -1;
  if (tmp.period != cfg->period || tmp.tau_act != cfg->tau_act)
    cascade_bandwidths(&tmp);
  if (apply_class(set, n, HX_CKEY_VEHICLE, &tmp, name, err, errlen) != 0 ||
      apply_class(set, n, HX_CKEY_BANDWIDTH, &tmp, name, err, errlen) != 0)
    return -1;
  hx_cascade_derive(&tmp);
  if (apply_class(set, n, HX_CKEY_GAIN, &tmp, name, err, errlen) != 0)
    return -1;
  *cfg = tmp;
  return 0;
}
