/* hx_cascade: position -> attitude -> rate -> allocation (equations in hx_cascade.h).
 *
 * One update, in order: check the inputs; pick the vehicle model (nominal or
 * the arm's mass properties advanced by ff_lead); position loop to a thrust
 * vector; attitude setpoint and collective; attitude P to a rate setpoint;
 * rate PID to an angular acceleration; torque by J and the feed-forwards;
 * allocation; then the integrators, frozen where the allocation says the
 * command fell short. Nothing in the state changes on unusable inputs.
 */
#include "hx_cascade.h"

#include <math.h>
#include <string.h>

#include "hx_lawkit.h"
#include "hx_math.h"

/* 1 if the measurement and the reference's position and yaw are usable */
static int inputs_ok(const hx_cascade_meas *meas, const hx_cascade_ref *ref)
{
  if (!hx_law_finite(meas->pos, 3) || !hx_law_finite(meas->vel, 3) || !hx_law_finite(meas->q, 4) ||
      !hx_law_finite(meas->rate, 3) || !hx_law_finite(ref->pos, 3) || !isfinite(ref->yaw))
    return 0;
  double qn = sqrt(meas->q[0] * meas->q[0] + meas->q[1] * meas->q[1] + meas->q[2] * meas->q[2] +
                   meas->q[3] * meas->q[3]);
  return qn > 0.5 && qn < 2.0;
}

/* a feed-forward value, or 0 when it is not finite */
static double ff(double v)
{
  return isfinite(v) ? v : 0.0;
}

/* zero the state; the held command is the nominal hover speed */
void hx_cascade_reset(const hx_cascade_cfg *cfg, hx_cascade_state *st)
{
  memset(st, 0, sizeof(*st));
  double w = hx_law_hover_speed(&cfg->rotor, cfg->mass, cfg->gravity);
  for (int i = 0; i < HX_MAX_ROTORS; i++)
    st->omega_last[i] = i < cfg->rotor.n ? w : 0;
}

/* the held command: the last one, with everything else zero */
static int output_held(const hx_cascade_cfg *cfg, const hx_cascade_state *st, int status,
                       hx_cascade_out *out)
{
  memset(out, 0, sizeof(*out));
  out->n = cfg->rotor.n;
  for (int i = 0; i < cfg->rotor.n; i++) {
    double w = st->omega_last[i];
    out->omega[i] = isfinite(w) ? w : cfg->rotor.omega_min;
    out->thrust[i] = hx_rotor_kt(&cfg->rotor) * out->omega[i] * out->omega[i];
  }
  hx_alloc_virtual(&cfg->rotor, out->omega, out->u);
  out->q_sp[0] = 1;
  out->status = status;
  return status;
}

/* position loop: wanted acceleration of O (W) from the PID and the feed-forward */
static void position_accel(const hx_cascade_cfg *cfg, const hx_cascade_state *st,
                           const hx_cascade_meas *meas, const hx_cascade_ref *ref, double a[3])
{
  for (int k = 0; k < 3; k++) {
    double e = ref->pos[k] - meas->pos[k];
    double ev = ff(ref->vel[k]) - meas->vel[k];
    a[k] = cfg->pos_kp[k] * e + cfg->pos_kd[k] * ev + st->pos_int[k] + ff(ref->acc[k]);
  }
}

/* thrust force F = m (a - g e_z), its tilt from vertical limited; returns 1 if it was limited */
static int thrust_vector(const hx_cascade_cfg *cfg, double mass, const double a[3], double f[3])
{
  f[0] = mass * a[0];
  f[1] = mass * a[1];
  f[2] = mass * (a[2] - cfg->gravity);
  return hx_law_limit_tilt(f, fmax(cfg->thrust_min, 0.0), cfg->tilt_max);
}

/* attitude setpoint: z_B along -F, x_B as close to the heading yaw as z_B allows */
static void attitude_setpoint(const double f[3], double yaw, double q_sp[4])
{
  double r[9];
  hx_law_attitude_of(f, yaw, r);
  hx_q_from_m3(q_sp, r);
}

