/* hx_indi: incremental nonlinear dynamic inversion (equations in hx_indi.h).
 *
 * One update, in order: check the inputs; pick the vehicle model; predict the state and
 * advance the reference by the lead; position loop to a thrust force (the measured
 * non-thrust force fed back); attitude setpoint and its flat rates; attitude PD to an angular
 * acceleration; the incremental torque; rotor-speed increments (or the allocation); then the
 * position integrators, frozen while the thrust is limited. Nothing in the state changes on
 * unusable inputs.
 */
#include "hx_indi.h"

#include <math.h>
#include <string.h>

#include "hx_alloc.h"
#include "hx_math.h"

int hx_indi_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                     double period, hx_indi_cfg *cfg)
{
  memset(cfg, 0, sizeof(*cfg));
  cfg->use_accel_fb = 1;
  cfg->use_force_fb = 1;
  cfg->moment_about_cg = 0;
  return hx_law_base_defaults(rotor, gravity, mp0, period, &cfg->base);
}

void hx_indi_reset(const hx_indi_cfg *cfg, hx_indi_state *st)
{
  memset(st, 0, sizeof(*st));
  double w = hx_law_hover_speed(&cfg->base.rotor, cfg->base.mass, cfg->base.gravity);
  for (int i = 0; i < cfg->base.rotor.n; i++)
    st->omega_last[i] = w;
}

/* the held command */
static int output_held(const hx_indi_cfg *cfg, const hx_indi_state *st, int status, hx_indi_out *out)
{
  memset(out, 0, sizeof(*out));
  out->n = cfg->base.rotor.n;
  memcpy(out->omega, st->omega_last, sizeof(out->omega));
  hx_alloc_virtual(&cfg->base.rotor, out->omega, out->u);
  out->q_sp[0] = 1;
  out->status = status;
  return status;
}

/* the measured wrench (T N, moment about c N m) of rotor speeds omega, and its Jacobian G
 * (row-major 4 x n) in the speeds: G = E diag(2 k_T omega_i) */
static int measured_wrench(const hx_alloc *al, const double *omega, double nu[4], double *G)
{
  double thrust[HX_MAX_ROTORS];
  for (int i = 0; i < al->n; i++)
    thrust[i] = al->kt * omega[i] * omega[i];
  hx_alloc_wrench(al, thrust, nu);
  for (int j = 0; j < HX_NAX; j++)
    for (int i = 0; i < al->n; i++)
      G[j * al->n + i] = al->eff[j][i] * 2 * al->kt * omega[i];
  return 0;
}

/* rotor-speed increments dw = G^T (G G^T)^-1 dnu; 0, or -1 if G G^T is singular */
static int increments(const double *G, int n, const double dnu[4], double *dw)
{
  double GG[16], y[4];
  for (int a = 0; a < 4; a++)
    for (int b = 0; b < 4; b++) {
      double s = 0;
      for (int i = 0; i < n; i++)
        s += G[a * n + i] * G[b * n + i];
      GG[4 * a + b] = s;
    }
  if (hx_m4_solve(y, GG, dnu) != 0)
    return -1;
  for (int i = 0; i < n; i++) {
    dw[i] = 0;
    for (int a = 0; a < 4; a++)
      dw[i] += G[a * n + i] * y[a];
  }
  return hx_law_finite(dw, n) ? 0 : -1;
}

/* the rotor commands for wanted wrench nu about c: the measured speeds plus the increments, or
 * (an increment leaving the limits, or no increments) the allocation of nu; sets the status */
