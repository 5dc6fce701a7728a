/* test_compare: the comparison figures on cases small enough to check by hand.
 *
 * Window [1, 3] s, two rotors limited to [0, 100] rad/s. States: at t = 1 an error (3, 4, 0) m
 * (|e|^2 = 25), at t = 2 an error (0, 0, 2) m (4) and the attitude rolled 30 deg, at t = 3 none;
 * at t = 0 and 4 (outside) large errors and a 180 deg attitude that must not count. So the
 * position RMSE is sqrt(29 / 3), the altitude RMSE sqrt(4 / 3), the attitude error 30 deg.
 * Commands: (50, 50) from t = 0 (effort 0.5 per s), (100, 0) at t = 2 (both rotors at a limit,
 * effort 1 per s), (50, 50) at t = 2.5: effort 0.5 x 1 + 1 x 0.5 + 0.5 x 0.5 = 1.25 s over the
 * window, saturated 0.5 s. The largest errors: 5 m of position, 2 m of altitude; the tilt 30 deg
 * (the roll), the attitude RMS sqrt(30^2 / 3) deg. The same numbers come out of hx_compare_run over CSV files written
 * here in the format of a run's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hx_check.h"
#include "hx_compare.h"
#include "hx_math.h"

static const hx_compare_cfg cfg = {.t0 = 1, .t1 = 3, .n_rotors = 2, .omega_min = 0, .omega_max = 100,
                                   .sat_tol = 1e-9};

/* the states and commands of the hand case, as rows t, pos[3], q[4] and t, omega[2] */
static const double states[5][8] = {
  {0, 100, 0, 0, 0, 1, 0, 0},
  {1, 3, 4, -10, 1, 0, 0, 0},
  {2, 0, 0, -8, 0, 0, 0, 0},   // q filled in: 30 deg about x
  {3, 0, 0, -10, 1, 0, 0, 0},
  {4, 0, 50, 0, 0, 1, 0, 0},
};
static const double cmds[3][3] = {{0, 50, 50}, {2, 100, 0}, {2.5, 50, 50}};

/* the quaternion of state row i */
static void state_q(int i, double q[4])
{
  memcpy(q, &states[i][4], 4 * sizeof(double));
  if (i == 2)
    hx_q_from_euler(q, hx_deg2rad(30), 0, 0);
}

/* the expected figures of the hand case */
static void check_hand(const hx_compare_metrics *m)
{
  CHECK_NEAR(m->pos_rmse, sqrt(29.0 / 3.0), 1e-12);
  CHECK_NEAR(m->alt_rmse, sqrt(4.0 / 3.0), 1e-12);
  CHECK_NEAR(m->att_max, hx_deg2rad(30), 1e-9);
  CHECK_NEAR(m->att_rmse, hx_deg2rad(30) / sqrt(3.0), 1e-9);
  CHECK_NEAR(m->pos_max, 5.0, 1e-12);
  CHECK_NEAR(m->alt_max, 2.0, 1e-12);
  CHECK_NEAR(m->tilt_max, hx_deg2rad(30), 1e-7);
  CHECK_NEAR(m->effort, 1.25, 1e-12);
  CHECK_NEAR(m->sat_time, 0.5, 1e-12);
  CHECK(m->n_state == 3);
}

/* the accumulator fed directly */
static void test_hand(void)
{
  hx_compare_acc acc;
  hx_compare_metrics m;
  const double ref[3] = {0, 0, -10}, q_ref[4] = {1, 0, 0, 0};
  hx_compare_begin(&cfg, &acc);
  for (int i = 0; i < 5; i++) {
    double q[4];
    state_q(i, q);
    hx_compare_state(&cfg, &acc, states[i][0], &states[i][1], ref, q, q_ref);
  }
  for (int i = 0; i < 3; i++)
    hx_compare_cmd(&cfg, &acc, cmds[i][0], &cmds[i][1]);
  hx_compare_finish(&cfg, &acc, &m);
  check_hand(&m);
  // finish does not consume: a second finish gives the same
  hx_compare_metrics m2;
  hx_compare_finish(&cfg, &acc, &m2);
  CHECK(memcmp(&m, &m2, sizeof(m)) == 0);
}