/* rate setpoint from the attitude error and the heading-rate feed-forward, bounded */
static void rate_setpoint(const hx_cascade_cfg *cfg, const double R[9], const double e[3],
                          double yaw_rate, const double w_sp_ff[3], double w_sp[3])
{
  double zw[3] = {0, 0, ff(yaw_rate)}, w_ff[3];
  hx_m3_mulTv(w_ff, R, zw);
  for (int k = 0; k < 3; k++) {
    double w = cfg->att_kp[k] * e[k] + w_ff[k] + w_sp_ff[k];
    double lim = cfg->rate_max[k];
    w_sp[k] = lim > 0 ? fmin(fmax(w, -lim), lim) : w;
  }
}

/* filtered derivative of the measured rates: T_f d' = -d + w', backward Euler */
static void rate_derivative(const hx_cascade_cfg *cfg, hx_cascade_state *st, const double w[3],
                            double dt, int have_dt)
{
  if (!st->started) {
    hx_v3_copy(st->rate_prev, w);
    hx_v3_zero(st->rate_d);
    return;
  }
  if (!have_dt)
    return;
  double tf = cfg->rate_d_tau > 0 ? cfg->rate_d_tau : 0;
  for (int k = 0; k < 3; k++) {
    double d = (tf * st->rate_d[k] + (w[k] - st->rate_prev[k])) / (tf + dt);
    if (isfinite(d))
      st->rate_d[k] = d;
  }
  hx_v3_copy(st->rate_prev, w);
}

/* rate PID: wanted angular acceleration, D on the measurement */
static void rate_pid(const hx_cascade_cfg *cfg, const hx_cascade_state *st, const double w_sp[3],
                     const double w[3], double alpha[3])
{
  for (int k = 0; k < 3; k++)
    alpha[k] = cfg->rate_kp[k] * (w_sp[k] - w[k]) + st->rate_int[k] - cfg->rate_kd[k] * st->rate_d[k];
}

/* torque about the CG: J alpha + w x (J w) + the arm's coupling J' w + h' + w x h */
static void torque(const hx_law_model *m, const double alpha[3], const double w[3], double tau[3],
                   double tau_arm[3])
{
  double jw[3], t[3];
  hx_m3_mulv(tau, m->J, alpha);
  hx_m3_mulv(jw, m->J, w);
  hx_v3_cross(t, w, jw);
  hx_v3_add(tau, tau, t);
  hx_law_arm_torque(m, w, tau_arm);
  hx_v3_add(tau, tau, tau_arm);
}

/* step one integral term i by ki e dt unless frozen, then bound it; kept only if finite */
static void integrate(double *i, double ki, double e, double dt, int frozen, double lim)
{
  if (frozen || !(ki != 0))
    return;
  double v = *i + ki * e * dt;
  if (lim > 0)
    v = fmin(fmax(v, -lim), lim);
  if (isfinite(v))
    *i = v;
}

/* the rate integrators, frozen per axis in the direction the allocation fell short */
static void integrate_rate(const hx_cascade_cfg *cfg, hx_cascade_state *st, const double w_sp[3],
                           const double w[3], const hx_cascade_out *out, double dt)
{
  for (int k = 0; k < 3; k++) {
    double e = w_sp[k] - w[k];
    int frozen = (out->sat_pos[k + 1] && e > 0) || (out->sat_neg[k + 1] && e < 0);
    integrate(&st->rate_int[k], cfg->rate_ki[k], e, dt, frozen, cfg->rate_int_lim[k]);
  }
}

/* the position integrators: z frozen while the collective is short in the error's direction
 * (z is down: a positive error asks for less thrust), x and y while the tilt is limited and the
 * error would push the thrust vector further out */