static int rotor_commands(const hx_indi_cfg *cfg, const hx_alloc *al, const double *omega_meas,
                          const double nu_meas[4], const double *G, const double point[3],
                          hx_indi_out *out)
{
  double dnu[4], dw[HX_MAX_ROTORS];
  int n = cfg->base.rotor.n, inside = 1;
  for (int j = 0; j < 4; j++)
    dnu[j] = out->wrench_sp[j] - nu_meas[j];
  if (increments(G, n, dnu, dw) == 0) {
    for (int i = 0; i < n; i++) {
      out->omega[i] = omega_meas[i] + dw[i];
      inside = inside && out->omega[i] >= al->w_min && out->omega[i] <= al->w_max;
    }
    if (inside)
      return 0;
  }
  int r = hx_law_allocate(&cfg->base.rotor, point, out->wrench_sp, out->omega, &out->clamped);
  if (r < 0)
    return -1;
  out->status |= HX_INDI_SATURATED;
  return 0;
}

/* the measured non-thrust force in W: M a_c - M g e_z - R (0, 0, -T) */
static void disturbance_force(const hx_indi_cfg *cfg, const hx_law_model *m, const hx_law_meas *meas,
                              const double R[9], double thrust, double d[3])
{
  for (int k = 0; k < 3; k++)
    d[k] = m->mass * meas->acc_c[k] + R[3 * k + 2] * thrust;
  d[2] -= m->mass * cfg->base.gravity;
}

/* position loop: the thrust force (W) for the predicted state; returns 1 if it was limited */
static int position_loop(const hx_indi_cfg *cfg, const hx_indi_state *st, const hx_law_model *m,
                         const hx_law_pred *p, const hx_law_ref *ref, const double d_f[3],
                         double f[3])
{
  double a_rel[3] = {0, 0, 0};
  if (cfg->base.use_ff)
    hx_law_cg_accel(m, p->R, p->rate, a_rel);
  for (int k = 0; k < 3; k++) {
    double a = cfg->base.kp_pos * (ref->pos[k] - p->pos[k]) + cfg->base.kd_pos * (ref->vel[k] - p->vel[k]) +
               st->pos_int[k] + (cfg->base.use_ff ? ref->acc[k] : 0) + a_rel[k];
    f[k] = m->mass * (a - (k == 2 ? cfg->base.gravity : 0)) - (cfg->use_force_fb ? d_f[k] : 0);
  }
  return hx_law_limit_tilt(f, fmax(cfg->base.thrust_min, 0.0), cfg->base.tilt_max);
}

/* attitude loop: wanted angular acceleration (B) for the predicted state, the setpoint q_sp */
static void attitude_loop(const hx_indi_cfg *cfg, const hx_law_model *m, const hx_law_pred *p,
                          const hx_law_ref *ref, hx_indi_out *out, double *thrust)
{
  double R_d[9], zb[3] = {p->R[2], p->R[5], p->R[8]}, w_d[3], wd_d[3], fd[3], fdd[3], Rt[9], E[9];
  hx_law_attitude_of(out->force_sp, ref->yaw, R_d);
  hx_q_from_m3(out->q_sp, R_d);
  *thrust = fmax(-hx_v3_dot(out->force_sp, zb), 0.0);
  hx_law_attitude_error(p->q, out->q_sp, out->att_err);
  hx_v3_scale(fd, ref->jerk, cfg->base.use_ff ? m->mass : 0);
  hx_v3_scale(fdd, ref->snap, cfg->base.use_ff ? m->mass : 0);
  hx_law_flat_rates(R_d, hx_v3_norm(out->force_sp), fd, fdd, cfg->base.use_ff ? ref->yaw_rate : 0, w_d, wd_d);
  /* the setpoint's rates from its axes into the body's */
  hx_m3_transpose(Rt, p->R);
  hx_m3_mul(E, Rt, R_d);
  hx_m3_mulv(w_d, E, (double[3]){w_d[0], w_d[1], w_d[2]});
  hx_m3_mulv(wd_d, E, (double[3]){wd_d[0], wd_d[1], wd_d[2]});
  for (int k = 0; k < 3; k++)
    out->alpha_sp[k] = cfg->base.kp_att * out->att_err[k] + cfg->base.kd_att * (w_d[k] - p->rate[k]) + wd_d[k];
}

