/* hx_dyn: equations of motion of the hexacopter carrying a prescribed-motion arm.
 *
 * docs/model.md §4, exactly. The translational state is the composite CG
 * (not the airframe origin O), because its equation is Newton's law with no
 * arm terms at all; the arm enters only through the mass properties of the
 * rotation about that moving point:
 *   p_c' = v_c
 *   v_c' = (R F_B) / M + g e_z
 *   q'   = 0.5 q (x) (0, w)
 *   w'   = J_c^-1 [M_c - J_c' w - h_rel' - w x (J_c w + h_rel)]
 *   W_i' = (W_cmd,i - W_i) / tau_m            (only when tau_m > 0)
 * Airframe outputs are recovered from p_O = p_c - R c.
 */
#include <math.h>
#include <string.h>

#include "hx_dyn.h"
#include "hx_math.h"

/* length of the state vector for this configuration */
int hx_dyn_nx(const hx_plant_cfg *cfg)
{
  return HX_NX_BASE + (cfg->rotor.tau_m > 0 ? cfg->rotor.n : 0);
}

/* zero the rates the coupling mode drops (quasi-static: J_c', h_rel, h_rel'; none: every rate) */
static void drop_rates(hx_coupling coupling, hx_massprops *mp)
{
  if (coupling == HX_COUPLING_FULL)
    return;
  hx_m3_zero(mp->J_c_dot);
  hx_v3_zero(mp->h_rel);
  hx_v3_zero(mp->h_rel_dot);
  if (coupling == HX_COUPLING_NONE) {
    hx_v3_zero(mp->cd);
    hx_v3_zero(mp->cdd);
  }
}

/* apply the coupling mode to a fresh sample */
void hx_dyn_couple(const hx_plant_cfg *cfg, const hx_massprops *sample, const hx_massprops *frozen,
                   hx_massprops *out)
{
  *out = cfg->coupling == HX_COUPLING_NONE ? *frozen : *sample;
  drop_rates(cfg->coupling, out);
}

/* 1 if the mass properties at t come from the arm's motion (an exact hold of a moving arm) */
static int from_motion(const hx_plant_cfg *cfg, const hx_plant_input *in)
{
  return cfg->arm_hold == HX_HOLD_EXACT && in->arm && cfg->coupling != HX_COUPLING_NONE;
}

/* the joints at t, interpolated over the step (q, qd, qdd of n_joints each, in key) */
static void joints_at(const hx_plant_input *in, double t, double key[3 * HX_MAX_JOINTS])
{
  int n = in->arm->n_joints;
  double s = in->dt > 0 ? (t - in->t0) / in->dt : 0.0;
  memset(key, 0, sizeof(double) * 3 * HX_MAX_JOINTS);
  hx_arm_motion_at(&in->motion, n, in->dt, s, key, key + HX_MAX_JOINTS, key + 2 * HX_MAX_JOINTS);
}

/* mass properties at time t. Exact: from the joints at t (interpolated by the quintic that
 * matches angle, rate and acceleration at both ends of the step, so the rates are those of
 * the interpolated motion itself), the coupling mode's rates dropped. The first-order hold
 * extrapolates c, J_c and h_rel linearly with the rates published at t0 and keeps the rates;
 * with it, R (J_c w + h_rel) is conserved exactly inside a step of a free body, since the
 * extrapolated J_c and h_rel have exactly the rates the equations use. The coupling mode's
 * rates are dropped first, so a raw sample and a coupled one give the same result:
 * quasi-static moves c but holds J_c. */
void hx_dyn_massprops_at(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, hx_massprops *mp)
{
  if (from_motion(cfg, in)) {
    double key[3 * HX_MAX_JOINTS];
    joints_at(in, t, key);
    hx_arm_massprops(in->arm, key, key + HX_MAX_JOINTS, key + 2 * HX_MAX_JOINTS, mp);
    drop_rates(cfg->coupling, mp);
    return;
  }
  *mp = in->mp;
  drop_rates(cfg->coupling, mp);
  if (cfg->arm_hold == HX_HOLD_FOH) {
    double tau = t - in->t0;
    hx_v3_addscl(mp->c, mp->c, mp->cd, tau);
    hx_m3_addscl(mp->J_c, mp->J_c, mp->J_c_dot, tau);
    hx_v3_addscl(mp->h_rel, mp->h_rel, mp->h_rel_dot, tau);
  }
}

