/* hx_geometric: geometric tracking control on SE(3) (equations in hx_geometric.h).
 *
 * One update, in order: check the inputs; pick the vehicle model; predict the state and
 * advance the reference by the lead; the force A and its limits; the attitude setpoint and its
 * flat rates; Lee's errors and moment with the arm's coupling torque; the allocation about c;
 * then the position integrators, frozen while the force is limited. Nothing in the state
 * changes on unusable inputs.
 */
#include "hx_geometric.h"

#include <math.h>
#include <string.h>

#include "hx_alloc.h"
#include "hx_math.h"

int hx_geometric_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                          double period, hx_geometric_cfg *cfg)
{
  memset(cfg, 0, sizeof(*cfg));
  return hx_law_base_defaults(rotor, gravity, mp0, period, &cfg->base);
}

void hx_geometric_reset(const hx_geometric_cfg *cfg, hx_geometric_state *st)
{
  memset(st, 0, sizeof(*st));
  double w = hx_law_hover_speed(&cfg->base.rotor, cfg->base.mass, cfg->base.gravity);
  for (int i = 0; i < cfg->base.rotor.n; i++)
    st->omega_last[i] = w;
}

/* the held command */
static int output_held(const hx_geometric_cfg *cfg, const hx_geometric_state *st, int status,
                       hx_geometric_out *out)
{
  memset(out, 0, sizeof(*out));
  out->n = cfg->base.rotor.n;
  memcpy(out->omega, st->omega_last, sizeof(out->omega));
  hx_alloc_virtual(&cfg->base.rotor, out->omega, out->u);
  hx_m3_eye(out->R_d);
  out->status = status;
  return status;
}

/* -A = M (-k_x e_x - k_v e_v - int + a_d + a_rel - g e3) negated to the thrust force, limited;
 * returns 1 if it was limited */
static int thrust_force(const hx_geometric_cfg *cfg, const hx_geometric_state *st,
                        const hx_law_model *m, const hx_law_pred *p, const hx_law_ref *ref,
                        double f[3])
{
  double a_rel[3] = {0, 0, 0};
  if (cfg->base.use_ff)
    hx_law_cg_accel(m, p->R, p->rate, a_rel);
  for (int k = 0; k < 3; k++) {
    double a = -cfg->base.kp_pos * (p->pos[k] - ref->pos[k]) - cfg->base.kd_pos * (p->vel[k] - ref->vel[k]) +
               st->pos_int[k] + (cfg->base.use_ff ? ref->acc[k] : 0) + a_rel[k];
    f[k] = m->mass * (a - (k == 2 ? cfg->base.gravity : 0));
  }
  return hx_law_limit_tilt(f, fmax(cfg->base.thrust_min, 0.0), cfg->base.tilt_max);
}

/* the vee of the skew part: (M - M^T)^v / 2 */
static void vee_skew(const double M[9], double v[3])
{
  v[0] = 0.5 * (M[7] - M[5]);
  v[1] = 0.5 * (M[2] - M[6]);
  v[2] = 0.5 * (M[3] - M[1]);
}

/* Lee's moment about c: J (-k_R e_R - k_W e_W) + W x J W - J (W^ E W_d - E W_d') + coupling,
 * E = R^T R_d */