/* the same case through files, with the references of a scenario (10 m up, level, north 0) */
static void test_files(void)
{
  static hx_scenario sc;
  char err[512], dir[] = "/tmp/hx-test-compare.XXXXXX", path[600];
  const char *sets[] = {"initial.position=[0, 0, -10]"};
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", sets, 1, &sc, err, sizeof(err)) == 0);
  CHECK(mkdtemp(dir) != NULL);
  snprintf(path, sizeof(path), "%s/state.csv", dir);
  FILE *f = fopen(path, "w");
  fprintf(f, "step[-],t[s],pos_o_x[m],pos_o_y[m],pos_o_z[m],q_w[-],q_x[-],q_y[-],q_z[-]\n");
  for (int i = 0; i < 5; i++) {
    double q[4];
    state_q(i, q);
    fprintf(f, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, states[i][0], states[i][1],
            states[i][2], states[i][3], q[0], q[1], q[2], q[3]);
  }
  fclose(f);
  snprintf(path, sizeof(path), "%s/command.csv", dir);
  f = fopen(path, "w");
  fprintf(f, "step[-],t[s],omega1[rad/s],omega2[rad/s],clamped[-]\n");
  for (int i = 0; i < 3; i++)
    fprintf(f, "%d,%.17g,%.17g,%.17g,0\n", i, cmds[i][0], cmds[i][1], cmds[i][2]);
  fclose(f);
  hx_compare_metrics m;
  char *text = NULL;
  size_t len = 0;
  FILE *series = open_memstream(&text, &len);
  CHECK(hx_compare_run(&sc, &cfg, dir, series, &m, err, sizeof(err)) == 0);
  check_hand(&m);
  fclose(series);
  // the error series: one row per state, |e| and the attitude error in degrees
  const char *want_series = "t[s],pos_err[m],att_err[deg]\n0,100.498756,180\n1,5,0\n2,2,30\n3,0,0\n";
  CHECK(text && strncmp(text, want_series, strlen(want_series)) == 0);
  free(text);

  // a run with fewer rotors in its command file than the scenario: the column is named
  hx_compare_cfg three = cfg;
  three.n_rotors = 3;
  CHECK(hx_compare_run(&sc, &three, dir, NULL, &m, err, sizeof(err)) == -1);
  char want[600];
  snprintf(want, sizeof(want), "%s/command.csv:1: no column omega3 in the header", dir);
  CHECK(strcmp(err, want) == 0);
  unlink(path);
  snprintf(path, sizeof(path), "%s/state.csv", dir);
  unlink(path);
  CHECK(hx_compare_run(&sc, &cfg, dir, NULL, &m, err, sizeof(err)) == -1);
  snprintf(want, sizeof(want), "%s/state.csv: cannot read: No such file or directory", dir);
  CHECK(strcmp(err, want) == 0);
  rmdir(dir);
}

/* the motion window and the references of shipped scenarios */
static void test_scenario(void)
{
  static hx_scenario sc;
  char err[512];
  double t0, t1, ref[3], q[4];
  // hover-arm: every joint starts and ends at rest, at 0 and 20 s
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) == 0);
  CHECK(hx_compare_motion_window(&sc, &t0, &t1) == 0);
  CHECK_NEAR(t0, 0.001, 1e-12);
  CHECK_NEAR(t1, 19.999, 1e-12);
  // the comparison scenario: the arm moves from 5 s to 45 s, as its comments say
  CHECK(hx_scenario_load("scenarios/controllers-arm-disturbance.yaml", NULL, 0, &sc, err, sizeof(err)) == 0);
  CHECK(hx_compare_motion_window(&sc, &t0, &t1) == 0);
  CHECK_NEAR(t0, 5.001, 1e-12);
  CHECK_NEAR(t1, 44.999, 1e-12);
  // the arm held: no window
  CHECK(hx_scenario_load("scenarios/manipulator.yaml", NULL, 0, &sc, err, sizeof(err)) == 0);
  CHECK(hx_compare_motion_window(&sc, &t0, &t1) == -1);
  // references: north waypoints, east held at the initial position, altitude, yaw
  const char *sets[] = {"references.north={kind: waypoints, points: [[0, 0], [10, 4]]}",
                        "initial.position=[0, 2, -10]", "references.yaw=90"};
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", sets, 3, &sc, err, sizeof(err)) == 0);
  hx_compare_reference(&sc, 5.0, ref, q);
  CHECK_NEAR(ref[0], 2.0, 1e-12);  // the quintic's midpoint
  CHECK_NEAR(ref[1], 2.0, 0);
  CHECK_NEAR(ref[2], -10.0, 0);
  CHECK_NEAR(q[0], cos(HX_PI / 4), 1e-12);
  CHECK_NEAR(q[3], sin(HX_PI / 4), 1e-12);
}

int main(void)
{
  test_hand();
  test_files();
  test_scenario();
  return hx_check_done();
}
