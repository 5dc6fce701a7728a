/* test_sweep: a sweep's grid expansion, its points' settings, its rows and the envelope margin.
 *
 * Grid: mass = 0:10:3 (0, 5, 10) x speed = 0.5,2 x controllers pid and cascade-mp (cascade with
 * one more setting): 12 points, controller slowest, the last axis fastest. Random: the same
 * draws for the same seed whatever the order they are asked in, inside [LO, HI], a list axis
 * only its values. Rows: a reason with commas and quotes survives the CSV round trip; a row's id
 * is read back. The margin is the largest figure / limit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_sweep.h"

/* the grid of the header */
static void make_grid(hx_sweep_spec *sp)
{
  char err[256];
  memset(sp, 0, sizeof *sp);
  CHECK(hx_sweep_add_axis(sp, "arm.bodies[3].mass=0:10:3", err, sizeof err) == 0);
  CHECK(hx_sweep_add_axis(sp, "run.arm_speed= 0.5, 2", err, sizeof err) == 0);
  CHECK(hx_sweep_add_controllers(sp, "pid,cascade-mp=cascade+cascade.use_massprops=true", err, sizeof err) == 0);
}

/* axes and controllers from their text */
static void test_parse(void)
{
  hx_sweep_spec sp;
  make_grid(&sp);
  CHECK(sp.n_axes == 2);
  CHECK_STR(sp.axis[0].key, "arm.bodies[3].mass");
  CHECK(sp.axis[0].n == 3 && sp.axis[0].range);
  CHECK_STR(sp.axis[0].value[0], "0");
  CHECK_STR(sp.axis[0].value[1], "5");
  CHECK_STR(sp.axis[0].value[2], "10");
  CHECK(sp.axis[1].n == 2 && !sp.axis[1].range);
  CHECK_STR(sp.axis[1].value[0], "0.5");
  CHECK_STR(sp.axis[1].value[1], "2");
  CHECK(sp.n_ctl == 2);
  CHECK_STR(sp.ctl[0].label, "pid");
  CHECK(sp.ctl[0].n_sets == 1);
  CHECK_STR(sp.ctl[0].set[0], HX_SWEEP_CTL_KEY "=pid");
  CHECK_STR(sp.ctl[1].label, "cascade-mp");
  CHECK(sp.ctl[1].n_sets == 2);
  CHECK_STR(sp.ctl[1].set[0], HX_SWEEP_CTL_KEY "=cascade");
  CHECK_STR(sp.ctl[1].set[1], "cascade.use_massprops=true");

  // a range's last value is HI itself; N = 1 is LO
  hx_sweep_spec r;
  char err[256];
  memset(&r, 0, sizeof r);
  CHECK(hx_sweep_add_axis(&r, "a=0.1:0.7:7", err, sizeof err) == 0);
  CHECK_STR(r.axis[0].value[6], "0.7");
  CHECK_STR(r.axis[0].value[3], "0.4");
  CHECK(hx_sweep_add_axis(&r, "b=3:9:1", err, sizeof err) == 0);
  CHECK(r.axis[1].n == 1);
  CHECK_STR(r.axis[1].value[0], "3");
  // refused: no '=', an empty value, a bad range, a key twice, a variant without a name
  const char *bad[] = {"mass", "=1,2", "a=1,,2", "a=", "a=1:2", "a=1:x:3", "a=1:2:0", "a=1:2:3:4", "b=1"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    err[0] = '\0';
    CHECK(hx_sweep_add_axis(&r, bad[i], err, sizeof err) < 0);
    CHECK(err[0] != '\0');
  }
  CHECK(r.n_axes == 2);
  CHECK(hx_sweep_add_controllers(&r, "pid,", err, sizeof err) < 0);
  CHECK(hx_sweep_add_controllers(&r, "x=", err, sizeof err) < 0);
  CHECK(hx_sweep_add_controllers(&r, "x=cascade+novalue", err, sizeof err) < 0);
  memset(&r, 0, sizeof r);
  CHECK(hx_sweep_add_controllers(&r, "pid,pid", err, sizeof err) < 0);
}

/* the full grid in order, and each point's settings */
static void test_grid(void)
{
  hx_sweep_spec sp;
  hx_sweep_point pt;
  make_grid(&sp);
  CHECK(hx_sweep_count(&sp) == 12);
  // point 0: mass 0, speed 0.5, pid; 1: speed 2; 2: mass 5; 6: the second controller
  hx_sweep_point_of(&sp, 0, &pt);
  CHECK(pt.id == 0 && pt.ctl == 0);
  CHECK_STR(pt.value[0], "0");
  CHECK_STR(pt.value[1], "0.5");
  CHECK(pt.n_sets == 3);
  CHECK_STR(pt.set[0], "arm.bodies[3].mass=0");
  CHECK_STR(pt.set[1], "run.arm_speed=0.5");
  CHECK_STR(pt.set[2], HX_SWEEP_CTL_KEY "=pid");
  hx_sweep_point_of(&sp, 1, &pt);
  CHECK_STR(pt.value[0], "0");
  CHECK_STR(pt.value[1], "2");
  hx_sweep_point_of(&sp, 2, &pt);
  CHECK_STR(pt.value[0], "5");
  CHECK_STR(pt.value[1], "0.5");
  hx_sweep_point_of(&sp, 11, &pt);
  CHECK(pt.ctl == 1);
  CHECK_STR(pt.value[0], "10");
  CHECK_STR(pt.value[1], "2");
  CHECK(pt.n_sets == 4);
  CHECK_STR(pt.set[3], "cascade.use_massprops=true");
  CHECK_STR(hx_sweep_ctl_label(&sp, &pt), "cascade-mp");
  // every combination once
  int seen[3][2][2] = {{{0}}};
  for (long id = 0; id < 12; id++) {
    hx_sweep_point_of(&sp, id, &pt);
    int m = atoi(pt.value[0]) / 5, s = strcmp(pt.value[1], "2") == 0;
    seen[m][s][pt.ctl]++;
  }
  for (int m = 0; m < 3; m++)
    for (int s = 0; s < 2; s++)
      CHECK(seen[m][s][0] == 1 && seen[m][s][1] == 1);
  // without controllers: the scenario's own, one point per grid point
  sp.n_ctl = 0;
  CHECK(hx_sweep_count(&sp) == 6);
  hx_sweep_point_of(&sp, 5, &pt);
  CHECK(pt.ctl == -1 && pt.n_sets == 2);
  CHECK_STR(hx_sweep_ctl_label(&sp, &pt), "scenario");
}