const hx_massprops *hx_dyn_massprops_cached(const hx_plant_cfg *cfg, const hx_plant_input *in,
                                            double t, hx_dyn_cache *cache)
{
  int oldest = 0;
  if (cache->arm != in->arm) {
    unsigned long long evals = cache->evals;
    memset(cache, 0, sizeof(*cache));
    cache->arm = in->arm;
    cache->evals = evals;
  }
  cache->clock++;
  if (!from_motion(cfg, in)) {
    /* nothing to keep: the held sample is at hand (the slot is used as scratch) */
    hx_dyn_massprops_at(cfg, in, t, &cache->slot[0].mp);
    cache->slot[0].used = 0;
    return &cache->slot[0].mp;
  }
  double key[3 * HX_MAX_JOINTS];
  joints_at(in, t, key);
  for (int i = 0; i < HX_DYN_CACHE_SLOTS; i++) {
    if (cache->slot[i].used && memcmp(key, cache->slot[i].key, sizeof(key)) == 0) {
      cache->slot[i].used = cache->clock;
      return &cache->slot[i].mp;
    }
    if (cache->slot[i].used < cache->slot[oldest].used)
      oldest = i;
  }
  cache->evals++;
  hx_arm_massprops(in->arm, key, key + HX_MAX_JOINTS, key + 2 * HX_MAX_JOINTS, &cache->slot[oldest].mp);
  drop_rates(cfg->coupling, &cache->slot[oldest].mp);
  memcpy(cache->slot[oldest].key, key, sizeof(key));
  cache->slot[oldest].used = cache->clock;
  return &cache->slot[oldest].mp;
}

/* rotation matrix of a quaternion that may have drifted off unit length */
static void rot_of(double R[9], const double *q)
{
  double qn[4] = {q[0], q[1], q[2], q[3]};
  hx_q_normalize(qn);
  hx_q_to_m3(R, qn);
}

/* rotor speeds acting now: the motor states when the lag is on, else the commands */
static const double *rotor_speeds(const hx_plant_cfg *cfg, const hx_plant_input *in, const double *x)
{
  return cfg->rotor.tau_m > 0 ? x + HX_NX_BASE : in->omega_cmd;
}

/* composite-CG acceleration (W) and angular acceleration (B) with mass properties mp */
static int accelerations(const hx_plant_cfg *cfg, const hx_plant_input *in, const hx_massprops *mp,
                         double t, const double *x, const double R[9], double a_c[3], double wd[3])
{
  const double *v_c = x + 3, *w = x + 10;
  double f_b[3], m_c[3], tmp[3], v_air[3], wind[3];

  /* force in B: thrust, drag on the air-relative velocity, external */
  hx_rotor_wrench(&cfg->rotor, rotor_speeds(cfg, in, x), mp->c, f_b, m_c);
  hx_wind_at(&cfg->wind, t, wind);
  hx_v3_sub(v_air, v_c, wind);
  hx_m3_mulTv(tmp, R, v_air);
  hx_v3_addscl(f_b, f_b, tmp, -cfg->k_t);
  hx_v3_add(f_b, f_b, in->f_ext);

  /* M v_c' = R F_B + M g e_z */
  hx_m3_mulv(a_c, R, f_b);
  hx_v3_scale(a_c, a_c, 1.0 / mp->mass);
  a_c[2] += cfg->gravity;

  /* M_c - J_c' w - h_rel' - w x (J_c w + h_rel) */
  hx_v3_addscl(m_c, m_c, w, -cfg->k_r);
  hx_v3_add(m_c, m_c, in->m_ext);
  hx_m3_mulv(tmp, mp->J_c_dot, w);
  hx_v3_sub(m_c, m_c, tmp);
  hx_v3_sub(m_c, m_c, mp->h_rel_dot);
  double h[3], gyro[3];
  hx_m3_mulv(h, mp->J_c, w);
  hx_v3_add(h, h, mp->h_rel);
  hx_v3_cross(gyro, w, h);
  hx_v3_sub(m_c, m_c, gyro);
  return hx_m3_solve_spd(wd, mp->J_c, m_c);
}