/* the wanted moment about c: incremental (the measured one plus J times the missing angular
 * acceleration) or, without the feedback, the inversion J alpha + w x J w */
static void torque(const hx_indi_cfg *cfg, const hx_law_model *m, const hx_law_meas *meas,
                   const double tau_meas[3], hx_indi_out *out)
{
  double d[3], jw[3], t[3];
  if (cfg->use_accel_fb) {
    hx_v3_sub(d, out->alpha_sp, meas->ang_accel);
    hx_m3_mulv(t, m->J, d);
    hx_v3_add(out->torque_sp, tau_meas, t);
    return;
  }
  hx_m3_mulv(out->torque_sp, m->J, out->alpha_sp);
  hx_m3_mulv(jw, m->J, meas->rate);
  hx_v3_cross(t, meas->rate, jw);
  hx_v3_add(out->torque_sp, out->torque_sp, t);
}

int hx_indi_update(const hx_indi_cfg *cfg, hx_indi_state *st, const hx_law_meas *meas,
                   const hx_law_ref *ref_now, const hx_massprops *mp, double dt, hx_indi_out *out)
{
  if (!hx_law_inputs_ok(meas, cfg->base.rotor.n, ref_now))
    return output_held(cfg, st, HX_INDI_HELD, out);

  hx_indi_out o;
  hx_law_model m;
  hx_law_pred p;
  hx_law_ref ref;
  hx_alloc al;
  double q[4], R[9], nu_meas[4], G[4 * HX_MAX_ROTORS], thrust;

  memset(&o, 0, sizeof(o));
  o.n = cfg->base.rotor.n;
  if (hx_law_choose_model(&cfg->base, mp, &m))
    o.status |= HX_INDI_NO_MASSPROPS;
  /* the state and the reference one lead ahead */
  hx_law_predict_meas(meas, &m, cfg->base.lead, q, R, &p);
  hx_law_ref_ahead(ref_now, cfg->base.lead, &ref);

  /* what the rotors give now: the measured wrench about the moment point and its Jacobian */
  double point[3] = {0, 0, 0};
  if (cfg->moment_about_cg && m.arm)
    hx_v3_copy(point, m.c);
  if (hx_alloc_build(&al, &cfg->base.rotor, point) != 0)
    return output_held(cfg, st, o.status | HX_INDI_ALLOC_FAILED, out);
  measured_wrench(&al, meas->omega, nu_meas, G);

  disturbance_force(cfg, &m, meas, R, nu_meas[0], o.dist_force);
  if (position_loop(cfg, st, &m, &p, &ref, o.dist_force, o.force_sp))
    o.status |= HX_INDI_TILT_LIMITED;
  attitude_loop(cfg, &m, &p, &ref, &o, &thrust);
  torque(cfg, &m, meas, nu_meas + 1, &o);
  o.wrench_sp[0] = thrust;
  hx_v3_copy(o.wrench_sp + 1, o.torque_sp);
  if (!hx_law_finite(o.wrench_sp, 4) || !hx_law_finite(o.q_sp, 4))
    return output_held(cfg, st, o.status | HX_INDI_HELD, out);
  if (rotor_commands(cfg, &al, meas->omega, nu_meas, G, point, &o) != 0)
    return output_held(cfg, st, o.status | HX_INDI_ALLOC_FAILED, out);
  hx_alloc_virtual(&cfg->base.rotor, o.omega, o.u);

  hx_indi_state next = *st;
  double e[3];
  hx_v3_sub(e, ref.pos, p.pos);
  hx_law_integrate_position(&cfg->base, next.pos_int, e, o.status & HX_INDI_TILT_LIMITED, dt);
  next.started = 1;
  memcpy(next.omega_last, o.omega, sizeof(next.omega_last));
  *st = next;
  *out = o;
  return o.status;
}
