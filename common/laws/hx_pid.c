/* hx_pid: the paper's ideal-form PID and its four-loop controller.
 *
 * Discretisation, per update at period dt:
 *   - output first, from the integral accumulated so far (left rectangle rule),
 *     so a preloaded controller returns exactly its trim on the first call;
 *   - derivative of the measurement through T_f d' = -d + dm/dt, T_f = T_d / N,
 *     discretised backward Euler: stable for every dt, and T_f = 0 gives the
 *     plain difference quotient;
 *   - then the integral steps by e dt unless that would push the output further
 *     into the limit it is clamped at (conditional integration, as PX4's rate
 *     controller freezes its integrator in the saturated direction).
 */
#include "hx_pid.h"

#include <math.h>
#include <string.h>

#include "hx_math.h"

/* zero the state */
void hx_pid_reset(hx_pid_state *st)
{
  memset(st, 0, sizeof(*st));
}

/* 1 if the integral term is active */
static int pid_has_integral(const hx_pid_cfg *cfg)
{
  return cfg->ti > 0 && cfg->kc != 0;
}

/* preload the integral so that the output is u0 at error e0 with no derivative (bumpless start) */
void hx_pid_preload(const hx_pid_cfg *cfg, hx_pid_state *st, double u0, double e0, double meas)
{
  hx_pid_reset(st);
  if (pid_has_integral(cfg)) {
    // u0 = k_c (e0 + integ / T_i)
    st->integ = cfg->ti * (u0 / cfg->kc - e0);
  } else {
    // no integral to carry the trim: keep it as a constant offset
    st->bias = u0 - cfg->kc * e0;
  }
  if (!isfinite(st->integ) || !isfinite(st->bias)) {
    st->integ = 0;
    st->bias = 0;
  }
  st->prev_meas = isfinite(meas) ? meas : 0;
  st->started = isfinite(meas);
}

/* clamp u into the limits (none when u_min >= u_max) and record the side it was clamped at */
static double pid_clamp(const hx_pid_cfg *cfg, hx_pid_state *st, double u)
{
  st->saturated = 0;
  if (!(cfg->u_min < cfg->u_max)) {
    return u;
  }
  if (u > cfg->u_max) {
    st->saturated = 1;
    return cfg->u_max;
  }
  if (u < cfg->u_min) {
    st->saturated = -1;
    return cfg->u_min;
  }
  return u;
}

/* the output when the inputs cannot be trusted: the integral and bias alone, clamped, finite */
static double pid_held(const hx_pid_cfg *cfg, hx_pid_state *st)
{
  double u = st->bias;
  if (pid_has_integral(cfg)) {
    u += cfg->kc * st->integ / cfg->ti;
  }
  if (!isfinite(u)) {
    u = 0;
  }
  u = pid_clamp(cfg, st, u);
  return isfinite(u) ? u : 0;
}

/* advance the filtered measurement derivative by one backward-Euler step */
static void pid_derivative(const hx_pid_cfg *cfg, hx_pid_state *st, double meas, double dt)
{
  double tf = (cfg->td > 0 && cfg->n_filter > 0) ? cfg->td / cfg->n_filter : 0;
  double d = (tf * st->d_filt + (meas - st->prev_meas)) / (tf + dt);
  if (isfinite(d)) {
    st->d_filt = d;
  }
}

/* step the integral by e dt unless that pushes the output further into its saturated side */
static void pid_integrate(const hx_pid_cfg *cfg, hx_pid_state *st, double e, double dt)
{
  if (!pid_has_integral(cfg)) {
    return;
  }
  // the sign of the step's effect on the output, not of e: k_c may be negative (roll)
  double effect = cfg->kc / cfg->ti * e;
  if ((st->saturated > 0 && effect > 0) || (st->saturated < 0 && effect < 0)) {
    return;
  }
  double integ = st->integ + e * dt;
  if (isfinite(integ)) {
    st->integ = integ;
  }
}

