/* test_armsim: the arm participant's step functions.
 *
 * - The mass properties of step k are those of the scenario's joint motion at
 *   t_k = k dt (hx_arm_massprops of the trajectories' values), bit for bit.
 * - The motion over step k: its ends are the trajectories at t_k and t_k+1, each from inside
 *   the step, so consecutive steps meet bit for bit except where a motion starts at speed;
 *   a run of them each from the one before is the same as each on its own.
 * - The arm's record carries the same mass properties, bit for bit, as the
 *   batch the plant gets: the log shows exactly what the plant integrated.
 * - With the arm held still (manipulator.yaml) and the airframe hovering
 *   (specific force -g e_z, no rotation) the wrench is the arm's weight, m_arm g
 *   along +z_B (down), and its moment about O is r_cg x (m_arm g e_z).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_check.h"

/* load a shipped scenario or fail the test */
static int load(const char *path, hx_scenario *sc)
{
  char err[512];
  if (hx_scenario_load(path, NULL, 0, sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return -1;
  }
  return 0;
}

/* step k's mass properties against the trajectories evaluated here */
static void test_massprops(const hx_scenario *sc)
{
  for (int64_t k = 0; k < 2000; k += 173) {
    double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
    double t = (double)k * sc->dt;
    hx_massprops a, b;
    for (int j = 0; j < sc->arm.n_joints; j++)
      hx_traj_eval(&sc->joint[j], t, &q[j], &qd[j], &qdd[j]);
    hx_arm_massprops(&sc->arm, q, qd, qdd, &a);
    hx_armsim_massprops(sc, k, &b);
    CHECK(memcmp(&a, &b, sizeof(a)) == 0);
  }
}

/* the motion of step k: its start is the trajectories at t_k (rates from after t_k), its end
 * those at t_k+1 from before; so where nothing starts the end of one step is the start of the
 * next, bit for bit, and where a motion starts at speed (arm-hard: theta1 and theta3 at 0.2 s)
 * the step before ends at rest and the step from there starts moving */
static void test_motion(const hx_scenario *sc, const hx_scenario *hard)
{
  for (int64_t k = 0; k < 2000; k += 173) {
    hx_arm_motion a, b;
    double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
    hx_armsim_motion(sc, k, &a);
    hx_armsim_motion(sc, k + 1, &b);
    hx_armsim_joints(sc, k, q, qd, qdd);
    CHECK(memcmp(a.q0, q, sizeof(q)) == 0 && memcmp(a.qd0, qd, sizeof(qd)) == 0 &&
          memcmp(a.qdd0, qdd, sizeof(qdd)) == 0);
    CHECK(memcmp(a.q1, b.q0, sizeof(q)) == 0 && memcmp(a.qd1, b.qd0, sizeof(q)) == 0 &&
          memcmp(a.qdd1, b.qdd0, sizeof(q)) == 0);
  }
  hx_arm_motion before, after;
  int64_t k0 = (int64_t)(0.2 / hard->dt + 0.5);
  hx_armsim_motion(hard, k0 - 1, &before);
  hx_armsim_motion(hard, k0, &after);
  CHECK(before.qd1[0] == 0 && before.qd1[2] == 0);
  CHECK(fabs(after.qd0[0]) > 1 && fabs(after.qd0[2]) > 1);
  CHECK(memcmp(before.q1, after.q0, sizeof(before.q1)) == 0);
}

/* a run of motions each from the one before (hx_armsim_motion_next) is the same, bit for bit,
 * as each step's on its own: through arm-hard's start of two motions at speed at 0.2 s */
static void test_motion_next(const hx_scenario *sc)
{
  hx_arm_motion prev, m, ref;
  hx_armsim_motion(sc, 0, &prev);
  for (int64_t k = 1; k < 600; k++) {
    hx_armsim_motion_next(sc, k, &prev, &m);
    hx_armsim_motion(sc, k, &ref);
    CHECK(memcmp(&m, &ref, sizeof(m)) == 0);
    prev = m;
  }
}

/* the record's mass properties are the plant's, bit for bit; joints and time as at t_k */
static void test_record(const hx_scenario *sc)
{
  hx_vehicle_msg v;
  hx_arm_msg am;
  hx_massprops mp;
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  memset(&v, 0, sizeof(v));
  v.spec_force_o[2] = -sc->plant.gravity;
  hx_armsim_record(sc, 1234, &v, &am);
  hx_armsim_massprops(sc, 1234, &mp);
  hx_armsim_joints(sc, 1234, q, qd, qdd);
  CHECK(am.step == 1234);
  CHECK(am.t == 1234 * sc->dt);
  CHECK(am.n_joints == sc->arm.n_joints);
  CHECK(memcmp(&am.mp, &mp, sizeof(mp)) == 0);
  CHECK(memcmp(am.q, q, sizeof(q)) == 0 && memcmp(am.qd, qd, sizeof(qd)) == 0);
}

/* held arm at hover: the wrench is the arm's weight at its CG */
static void test_static_wrench(const hx_scenario *sc)
{
  hx_vehicle_msg v;
  hx_arm_msg am;
  double m_arm = 0, mc[3] = {0, 0, 0}, g = sc->plant.gravity;
  memset(&v, 0, sizeof(v));
  v.spec_force_o[2] = -g;
  hx_armsim_record(sc, 0, &v, &am);
  m_arm = am.mp.mass - sc->arm.airframe_mass;
  /* composite CG c = (m_arm r_arm) / M about O, so m_arm r_arm = M c */
  for (int i = 0; i < 3; i++)
    mc[i] = am.mp.mass * am.mp.c[i];
  CHECK(m_arm > 0);
  CHECK_NEAR(am.force[0], 0, 1e-9);
  CHECK_NEAR(am.force[1], 0, 1e-9);
  CHECK_REL(am.force[2], m_arm * g, 1e-9, 1e-9);
  /* (m r) x (0, 0, g) = (g (m r)_y, -g (m r)_x, 0) */
  CHECK_REL(am.moment[0], g * mc[1], 1e-9, 1e-9);
  CHECK_REL(am.moment[1], -g * mc[0], 1e-9, 1e-9);
  CHECK_NEAR(am.moment[2], 0, 1e-9);
}

int main(void)
{
  static hx_scenario moving, held, hard;
  if (load("scenarios/hover-arm.yaml", &moving) == 0 && load("scenarios/arm-hard.yaml", &hard) == 0) {
    test_massprops(&moving);
    test_motion(&moving, &hard);
    test_motion_next(&moving);
    test_motion_next(&hard);
    test_record(&moving);
  }
  if (load("scenarios/manipulator.yaml", &held) == 0)
    test_static_wrench(&held);
  return hx_check_done();
}
