/* test_validate: every reason a sample can be rejected for, at its boundaries.
 *
 * The samples are the vehicle of scenarios/hover-arm.yaml: a command at the rotor limits is
 * accepted and one ulp beyond is not; a NaN or an infinity in each class of field (time, the
 * arrays in use, the entries past the count, the virtual inputs) is "nonfinite"; wrong counts,
 * holds and quaternion norms are "range"; run ids must match and be NUL-terminated within their
 * cap; the step verdicts follow the taken / expected order.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_check.h"
#include "hx_validate.h"

/* a command the scenario accepts: every rotor at the middle of its range */
static hx_cmd_msg good_cmd(const hx_scenario *sc)
{
  hx_cmd_msg c;
  memset(&c, 0, sizeof(c));
  c.step = 100;
  c.t = 0.1;
  c.hold_steps = hx_scenario_hold(sc);
  c.n_rotors = sc->plant.rotor.n;
  for (int i = 0; i < c.n_rotors; i++)
    c.omega[i] = 0.5 * (sc->plant.rotor.omega_min + sc->plant.rotor.omega_max);
  return c;
}

/* a vehicle state the scenario accepts: level, at rest */
static hx_vehicle_msg good_state(const hx_scenario *sc)
{
  hx_vehicle_msg v;
  memset(&v, 0, sizeof(v));
  v.step = 100;
  v.t = 0.1;
  v.quat[0] = 1;
  v.altitude = 5;
  v.pos_o[2] = v.pos_c[2] = -5;
  v.n_rotors = sc->plant.rotor.n;
  return v;
}

static void test_reason_names(void)
{
  CHECK_STR(hx_val_reason_name(HX_VAL_OK), "ok");
  CHECK_STR(hx_val_reason_name(HX_VAL_NONFINITE), "nonfinite");
  CHECK_STR(hx_val_reason_name(HX_VAL_RANGE), "range");
  CHECK_STR(hx_val_reason_name(HX_VAL_RUN_ID), "run_id");
  CHECK_STR(hx_val_reason_name(HX_VAL_DUPLICATE), "duplicate");
  CHECK_STR(hx_val_reason_name(HX_VAL_STALE), "stale");
  CHECK_STR(hx_val_reason_name(HX_VAL_FUTURE), "future");
  CHECK_STR(hx_val_reason_name(HX_VAL_SOURCE), "source");
  CHECK_STR(hx_val_reason_name(HX_VAL_N), "unknown");
  CHECK_STR(hx_val_reason_name((hx_val_reason)-1), "unknown");
}

/* last taken 50, expected 100: at or below 50 duplicate, 51..99 stale, 100 ok, above future */
static void test_step(void)
{
  CHECK(hx_validate_step(100, 100, 50) == HX_VAL_OK);
  CHECK(hx_validate_step(50, 100, 50) == HX_VAL_DUPLICATE);
  CHECK(hx_validate_step(0, 100, 50) == HX_VAL_DUPLICATE);
  CHECK(hx_validate_step(INT64_MIN, 100, 50) == HX_VAL_DUPLICATE);
  CHECK(hx_validate_step(51, 100, 50) == HX_VAL_STALE);
  CHECK(hx_validate_step(99, 100, 50) == HX_VAL_STALE);
  CHECK(hx_validate_step(101, 100, 50) == HX_VAL_FUTURE);
  CHECK(hx_validate_step(INT64_MAX, 100, 50) == HX_VAL_FUTURE);
  /* nothing taken yet */
  CHECK(hx_validate_step(0, 0, -1) == HX_VAL_OK);
  CHECK(hx_validate_step(-1, 0, -1) == HX_VAL_DUPLICATE);
}

static void test_run_id(void)
{
  char buf[8];
  CHECK(hx_validate_run_id("run1", 8, "run1") == HX_VAL_OK);
  CHECK(hx_validate_run_id("run2", 8, "run1") == HX_VAL_RUN_ID);
  CHECK(hx_validate_run_id("run", 8, "run1") == HX_VAL_RUN_ID);
  CHECK(hx_validate_run_id("run12", 8, "run1") == HX_VAL_RUN_ID);
  CHECK(hx_validate_run_id("", 8, "run1") == HX_VAL_RUN_ID);
  CHECK(hx_validate_run_id(NULL, 8, "run1") == HX_VAL_RUN_ID);
  /* the terminator must be within the cap: 7 characters fit in 8, 8 do not */
  memcpy(buf, "abcdefg", 8);
  CHECK(hx_validate_run_id(buf, sizeof(buf), "abcdefg") == HX_VAL_OK);
  memcpy(buf, "abcdefgh", 8);
  CHECK(hx_validate_run_id(buf, sizeof(buf), "abcdefgh") == HX_VAL_RUN_ID);
  CHECK(hx_validate_run_id(buf, 0, "") == HX_VAL_RUN_ID);
}

