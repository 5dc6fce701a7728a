/* test_armsim: the arm participant's step functions.
 *
 * - The mass properties of step k are those of the scenario's joint motion at
 *   t_k = k dt (hx_arm_massprops of the trajectories' values), bit for bit.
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
  static hx_scenario moving, held;
  if (load("scenarios/hover-arm.yaml", &moving) == 0) {
    test_massprops(&moving);
    test_record(&moving);
  }
  if (load("scenarios/manipulator.yaml", &held) == 0)
    test_static_wrench(&held);
  return hx_check_done();
}
