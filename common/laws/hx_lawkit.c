/* hx_lawkit: pieces the model-based control laws share (see the header). */
#include "hx_lawkit.h"

#include <math.h>
#include <string.h>

#include "hx_alloc.h"
#include "hx_math.h"

int hx_law_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

int hx_law_massprops_ok(const hx_massprops *mp)
{
  if (!mp || !(mp->mass > 0) || !isfinite(mp->mass))
    return 0;
  if (!hx_law_finite(mp->c, 3) || !hx_law_finite(mp->cd, 3) || !hx_law_finite(mp->cdd, 3) ||
      !hx_law_finite(mp->J_c, 9) || !hx_law_finite(mp->J_c_dot, 9) || !hx_law_finite(mp->h_rel, 3) ||
      !hx_law_finite(mp->h_rel_dot, 3))
    return 0;
  return hx_m3_is_spd(mp->J_c);
}

void hx_law_model_nominal(double mass, const double J[9], hx_law_model *m)
{
  memset(m, 0, sizeof(*m));
  m->mass = mass;
  hx_m3_copy(m->J, J);
}

void hx_law_model_from(const hx_massprops *mp, double lead, hx_law_model *m)
{
  lead = isfinite(lead) ? lead : 0.0;
  memset(m, 0, sizeof(*m));
  m->arm = 1;
  m->mass = mp->mass;
  hx_v3_addscl(m->c, mp->c, mp->cd, lead);
  hx_v3_copy(m->cd, mp->cd);
  hx_v3_copy(m->cdd, mp->cdd);
  hx_m3_addscl(m->J, mp->J_c, mp->J_c_dot, lead);
  if (!hx_m3_is_spd(m->J))
    hx_m3_copy(m->J, mp->J_c);
  hx_m3_copy(m->Jd, mp->J_c_dot);
  hx_v3_addscl(m->h, mp->h_rel, mp->h_rel_dot, lead);
  hx_v3_copy(m->hd, mp->h_rel_dot);
}

void hx_law_cg_accel(const hx_law_model *m, const double R[9], const double w[3], double a[3])
{
  double b[3], t[3], t2[3];
  hx_v3_copy(b, m->cdd);
  hx_v3_cross(t, w, m->cd);
  hx_v3_addscl(b, b, t, 2.0);
  hx_v3_cross(t, w, m->c);
  hx_v3_cross(t2, w, t);
  hx_v3_add(b, b, t2);
  hx_m3_mulv(a, R, b);
}

void hx_law_arm_torque(const hx_law_model *m, const double w[3], double tau[3])
{
  double t[3];
  hx_v3_zero(tau);
  if (!m->arm)
    return;
  hx_m3_mulv(tau, m->Jd, w);
  hx_v3_add(tau, tau, m->hd);
  hx_v3_cross(t, w, m->h);
  hx_v3_add(tau, tau, t);
}