/* rotor speeds: the limits themselves are accepted, one ulp beyond either is not */
static void test_command_limits(const hx_scenario *sc)
{
  const hx_rotor_cfg *rc = &sc->plant.rotor;
  hx_cmd_msg c = good_cmd(sc);
  CHECK(hx_validate_command(sc, &c) == HX_VAL_OK);
  for (int i = 0; i < rc->n; i++) {
    c = good_cmd(sc);
    c.omega[i] = rc->omega_max;
    CHECK(hx_validate_command(sc, &c) == HX_VAL_OK);
    c.omega[i] = nextafter(rc->omega_max, INFINITY);
    CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
    c.omega[i] = rc->omega_min;
    CHECK(hx_validate_command(sc, &c) == HX_VAL_OK);
    c.omega[i] = nextafter(rc->omega_min, -INFINITY);
    CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  }
}

/* NaN and infinity in each class of field of a command */
static void test_command_nonfinite(const hx_scenario *sc)
{
  const double bad[3] = {NAN, INFINITY, -INFINITY};
  for (int b = 0; b < 3; b++) {
    hx_cmd_msg c = good_cmd(sc);
    c.t = bad[b];
    CHECK(hx_validate_command(sc, &c) == HX_VAL_NONFINITE);
    for (int i = 0; i < HX_MAX_ROTORS; i++) {   /* in use and past n_rotors */
      c = good_cmd(sc);
      c.omega[i] = bad[b];
      CHECK(hx_validate_command(sc, &c) == HX_VAL_NONFINITE);
    }
    for (int i = 0; i < 4; i++) {
      c = good_cmd(sc);
      c.u[i] = bad[b];
      CHECK(hx_validate_command(sc, &c) == HX_VAL_NONFINITE);
    }
  }
  /* a NaN is reported as such also when a count is wrong too */
  {
    hx_cmd_msg c = good_cmd(sc);
    c.n_rotors = 99;
    c.omega[0] = NAN;
    CHECK(hx_validate_command(sc, &c) == HX_VAL_NONFINITE);
  }
}

/* counts, hold and the clamped count of a command */
static void test_command_counts(const hx_scenario *sc)
{
  hx_cmd_msg c = good_cmd(sc);
  int n = sc->plant.rotor.n;
  c.n_rotors = n - 1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c.n_rotors = n + 1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c.n_rotors = -1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c = good_cmd(sc);
  c.hold_steps = 0;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c.hold_steps = hx_scenario_hold(sc) + 1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c = good_cmd(sc);
  c.clamped = n;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_OK);
  c.clamped = n + 1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
  c.clamped = -1;
  CHECK(hx_validate_command(sc, &c) == HX_VAL_RANGE);
}

/* every double of a vehicle state, one at a time, NaN then infinite */
static void test_vehicle_nonfinite(const hx_scenario *sc)
{
  hx_vehicle_msg v = good_state(sc);
  double *fields[] = {&v.t, v.pos_c, v.vel_c, v.quat, v.rates, v.euler, v.pos_o, v.vel_o,
                      &v.altitude, v.rotor_speed, &v.thrust, v.accel_c, v.ang_accel,
                      v.spec_force_o};
  const int len[] = {1, 3, 3, 4, 3, 3, 3, 3, 1, HX_MAX_ROTORS, 1, 3, 3, 3};
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_OK);
  for (size_t f = 0; f < sizeof(len) / sizeof(len[0]); f++)
    for (int i = 0; i < len[f]; i++) {
      double keep = fields[f][i];
      fields[f][i] = NAN;
      CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_NONFINITE);
      fields[f][i] = -INFINITY;
      CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_NONFINITE);
      fields[f][i] = keep;
    }
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_OK);
}