/* one update with sample period dt (s); returns the clamped output */
double hx_pid_update(const hx_pid_cfg *cfg, hx_pid_state *st, double ref, double meas, double dt)
{
  if (!isfinite(ref) || !isfinite(meas)) {
    return pid_held(cfg, st);
  }
  int have_dt = isfinite(dt) && dt > 0;
  double e = ref - meas;

  // derivative on the measurement: a reference step gives no kick
  if (!st->started) {
    st->prev_meas = meas;
    st->d_filt = 0;
    st->started = 1;
  } else if (have_dt) {
    pid_derivative(cfg, st, meas, dt);
  }
  if (have_dt) {
    st->prev_meas = meas;  // without a valid dt the change is kept for the next derivative
  }

  double raw = e - (cfg->td > 0 ? cfg->td * st->d_filt : 0);
  if (pid_has_integral(cfg)) {
    raw += st->integ / cfg->ti;
  }
  double u = st->bias + cfg->kc * raw;
  if (!isfinite(u)) {
    return pid_held(cfg, st);
  }
  u = pid_clamp(cfg, st, u);

  if (have_dt) {
    pid_integrate(cfg, st, e, dt);
  }
  return u;
}

/* ---------------------------------------------------------------- four loops */

/* which entry of u = (u_T, u_p, u_r, u_y) each loop (altitude, roll, pitch, yaw) drives */
static const int loop_output[HX_NLOOPS] = {0, 2, 1, 3};

/* name of a loop ("altitude", "roll", "pitch", "yaw") */
const char *hx_loop_name(int loop)
{
  static const char *const names[HX_NLOOPS] = {"altitude", "roll", "pitch", "yaw"};
  return (loop >= 0 && loop < HX_NLOOPS) ? names[loop] : "unknown";
}

/* factor from the loop's input units (m, rad) to the PID's (m, deg or rad) */
static double loop_scale(const hx_paperctl_cfg *cfg, int loop)
{
  return (loop != HX_LOOP_ALT && cfg->attitude_in_degrees) ? 180.0 / HX_PI : 1.0;
}

/* x wrapped into [-period/2, period/2) */
static double wrap_half(double x, double period)
{
  return x - period * floor(x / period + 0.5);
}

/* the (ref, meas) pair handed to a loop's PID, in its units; yaw: the error wrapped to half a
 * turn and the measurement kept continuous across the +-180 deg seam (no derivative spike) */
static void loop_inputs(const hx_paperctl_cfg *cfg, const hx_pid_state *st, int loop,
                        double ref, double meas, double *ref_s, double *meas_s)
{
  double s = loop_scale(cfg, loop);
  double r = ref * s, m = meas * s;
  if (loop == HX_LOOP_YAW) {
    double turn = 2 * HX_PI * s;
    if (st->started && isfinite(m) && isfinite(st->prev_meas)) {
      m = st->prev_meas + wrap_half(m - st->prev_meas, turn);
    }
    if (isfinite(r) && isfinite(m)) {
      r = m + wrap_half(r - m, turn);
    }
  }
  *ref_s = r;
  *meas_s = m;
}

/* trimmed start: preload every loop so the first command equals u_trim */
void hx_paperctl_start(const hx_paperctl_cfg *cfg, hx_paperctl_state *st, const double u_trim[4],
                       const double ref[4], const double meas[4])
{
  for (int i = 0; i < HX_NLOOPS; i++) {
    double r, m;
    hx_pid_reset(&st->loop[i]);
    loop_inputs(cfg, &st->loop[i], i, ref[i], meas[i], &r, &m);
    hx_pid_preload(&cfg->loop[i], &st->loop[i], u_trim[loop_output[i]], r - m, m);
  }
}

/* one update: virtual inputs u = (u_T, u_p, u_r, u_y) from references and measurements */
void hx_paperctl_update(const hx_paperctl_cfg *cfg, hx_paperctl_state *st, const double ref[4],
                        const double meas[4], double dt, double u[4])
{
  for (int i = 0; i < HX_NLOOPS; i++) {
    double r, m;
    loop_inputs(cfg, &st->loop[i], i, ref[i], meas[i], &r, &m);
    u[loop_output[i]] = hx_pid_update(&cfg->loop[i], &st->loop[i], r, m, dt);
  }
}