static void integrate_position(const hx_cascade_cfg *cfg, hx_cascade_state *st,
                               const hx_cascade_meas *meas, const hx_cascade_ref *ref,
                               const hx_cascade_out *out, int tilt_limited, double dt)
{
  for (int k = 0; k < 3; k++) {
    double e = ref->pos[k] - meas->pos[k];
    int frozen;
    if (k == 2)
      frozen = (out->sat_pos[0] && e < 0) || (out->sat_neg[0] && e > 0) || (tilt_limited && e > 0);
    else
      frozen = tilt_limited && e * out->acc_sp[k] > 0;
    integrate(&st->pos_int[k], cfg->pos_ki[k], e, dt, frozen, cfg->pos_int_lim[k]);
  }
}

/* the vehicle model of this update; sets HX_CASC_NO_MASSPROPS when the sample is unusable */
static void choose_model(const hx_cascade_cfg *cfg, const hx_massprops *mp, hx_law_model *m, int *status)
{
  if (cfg->use_massprops && hx_law_massprops_ok(mp)) {
    hx_law_model_from(mp, cfg->ff_lead, m);
    return;
  }
  if (cfg->use_massprops)
    *status |= HX_CASC_NO_MASSPROPS;
  hx_law_model_nominal(cfg->mass, cfg->inertia, m);
}

/* wanted wrench about the allocation point: (T, tau) about c, or about O plus c x (0, 0, -T) */
static void wanted_wrench(const hx_cascade_cfg *cfg, const hx_law_model *m, double thrust,
                          const double tau[3], double point[3], double w[4])
{
  w[0] = thrust;
  hx_v3_copy(w + 1, tau);
  hx_v3_zero(point);
  if (!m->arm)
    return;
  if (cfg->alloc_about_cg) {
    hx_v3_copy(point, m->c);
    return;
  }
  // M_c = M_O - c x F, F = (0, 0, -T): so M_O = tau + c x (0, 0, -T)
  w[1] += -m->c[1] * thrust;
  w[2] += m->c[0] * thrust;
}

/* the attitude setpoint's own rate: its change since the last update over dt, in the setpoint's
 * axes (the body's, to first order in the attitude error), through a first-order filter */
static void setpoint_rate(const hx_cascade_cfg *cfg, const hx_cascade_state *st, const double q_sp[4],
                          double dt, double w[3])
{
  hx_v3_zero(w);
  if (!st->started || !(dt > 0) || !isfinite(dt))
    return;
  hx_law_attitude_error(st->q_sp_prev, q_sp, w);
  double tf = fmax(cfg->att_ff_tau, 0.0);
  for (int k = 0; k < 3; k++)
    w[k] = (tf * st->w_sp_ff[k] + w[k]) / (tf + dt);
}

/* the outer loops: thrust vector, attitude setpoint, collective and rate setpoint */
static void outer_loops(const hx_cascade_cfg *cfg, const hx_cascade_state *st,
                        const hx_cascade_meas *meas, const hx_cascade_ref *ref, const hx_law_model *m,
                        const double q[4], const double R[9], double dt, hx_cascade_out *out,
                        double *thrust)
{
  double a[3], a_rel[3] = {0, 0, 0}, a_c[3], zb[3] = {R[2], R[5], R[8]};
  position_accel(cfg, st, meas, ref, a);
  if (m->arm)
    hx_law_cg_accel(m, R, meas->rate, a_rel);
  hx_v3_add(a_c, a, a_rel);
  if (thrust_vector(cfg, m->mass, a_c, out->force_sp))
    out->status |= HX_CASC_TILT_LIMITED;
  for (int k = 0; k < 3; k++)
    out->acc_sp[k] = out->force_sp[k] / m->mass - a_rel[k] + (k == 2 ? cfg->gravity : 0);
  attitude_setpoint(out->force_sp, ref->yaw, out->q_sp);
  *thrust = fmax(-hx_v3_dot(out->force_sp, zb), 0.0);
  hx_law_attitude_error(q, out->q_sp, out->att_err);
  setpoint_rate(cfg, st, out->q_sp, dt, out->w_sp_ff);
  double w_use[3];
  hx_v3_scale(w_use, out->w_sp_ff, cfg->att_ff);
  rate_setpoint(cfg, R, out->att_err, ref->yaw_rate, w_use, out->rate_sp);
}