/* the quaternion's norm within 1e-6 of 1; the rotor count; the failure count */
static void test_vehicle_range(const hx_scenario *sc)
{
  hx_vehicle_msg v = good_state(sc);
  v.quat[0] = 1 + 0.9e-6;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_OK);
  v.quat[0] = 1 + 1.1e-6;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
  v.quat[0] = 1 - 1.1e-6;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
  v.quat[0] = 0;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
  /* a unit quaternion that is not the identity */
  v.quat[0] = cos(0.3);
  v.quat[2] = sin(0.3);
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_OK);
  v = good_state(sc);
  v.n_rotors = sc->plant.rotor.n + 1;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
  v.n_rotors = -1;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
  v = good_state(sc);
  v.integ_failures = -1;
  CHECK(hx_validate_vehicle(sc, &v) == HX_VAL_RANGE);
}

/* the arm's own mass properties pass; NaN in each member, mass and symmetry */
static void test_massprops(const hx_scenario *sc)
{
  hx_massprops mp, m;
  double *fields[9];
  const int len[9] = {1, 3, 3, 3, 9, 9, 9, 3, 3};
  hx_armsim_massprops(sc, 1234, &mp);
  CHECK(hx_validate_massprops(&mp) == HX_VAL_OK);
  m = mp;
  fields[0] = &m.mass; fields[1] = m.c; fields[2] = m.cd; fields[3] = m.cdd; fields[4] = m.J_o;
  fields[5] = m.J_c; fields[6] = m.J_c_dot; fields[7] = m.h_rel; fields[8] = m.h_rel_dot;
  for (int f = 0; f < 9; f++)
    for (int i = 0; i < len[f]; i++) {
      double keep = fields[f][i];
      fields[f][i] = NAN;
      CHECK(hx_validate_massprops(&m) == HX_VAL_NONFINITE);
      fields[f][i] = INFINITY;
      CHECK(hx_validate_massprops(&m) == HX_VAL_NONFINITE);
      fields[f][i] = keep;
    }
  m = mp;
  m.mass = 0;
  CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
  m.mass = -1;
  CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
  /* asymmetry: 1e-10 of the largest entry passes, 1e-8 does not, in J_o and in J_c */
  for (int w = 0; w < 2; w++) {
    double *J;
    double scale = 0;
    m = mp;
    J = w ? m.J_c : m.J_o;
    for (int i = 0; i < 9; i++)
      scale = fabs(J[i]) > scale ? fabs(J[i]) : scale;
    J[1] += 1e-10 * scale;
    CHECK(hx_validate_massprops(&m) == HX_VAL_OK);
    J[1] += 1e-8 * scale;
    CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
    J[1] = (w ? mp.J_c : mp.J_o)[1];
    J[5] += 1e-8 * scale;
    CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
  }
  /* symmetric but not positive definite (zero, or one negative principal moment): the plant's
   * right-hand side would fail on it, so it is a rejected sample, not a run-ending fault */
  for (int w = 0; w < 2; w++) {
    m = mp;
    double *J = w ? m.J_c : m.J_o;
    memset(J, 0, 9 * sizeof *J);
    CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
    m = mp;
    J = w ? m.J_c : m.J_o;
    J[8] = -J[8];
    CHECK(hx_validate_massprops(&m) == HX_VAL_RANGE);
  }
  /* J_c_dot need not be symmetric-checked beyond finiteness: it is a rate */
  m = mp;
  m.J_c_dot[1] += 1;
  CHECK(hx_validate_massprops(&m) == HX_VAL_OK);
}

/* the arm's own motion passes; NaN or infinity in each of its arrays; an angle past a joint
 * limit at either end; a rate or acceleration past its bound */