/* state derivative xdot at time t with mass properties mp; 0, or -1 if not finite */
int hx_dyn_deriv_mp(const hx_plant_cfg *cfg, const hx_plant_input *in, const hx_massprops *mp,
                    double t, const double *x, double *xdot)
{
  int nx = hx_dyn_nx(cfg);
  double R[9];

  rot_of(R, x + 6);
  hx_v3_copy(xdot, x + 3);
  if (accelerations(cfg, in, mp, t, x, R, xdot + 3, xdot + 10) != 0)
    return -1;
  hx_q_deriv(xdot + 6, x + 6, x + 10);
  for (int i = HX_NX_BASE; i < nx; i++)
    xdot[i] = (in->omega_cmd[i - HX_NX_BASE] - x[i]) / cfg->rotor.tau_m;

  for (int i = 0; i < nx; i++)
    if (!isfinite(xdot[i]))
      return -1;
  return 0;
}

/* state derivative xdot at time t; returns 0, or -1 if the result is not finite */
int hx_dyn_deriv(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, const double *x,
                 double *xdot)
{
  hx_massprops mp;
  hx_dyn_massprops_at(cfg, in, t, &mp);
  return hx_dyn_deriv_mp(cfg, in, &mp, t, x, xdot);
}

/* derived outputs of state x at time t */
void hx_dyn_output(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, const double *x,
                   hx_dyn_out *out)
{
  hx_massprops mp;
  hx_dyn_massprops_at(cfg, in, t, &mp);
  hx_dyn_output_mp(cfg, in, &mp, t, x, out);
}

void hx_dyn_output_mp(const hx_plant_cfg *cfg, const hx_plant_input *in, const hx_massprops *mp_at,
                      double t, const double *x, hx_dyn_out *out)
{
  const hx_massprops mp = *mp_at;
  double R[9], qn[4] = {x[6], x[7], x[8], x[9]};
  const double *w = x + 10, *omega = rotor_speeds(cfg, in, x);
  double tmp[3], tmp2[3], rel[3];

  memset(out, 0, sizeof(*out));
  hx_q_normalize(qn);
  hx_q_to_m3(R, qn);
  hx_q_to_euler(out->euler, qn);

  /* where O is: from the CG where it is at t, which under a hold is not the held one */
  hx_massprops mp_t = mp;
  if (cfg->arm_hold != HX_HOLD_EXACT && in->arm && cfg->coupling != HX_COUPLING_NONE) {
    hx_plant_cfg exact = *cfg;
    exact.arm_hold = HX_HOLD_EXACT;
    hx_dyn_massprops_at(&exact, in, t, &mp_t);
  }

  /* p_O = p_c - R c */
  hx_m3_mulv(tmp, R, mp_t.c);
  hx_v3_sub(out->p_o, x, tmp);
  out->altitude = -out->p_o[2];

  /* v_O = v_c - R (c' + w x c) */
  hx_v3_cross(tmp, w, mp_t.c);
  hx_v3_add(rel, tmp, mp_t.cd);
  hx_m3_mulv(tmp, R, rel);
  hx_v3_sub(out->v_o, x + 3, tmp);

  double kt = hx_rotor_kt(&cfg->rotor);
  for (int i = 0; i < cfg->rotor.n; i++) {
    out->omega[i] = omega[i];
    out->thrust += kt * omega[i] * omega[i];
  }

  if (accelerations(cfg, in, &mp, t, x, R, out->a_c, out->wd) != 0) {
    for (int k = 0; k < 3; k++)
      out->wd[k] = NAN;
  }

  /* a_O = a_c - R (c'' + 2 w x c' + w' x c + w x (w x c)); specific force = R^T (a_O - g e_z) */
  double acc[3];
  hx_v3_copy(acc, mp.cdd);
  hx_v3_cross(tmp, w, mp.cd);
  hx_v3_addscl(acc, acc, tmp, 2.0);
  hx_v3_cross(tmp, out->wd, mp.c);
  hx_v3_add(acc, acc, tmp);
  hx_v3_cross(tmp, w, mp.c);
  hx_v3_cross(tmp2, w, tmp);
  hx_v3_add(acc, acc, tmp2);
  hx_m3_mulv(tmp, R, acc);
  hx_v3_sub(tmp, out->a_c, tmp);
  tmp[2] -= cfg->gravity;
  hx_m3_mulTv(out->spec_force_o, R, tmp);
}

int hx_dyn_arm_jump(const hx_massprops *mp_before, const hx_massprops *mp_after, double *x)
{
  double H[3], w[3];
  hx_m3_mulv(H, mp_before->J_c, x + 10);
  hx_v3_add(H, H, mp_before->h_rel);
  hx_v3_sub(H, H, mp_after->h_rel);
  if (hx_m3_solve_spd(w, mp_after->J_c, H) != 0)
    return -1;
  hx_v3_copy(x + 10, w);
  return 0;
}