/* allocate the wanted wrench; returns -1 if no allocation exists about that point */
static int allocate(const hx_cascade_cfg *cfg, hx_cascade_out *out)
{
  hx_alloc al;
  hx_alloc_result res;
  if (hx_alloc_build(&al, &cfg->rotor, out->point) != 0)
    return -1;
  hx_alloc_solve(&al, out->wrench_sp, &res);
  out->n = cfg->rotor.n;
  memcpy(out->omega, res.omega, sizeof(out->omega));
  memcpy(out->thrust, res.thrust, sizeof(out->thrust));
  memcpy(out->wrench, res.achieved, sizeof(out->wrench));
  memcpy(out->sat_pos, res.sat_pos, sizeof(out->sat_pos));
  memcpy(out->sat_neg, res.sat_neg, sizeof(out->sat_neg));
  out->clamped = res.clamped;
  for (int j = 0; j < 4; j++)
    if (res.sat_pos[j] || res.sat_neg[j])
      out->status |= HX_CASC_SATURATED;
  hx_alloc_virtual(&cfg->rotor, out->omega, out->u);
  return hx_law_finite(out->omega, cfg->rotor.n) ? 0 : -1;
}

/* 1 if every value the loops computed is finite (huge finite inputs can overflow on the way) */
static int outputs_finite(const hx_cascade_out *o)
{
  return hx_law_finite(o->acc_sp, 3) && hx_law_finite(o->force_sp, 3) && hx_law_finite(o->q_sp, 4) &&
         hx_law_finite(o->att_err, 3) && hx_law_finite(o->w_sp_ff, 3) && hx_law_finite(o->rate_sp, 3) &&
         hx_law_finite(o->alpha_sp, 3) && hx_law_finite(o->torque_ff, 3) && hx_law_finite(o->point, 3) &&
         hx_law_finite(o->wrench_sp, 4);
}

/* one update with period dt */
int hx_cascade_update(const hx_cascade_cfg *cfg, hx_cascade_state *st, const hx_cascade_meas *meas,
                      const hx_cascade_ref *ref, const hx_massprops *mp, double dt,
                      hx_cascade_out *out)
{
  if (!inputs_ok(meas, ref))
    return output_held(cfg, st, HX_CASC_HELD, out);

  hx_cascade_out o;
  hx_law_model m;
  double q[4] = {meas->q[0], meas->q[1], meas->q[2], meas->q[3]}, R[9], thrust, tau[3];
  int have_dt = isfinite(dt) && dt > 0;

  memset(&o, 0, sizeof(o));
  hx_q_normalize(q);
  hx_q_to_m3(R, q);
  choose_model(cfg, mp, &m, &o.status);
  outer_loops(cfg, st, meas, ref, &m, q, R, dt, &o, &thrust);

  hx_cascade_state next = *st;
  rate_derivative(cfg, &next, meas->rate, dt, have_dt);
  rate_pid(cfg, &next, o.rate_sp, meas->rate, o.alpha_sp);
  torque(&m, o.alpha_sp, meas->rate, tau, o.torque_ff);
  wanted_wrench(cfg, &m, thrust, tau, o.point, o.wrench_sp);
  if (!outputs_finite(&o))
    return output_held(cfg, st, o.status | HX_CASC_HELD, out);  // finite inputs that overflow
  if (allocate(cfg, &o) != 0)
    return output_held(cfg, st, o.status | HX_CASC_ALLOC_FAILED, out);

  if (have_dt) {
    integrate_rate(cfg, &next, o.rate_sp, meas->rate, &o, dt);
    integrate_position(cfg, &next, meas, ref, &o, o.status & HX_CASC_TILT_LIMITED, dt);
  }
  next.started = 1;
  memcpy(next.omega_last, o.omega, sizeof(next.omega_last));
  memcpy(next.q_sp_prev, o.q_sp, sizeof(next.q_sp_prev));
  hx_v3_copy(next.w_sp_ff, o.w_sp_ff);
  *st = next;
  *out = o;
  return o.status;
}