/* Monte Carlo draws: deterministic in (seed, sample), in range, paired across controllers */
static void test_random(void)
{
  hx_sweep_spec sp;
  hx_sweep_point a, b;
  make_grid(&sp);
  sp.random = 50;
  sp.seed = 7;
  CHECK(hx_sweep_count(&sp) == 100);
  double lo = 1e9, hi = -1e9;
  for (long id = 49; id >= 0; id--) {
    hx_sweep_point_of(&sp, id, &a);
    hx_sweep_point_of(&sp, id + 50, &b);   // the same draw with the other controller
    CHECK_STR(a.value[0], b.value[0]);
    CHECK_STR(a.value[1], b.value[1]);
    CHECK(a.ctl == 0 && b.ctl == 1);
    double m = atof(a.value[0]);
    CHECK(m >= 0 && m <= 10);
    lo = fmin(lo, m), hi = fmax(hi, m);
    CHECK(strcmp(a.value[1], "0.5") == 0 || strcmp(a.value[1], "2") == 0);
  }
  CHECK(lo < 2 && hi > 8);   // 50 uniform draws spread over the range
  hx_sweep_point_of(&sp, 3, &a);
  hx_sweep_point_of(&sp, 3, &b);
  CHECK(memcmp(&a, &b, sizeof a) == 0);
  sp.seed = 8;
  hx_sweep_point_of(&sp, 3, &b);
  CHECK(strcmp(a.value[0], b.value[0]) != 0);
}

/* rows: header, key and result parts, quoting, the id */
static void test_rows(void)
{
  hx_sweep_spec sp;
  hx_sweep_point pt;
  hx_sweep_result res;
  char buf[HX_SWEEP_ROW_MAX], *field[64];
  make_grid(&sp);
  CHECK(hx_sweep_header(&sp, buf, sizeof buf) > 0);
  CHECK_STR(buf, "point,arm.bodies[3].mass,run.arm_speed,controller,status,reason,steps,max_tilt[deg],"
                 "pos_rmse[m],pos_max[m],att_rmse[deg],att_max[deg],alt_max[m],sat_time[s],effort[s],margin,pass\n");
  hx_sweep_point_of(&sp, 7, &pt);
  memset(&res, 0, sizeof res);
  res.status = HX_SWEEP_REFUSED;
  snprintf(res.reason, sizeof res.reason, "--set:1: arm.bodies[3].mass: must be >= 0 (got \"-1\", sic)");
  int n = hx_sweep_row(&sp, &pt, &res, buf, sizeof buf);
  CHECK(n > 0 && buf[n - 1] == '\n');
  CHECK(hx_sweep_row_id(buf) == 7);
  int nf = hx_sweep_csv_split(buf, field, 64);
  CHECK(nf == 17);
  CHECK_STR(field[4], "refused");
  CHECK_STR(field[5], res.reason);
  CHECK_STR(field[7], "");
  // a completed point inside an envelope
  memset(&res, 0, sizeof res);
  res.status = HX_SWEEP_COMPLETED;
  res.steps = 1000;
  res.m.n_state = 10;
  res.m.tilt_max = hx_deg2rad(7.5);
  res.has_envelope = 1;
  res.margin = 0.5;
  res.pass = 1;
  CHECK(hx_sweep_row_result(&res, buf, sizeof buf) > 0);
  nf = hx_sweep_csv_split(buf, field, 64);
  CHECK(nf == 13);
  CHECK_STR(field[0], "completed");
  CHECK_STR(field[3], "7.5");
  CHECK_STR(field[11], "0.5");
  CHECK_STR(field[12], "yes");
  CHECK(hx_sweep_row_id("12,a") == 12);
  CHECK(hx_sweep_row_id("x,a") == -1);
  CHECK(hx_sweep_row_id("-1,a") == -1);
  CHECK(hx_sweep_row_id("3") == -1);
}

/* the margin: the largest figure / limit; no limit, no share */
static void test_margin(void)
{
  hx_envelope env = {1, hx_deg2rad(10), 2.0, INFINITY};
  hx_compare_metrics m;
  memset(&m, 0, sizeof m);
  m.tilt_max = hx_deg2rad(5);
  m.pos_max = 3.0;
  m.sat_time = 100;
  CHECK_NEAR(hx_sweep_margin(&env, &m), 1.5, 1e-12);
  m.pos_max = 0.5;
  CHECK_NEAR(hx_sweep_margin(&env, &m), 0.5, 1e-12);
  env.max_sat = 0;
  CHECK(isinf(hx_sweep_margin(&env, &m)));
  m.sat_time = 0;
  CHECK_NEAR(hx_sweep_margin(&env, &m), 0.5, 1e-12);
}

int main(void)
{
  test_parse();
  test_grid();
  test_random();
  test_rows();
  test_margin();
  return hx_check_done();
}