void hx_law_attitude_of(const double f[3], double yaw, double R[9])
{
  double z[3], xc[3] = {cos(yaw), sin(yaw), 0}, y[3], x[3];
  hx_v3_scale(z, f, -1.0 / hx_v3_norm(f));
  hx_v3_cross(y, z, xc);
  double ny = hx_v3_norm(y);
  if (ny < 1e-9) {
    // thrust along the heading (never with the tilt limited below 90 deg): keep y level
    double yc[3] = {-sin(yaw), cos(yaw), 0};
    hx_v3_copy(y, yc);
    ny = 1;
  }
  hx_v3_scale(y, y, 1.0 / ny);
  hx_v3_cross(x, y, z);
  double r[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  memcpy(R, r, sizeof(r));
}

void hx_law_attitude_error(const double q[4], const double q_sp[4], double e[3])
{
  double qc[4] = {q[0], -q[1], -q[2], -q[3]}, qe[4];
  hx_q_mul(qe, qc, q_sp);
  double s = qe[0] >= 0 ? 2.0 : -2.0;
  e[0] = s * qe[1];
  e[1] = s * qe[2];
  e[2] = s * qe[3];
}

/* z_B' = R (w x e_z) = w_y x_B - w_x y_B and f = -T z_B, so the part of f' across z_B is
 * -T (w_y x_B - w_x y_B); the heading rate gives w_z (the yaw rate seen along z_B) */
void hx_law_flat_rates(const double R_d[9], double thrust, const double fd[3], const double fdd[3],
                       double yaw_rate, double w_d[3], double wd_d[3])
{
  double xb[3] = {R_d[0], R_d[3], R_d[6]}, yb[3] = {R_d[1], R_d[4], R_d[7]};
  hx_v3_zero(w_d);
  hx_v3_zero(wd_d);
  if (!(thrust > 0))
    return;
  w_d[0] = hx_v3_dot(fd, yb) / thrust;
  w_d[1] = -hx_v3_dot(fd, xb) / thrust;
  w_d[2] = isfinite(yaw_rate) ? yaw_rate * R_d[8] : 0;
  wd_d[0] = hx_v3_dot(fdd, yb) / thrust;
  wd_d[1] = -hx_v3_dot(fdd, xb) / thrust;
}

void hx_law_ref_ahead(const hx_law_ref *ref, double tau, hx_law_ref *out)
{
  hx_law_ref r = *ref;
  double t2 = tau * tau / 2, t3 = t2 * tau / 3, t4 = t3 * tau / 4;
  for (int k = 0; k < 3; k++) {
    r.pos[k] = ref->pos[k] + ref->vel[k] * tau + ref->acc[k] * t2 + ref->jerk[k] * t3 + ref->snap[k] * t4;
    r.vel[k] = ref->vel[k] + ref->acc[k] * tau + ref->jerk[k] * t2 + ref->snap[k] * t3;
    r.acc[k] = ref->acc[k] + ref->jerk[k] * tau + ref->snap[k] * t2;
    r.jerk[k] = ref->jerk[k] + ref->snap[k] * tau;
  }
  r.yaw = ref->yaw + ref->yaw_rate * tau;
  *out = r;
}

int hx_law_limit_tilt(double f[3], double up_min, double tilt_max)
{
  int limited = 0;
  double up = -f[2];
  if (up < up_min) {
    up = up_min;
    limited = 1;
  }
  double h = hypot(f[0], f[1]), h_max = up * tan(tilt_max);
  if (h > h_max) {
    double s = h > 0 ? h_max / h : 0;
    f[0] *= s;
    f[1] *= s;
    limited = 1;
  }
  f[2] = -up;
  return limited;
}

void hx_law_predict(const double pos[3], const double vel[3], const double acc[3], const double q[4],
                    const double w[3], const double wd[3], double tau, hx_law_pred *out)
{
  double rot[3], dq[4];
  for (int k = 0; k < 3; k++) {
    out->pos[k] = pos[k] + vel[k] * tau + 0.5 * acc[k] * tau * tau;
    out->vel[k] = vel[k] + acc[k] * tau;
    out->rate[k] = w[k] + wd[k] * tau;
    rot[k] = w[k] * tau + 0.5 * wd[k] * tau * tau;
  }
  /* q (x) exp(rot / 2), rot the rotation vector in B */
  double a = hx_v3_norm(rot), s = a > 1e-12 ? sin(0.5 * a) / a : 0.5;
  dq[0] = cos(0.5 * a);
  dq[1] = s * rot[0];
  dq[2] = s * rot[1];
  dq[3] = s * rot[2];
  hx_q_mul(out->q, q, dq);
  hx_q_normalize(out->q);
  hx_q_to_m3(out->R, out->q);
}

int hx_law_allocate(const hx_rotor_cfg *rc, const double point[3], const double w[4], double *omega,
                    int *clamped)
{
  hx_alloc al;
  hx_alloc_result res;
  if (hx_alloc_build(&al, rc, point) != 0)
    return -1;
  hx_alloc_solve(&al, w, &res);
  memcpy(omega, res.omega, sizeof(double) * (size_t)rc->n);
  *clamped = res.clamped;
  if (!hx_law_finite(omega, rc->n))
    return -1;
  for (int j = 0; j < HX_NAX; j++)
    if (res.sat_pos[j] || res.sat_neg[j])
      return 1;
  return 0;
}

double hx_law_hover_speed(const hx_rotor_cfg *rc, double mass, double gravity)
{
  double kt = hx_rotor_kt(rc);
  double w = (kt > 0 && rc->n > 0) ? sqrt(mass * gravity / (rc->n * kt)) : 0;
  if (!isfinite(w))
    w = 0;
  return fmin(fmax(w, rc->omega_min), rc->omega_max);
}

int hx_law_inputs_ok(const hx_law_meas *m, int n, const hx_law_ref *ref)
{
  if (!hx_law_finite(m->pos, 3) || !hx_law_finite(m->vel, 3) || !hx_law_finite(m->acc_c, 3) ||
      !hx_law_finite(m->q, 4) || !hx_law_finite(m->rate, 3) || !hx_law_finite(m->ang_accel, 3) ||
      !hx_law_finite(m->omega, n) || !hx_law_finite(ref->pos, 3) || !isfinite(ref->yaw))
    return 0;
  double qn = sqrt(m->q[0] * m->q[0] + m->q[1] * m->q[1] + m->q[2] * m->q[2] + m->q[3] * m->q[3]);
  return qn > 0.5 && qn < 2.0;
}

void hx_law_predict_meas(const hx_law_meas *meas, const hx_law_model *m, double tau, double q[4],
                         double R[9], hx_law_pred *out)
{
  double a_rel[3], a_o[3];
  memcpy(q, meas->q, 4 * sizeof(double));
  hx_q_normalize(q);
  hx_q_to_m3(R, q);
  hx_law_cg_accel(m, R, meas->rate, a_rel);
  hx_v3_sub(a_o, meas->acc_c, a_rel);
  hx_law_predict(meas->pos, meas->vel, a_o, q, meas->rate, meas->ang_accel, tau, out);
}

double hx_law_tilt_max(const hx_rotor_cfg *rc, double mass, double gravity, double cap)
{
  double kt = hx_rotor_kt(rc), t_all = rc->n * kt * rc->omega_max * rc->omega_max;
  double c = mass * gravity / (0.8 * t_all);
  return (c > 0 && c < 1) ? fmin(cap, acos(c)) : (c >= 1 ? 0.0 : cap);
}

#define TILT_MAX_DEG 35.0     /* deg, cap of the thrust tilt */

int hx_law_base_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                         double period, hx_law_base *b)
{
  memset(b, 0, sizeof(*b));
  b->rotor = *rotor;
  b->gravity = gravity;
  b->mass = mp0->mass;
  hx_m3_copy(b->inertia, mp0->J_c);
  b->use_massprops = 1;
  b->use_ff = 1;
  /* the command acts half a hold and a motor lag later */
  b->lead = fmax(rotor->tau_m, 0.0) + 0.5 * fmax(period, 0.0);
  /* 0.6 / lead: 8 rad/s at 75 ms (10 and more diverge on the comparison scenario) */
  b->bw_att = b->lead > 0 ? fmin(0.6 / b->lead, 30.0) : 30.0;
  b->bw_pos = b->bw_att / 3;
  b->zeta = 0.8;
  b->tilt_max = hx_law_tilt_max(rotor, b->mass, gravity, hx_deg2rad(TILT_MAX_DEG));
  b->thrust_min = 0.1 * b->mass * gravity;
  hx_law_base_derive(b);
  double t_all = rotor->n * hx_rotor_kt(rotor) * rotor->omega_max * rotor->omega_max;
  return (b->mass * gravity < t_all && rotor->n >= 4) ? 0 : -1;
}

void hx_law_base_derive(hx_law_base *b)
{
  double wp = b->bw_pos, wa = b->bw_att, z = b->zeta;
  b->kp_pos = wp * wp;
  b->kd_pos = 2 * z * wp;
  b->ki_pos = 0.25 * wp * wp * wp;
  b->int_lim = 0.1 * b->gravity;
  b->kp_att = wa * wa;
  b->kd_att = 2 * z * wa;
}

int hx_law_choose_model(const hx_law_base *b, const hx_massprops *mp, hx_law_model *m)
{
  if (b->use_massprops && hx_law_massprops_ok(mp)) {
    hx_law_model_from(mp, b->lead, m);
    return 0;
  }
  hx_law_model_nominal(b->mass, b->inertia, m);
  return b->use_massprops;
}

void hx_law_integrate_position(const hx_law_base *b, double i[3], const double e[3], int limited,
                               double dt)
{
  if (!isfinite(dt) || !(dt > 0))
    return;
  for (int k = 0; k < 3; k++) {
    if (limited && e[k] * i[k] >= 0)
      continue;
    double v = fmin(fmax(i[k] + b->ki_pos * e[k] * dt, -b->int_lim), b->int_lim);
    if (isfinite(v))
      i[k] = v;
  }
}