static void test_motion(const hx_scenario *sc)
{
  hx_arm_motion good, m;
  double *arrays[6];
  hx_armsim_motion(sc, 1234, &good);
  CHECK(hx_validate_motion(sc, &good) == HX_VAL_OK);
  m = good;
  arrays[0] = m.q0; arrays[1] = m.qd0; arrays[2] = m.qdd0;
  arrays[3] = m.q1; arrays[4] = m.qd1; arrays[5] = m.qdd1;
  for (int a = 0; a < 6; a++)
    for (int j = 0; j < HX_MAX_JOINTS; j++) {
      double keep = arrays[a][j];
      arrays[a][j] = NAN;
      CHECK(hx_validate_motion(sc, &m) == HX_VAL_NONFINITE);
      arrays[a][j] = -INFINITY;
      CHECK(hx_validate_motion(sc, &m) == HX_VAL_NONFINITE);
      arrays[a][j] = keep;
    }
  for (int j = 0; j < sc->arm.n_joints; j++) {
    m = good;
    m.q0[j] = sc->arm.joint[j].q_max + 1e-6;
    CHECK(hx_validate_motion(sc, &m) == HX_VAL_RANGE);
    m = good;
    m.q1[j] = sc->arm.joint[j].q_min - 1e-6;
    CHECK(hx_validate_motion(sc, &m) == HX_VAL_RANGE);
    m = good;
    m.q1[j] = sc->arm.joint[j].q_min;
    CHECK(hx_validate_motion(sc, &m) == HX_VAL_OK);
  }
  m = good;
  m.qd1[1] = HX_VAL_RATE_MAX;
  CHECK(hx_validate_motion(sc, &m) == HX_VAL_OK);
  m.qd1[1] = 1.001 * HX_VAL_RATE_MAX;
  CHECK(hx_validate_motion(sc, &m) == HX_VAL_RANGE);
  m = good;
  m.qdd0[2] = -1.001 * HX_VAL_ACCEL_MAX;
  CHECK(hx_validate_motion(sc, &m) == HX_VAL_RANGE);
}

/* the arm's own record passes; NaN in each class; joint count; its mass properties */
static void test_arm(const hx_scenario *sc)
{
  hx_vehicle_msg v = good_state(sc);
  hx_arm_msg a, b;
  v.spec_force_o[2] = -9.81;
  hx_armsim_record(sc, 1230, &v, &a);
  CHECK(hx_validate_arm(sc, &a) == HX_VAL_OK);
  b = a; b.t = NAN;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.q[HX_MAX_JOINTS - 1] = INFINITY;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.qd[0] = NAN;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.qdd[1] = NAN;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.force[2] = NAN;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.moment[0] = -INFINITY;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.mp.J_c[4] = NAN;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_NONFINITE);
  b = a; b.mp.mass = -1;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_RANGE);
  b = a; b.n_joints = sc->arm.n_joints + 1;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_RANGE);
  b = a; b.n_joints = -1;
  CHECK(hx_validate_arm(sc, &b) == HX_VAL_RANGE);
}

static void test_counts(void)
{
  hx_val_counts c;
  char buf[128];
  memset(&c, 0, sizeof(c));
  CHECK(hx_val_rejected_total(&c) == 0);
  hx_val_format(&c, buf, sizeof(buf));
  CHECK_STR(buf, "0 rejected");
  hx_val_count(&c, HX_VAL_OK);
  hx_val_count(&c, HX_VAL_OK);
  hx_val_count(&c, HX_VAL_NONFINITE);
  hx_val_count(&c, HX_VAL_NONFINITE);
  hx_val_count(&c, HX_VAL_RANGE);
  hx_val_count(&c, HX_VAL_N);             /* out of range: ignored */
  hx_val_count(&c, (hx_val_reason)-3);
  CHECK(c.accepted == 2);
  CHECK(c.rejected[HX_VAL_NONFINITE] == 2);
  CHECK(c.rejected[HX_VAL_RANGE] == 1);
  CHECK(hx_val_rejected_total(&c) == 3);
  hx_val_format(&c, buf, sizeof(buf));
  CHECK_STR(buf, "3 rejected: 2 nonfinite, 1 range");
  hx_val_count(&c, HX_VAL_SOURCE);
  hx_val_format(&c, buf, sizeof(buf));
  CHECK_STR(buf, "4 rejected: 2 nonfinite, 1 range, 1 source");
  /* truncated, still terminated */
  CHECK(hx_val_format(&c, buf, 12) == 11);
  CHECK_STR(buf, "4 rejected:");
  CHECK(hx_val_format(&c, buf, 1) == 0);
  CHECK_STR(buf, "");
}

int main(void)
{
  hx_scenario sc;
  char err[512];
  if (hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "fatal: %s\n", err);
    return 1;
  }
  test_reason_names();
  test_step();
  test_run_id();
  test_command_limits(&sc);
  test_command_nonfinite(&sc);
  test_command_counts(&sc);
  test_vehicle_nonfinite(&sc);
  test_vehicle_range(&sc);
  test_massprops(&sc);
  test_motion(&sc);
  test_arm(&sc);
  test_counts();
  return hx_check_done();
}