static void moment(const hx_geometric_cfg *cfg, const hx_law_model *m, const hx_law_pred *p,
                   const double w_d[3], const double wd_d[3], hx_geometric_out *o, double mc[3])
{
  double Rt[9], E[9], RdtR[9], tmp[9], ew[3], ewd[3], a[3], jw[3], t[3], arm[3];
  hx_m3_transpose(Rt, p->R);
  hx_m3_mul(E, Rt, o->R_d);
  hx_m3_transpose(tmp, E);  /* R_d^T R */
  hx_m3_copy(RdtR, tmp);
  vee_skew(RdtR, o->e_R);   /* (R_d^T R - R^T R_d)^v / 2 */
  hx_m3_mulv(ew, E, w_d);
  hx_m3_mulv(ewd, E, wd_d);
  hx_v3_sub(o->e_W, p->rate, ew);
  hx_v3_cross(t, p->rate, ew);
  for (int k = 0; k < 3; k++)
    a[k] = -cfg->base.kp_att * o->e_R[k] - cfg->base.kd_att * o->e_W[k] - t[k] + ewd[k];
  hx_m3_mulv(mc, m->J, a);
  hx_m3_mulv(jw, m->J, p->rate);
  hx_v3_cross(t, p->rate, jw);
  hx_v3_add(mc, mc, t);
  if (cfg->base.use_ff) {
    hx_law_arm_torque(m, p->rate, arm);
    hx_v3_add(mc, mc, arm);
  }
}

int hx_geometric_update(const hx_geometric_cfg *cfg, hx_geometric_state *st,
                        const hx_law_meas *meas, const hx_law_ref *ref_now,
                        const hx_massprops *mp, double dt, hx_geometric_out *out)
{
  if (!hx_law_inputs_ok(meas, 0, ref_now))
    return output_held(cfg, st, HX_GEO_HELD, out);

  hx_geometric_out o;
  hx_law_model m;
  hx_law_pred p;
  hx_law_ref ref;
  double q[4], R[9], fd[3], fdd[3], w_d[3], wd_d[3], mc[3], zb[3];

  memset(&o, 0, sizeof(o));
  o.n = cfg->base.rotor.n;
  if (hx_law_choose_model(&cfg->base, mp, &m))
    o.status |= HX_GEO_NO_MASSPROPS;
  hx_law_predict_meas(meas, &m, cfg->base.lead, q, R, &p);
  hx_law_ref_ahead(ref_now, cfg->base.lead, &ref);

  if (thrust_force(cfg, st, &m, &p, &ref, o.force_sp))
    o.status |= HX_GEO_TILT_LIMITED;
  hx_law_attitude_of(o.force_sp, ref.yaw, o.R_d);
  hx_v3_scale(fd, ref.jerk, cfg->base.use_ff ? m.mass : 0);
  hx_v3_scale(fdd, ref.snap, cfg->base.use_ff ? m.mass : 0);
  hx_law_flat_rates(o.R_d, hx_v3_norm(o.force_sp), fd, fdd, cfg->base.use_ff ? ref.yaw_rate : 0, w_d, wd_d);
  moment(cfg, &m, &p, w_d, wd_d, &o, mc);
  zb[0] = p.R[2], zb[1] = p.R[5], zb[2] = p.R[8];
  o.wrench_sp[0] = fmax(-hx_v3_dot(o.force_sp, zb), 0.0);
  hx_v3_copy(o.wrench_sp + 1, mc);
  if (!hx_law_finite(o.wrench_sp, 4) || !hx_law_finite(o.R_d, 9))
    return output_held(cfg, st, o.status | HX_GEO_HELD, out);
  double point[3] = {0, 0, 0};
  if (m.arm)
    hx_v3_copy(point, m.c);
  int r = hx_law_allocate(&cfg->base.rotor, point, o.wrench_sp, o.omega, &o.clamped);
  if (r < 0)
    return output_held(cfg, st, o.status | HX_GEO_ALLOC_FAILED, out);
  if (r > 0)
    o.status |= HX_GEO_SATURATED;
  hx_alloc_virtual(&cfg->base.rotor, o.omega, o.u);

  hx_geometric_state next = *st;
  double e[3];
  hx_v3_sub(e, ref.pos, p.pos);
  hx_law_integrate_position(&cfg->base, next.pos_int, e, o.status & HX_GEO_TILT_LIMITED, dt);
  next.started = 1;
  memcpy(next.omega_last, o.omega, sizeof(next.omega_last));
  *st = next;
  *out = o;
  return o.status;
}
