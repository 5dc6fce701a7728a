/* hx_armsim: the arm participant's step logic (see the header). */
#include "hx_armsim.h"

#include <string.h>

void hx_armsim_joints(const hx_scenario *sc, int64_t k, double *q, double *qd, double *qdd)
{
  double t = (double)k * sc->dt;
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval(&sc->joint[j], t, &q[j], &qd[j], &qdd[j]);
}

void hx_armsim_motion(const hx_scenario *sc, int64_t k, hx_arm_motion *m)
{
  double t1 = (double)(k + 1) * sc->dt;
  memset(m, 0, sizeof(*m));
  hx_armsim_joints(sc, k, m->q0, m->qd0, m->qdd0);
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval_before(&sc->joint[j], t1, &m->q1[j], &m->qd1[j], &m->qdd1[j]);
}

void hx_armsim_motion_next(const hx_scenario *sc, int64_t k, const hx_arm_motion *prev,
                           hx_arm_motion *m)
{
  double t0 = (double)k * sc->dt, t1 = (double)(k + 1) * sc->dt;
  memset(m, 0, sizeof(*m));
  for (int j = 0; j < sc->arm.n_joints; j++) {
    const hx_traj *tr = &sc->joint[j];
    if (hx_traj_sides_agree(tr, t0)) {
      m->q0[j] = prev->q1[j];
      m->qd0[j] = prev->qd1[j];
      m->qdd0[j] = prev->qdd1[j];
    } else {
      hx_traj_eval(tr, t0, &m->q0[j], &m->qd0[j], &m->qdd0[j]);
    }
    hx_traj_eval_before(tr, t1, &m->q1[j], &m->qd1[j], &m->qdd1[j]);
  }
}

void hx_armsim_massprops(const hx_scenario *sc, int64_t k, hx_massprops *mp)
{
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  hx_arm_kin kin;
  hx_armsim_joints(sc, k, q, qd, qdd);
  hx_arm_kinematics(&sc->arm, q, qd, qdd, &kin);
  hx_arm_massprops_kin(&sc->arm, &kin, mp);
}

void hx_armsim_record(const hx_scenario *sc, int64_t k, const hx_vehicle_msg *v, hx_arm_msg *out)
{
  hx_arm_kin kin;
  memset(out, 0, sizeof(*out));
  out->step = k;
  out->t = (double)k * sc->dt;
  out->n_joints = sc->arm.n_joints;
  hx_armsim_joints(sc, k, out->q, out->qd, out->qdd);
  /* the kinematics are recomputed rather than kept from the mass properties: the same inputs
   * give the same bits, and the arm then keeps nothing per step */
  hx_arm_kinematics(&sc->arm, out->q, out->qd, out->qdd, &kin);
  hx_arm_massprops_kin(&sc->arm, &kin, &out->mp);
  hx_arm_wrench(&sc->arm, &kin, v->spec_force_o, v->rates, v->ang_accel, out->force, out->moment);
}