/* initial state: O at p_o, airframe at rest (v_O = 0, w = 0), so v_c = R c' */
void hx_dyn_init_state(const hx_plant_cfg *cfg, const hx_massprops *mp, const double p_o[3],
                       const double euler[3], const double *omega0, double *x)
{
  double R[9], tmp[3];
  int nx = hx_dyn_nx(cfg);

  memset(x, 0, sizeof(double) * nx);
  hx_q_from_euler(x + 6, euler[0], euler[1], euler[2]);
  hx_q_to_m3(R, x + 6);
  hx_m3_mulv(tmp, R, mp->c);
  hx_v3_add(x, p_o, tmp);
  hx_m3_mulv(x + 3, R, mp->cd);
  for (int i = HX_NX_BASE; i < nx; i++)
    x[i] = omega0 ? omega0[i - HX_NX_BASE] : 0.0;
}

/* trim residual (total thrust - M g, moment about c), scaled to N and N m, from the same
 * hx_rotor_wrench the equations use, so that a converged trim leaves no force or moment */
static void trim_residual(const hx_plant_cfg *cfg, const hx_massprops *mp, const double u[4],
                          double *omega, double r[4])
{
  double f[3], m[3];
  hx_mix(&cfg->rotor, u, omega);
  hx_rotor_wrench(&cfg->rotor, omega, mp->c, f, m);
  r[0] = -f[2] - mp->mass * cfg->gravity;
  r[1] = m[0];
  r[2] = m[1];
  r[3] = m[2];
}

/* hover trim by Newton on u = (u_T, u_p, u_r, u_y). The Jacobian is analytic:
 * with B_ij the mixer row (1, cos a_i, sin a_i, s_i), dT_i/du_j = 2 k_t W_i B_ij,
 * and each residual row weights T_i (or Q_i) by its lever arm. Starting from
 * equal speeds, a few iterations reach round-off. */
int hx_dyn_trim(const hx_plant_cfg *cfg, const hx_massprops *mp, double u[4], double *omega)
{
  const hx_rotor_cfg *rc = &cfg->rotor;
  double kt = hx_rotor_kt(rc), kq = hx_rotor_kq(rc);
  double weight = mp->mass * cfg->gravity;
  double scale_m = weight * (rc->arm_length > 0 ? rc->arm_length : 1.0);
  double r[4], best = INFINITY;

  if (kt <= 0 || weight <= 0 || rc->n < 4)
    return -1;
  u[0] = sqrt(weight / (rc->n * kt));
  u[1] = u[2] = u[3] = 0;

  for (int it = 0; it < 50; it++) {
    trim_residual(cfg, mp, u, omega, r);
    double err = fmax(fabs(r[0]) / weight,
                      fmax(fabs(r[1]), fmax(fabs(r[2]), fabs(r[3]))) / scale_m);
    /* stop at round-off: once the residual no longer shrinks */
    if (err <= 1e-15 || (err >= 0.5 * best && best <= 1e-12))
      break;
    best = fmin(best, err);

    double jac[16] = {0}, du[4];
    for (int i = 0; i < rc->n; i++) {
      double pos[3], b[4] = {1, cos(rc->angle[i]), sin(rc->angle[i]), rc->spin[i]};
      hx_rotor_pos(rc, i, pos);
      double dt = 2 * kt * omega[i], dq = 2 * kq * omega[i];
      for (int j = 0; j < 4; j++) {
        jac[0 + j] += dt * b[j];
        jac[4 + j] += -(pos[1] - mp->c[1]) * dt * b[j];
        jac[8 + j] += (pos[0] - mp->c[0]) * dt * b[j];
        jac[12 + j] += rc->spin[i] * dq * b[j];
      }
    }
    if (hx_m4_solve(du, jac, r) != 0)
      return -1;
    for (int j = 0; j < 4; j++)
      u[j] -= du[j];
  }

  trim_residual(cfg, mp, u, omega, r);
  if (fabs(r[0]) > 1e-9 * weight || fabs(r[1]) > 1e-9 * scale_m || fabs(r[2]) > 1e-9 * scale_m ||
      fabs(r[3]) > 1e-9 * scale_m)
    return -1;
  for (int i = 0; i < rc->n; i++)
    if (omega[i] < rc->omega_min || omega[i] > rc->omega_max || !isfinite(omega[i]))
      return -1;
  return 0;
}
