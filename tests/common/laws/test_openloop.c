/* test_openloop: scripted rotor speeds, virtual inputs and wrenches over time.
 *
 * Tables held and interpolated (values at, between and outside the rows),
 * trajectories per channel with a base, mixing and allocation against the
 * rotor model, clamping, table parsing and its messages, non-finite values.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_openloop.h"
#include "hx_testcfg.h"

/* the shared test hexacopter, larger (the manipulator's size), with generous limits */
static void hexa(hx_rotor_cfg *rc)
{
  hx_test_hexa_rotors(rc, 350);
  rc->arm_length = 1.2;
  rc->z = -0.5;
  rc->disc_area = 0.502655;
  rc->radius = 0.4;
}

/* a rotor-speed table, held and then interpolated */
static void test_table(void)
{
  hx_rotor_cfg rc;
  hx_openloop_cfg ol;
  hx_openloop_out out;
  char err[256];
  hexa(&rc);
  hx_openloop_init(&ol, &rc, HX_OL_ROTOR);
  CHECK(ol.n_ch == 6);
  const char *text =
    "# t, six rotor speeds (rad/s)\n"
    "0.0, 100, 100, 100, 100, 100, 100\n"
    "\n"
    "1.0  200 210 220 230 240 250   # a step\n"
    "2.0, 400, 0, 0, 0, 0, 0\n";
  CHECK(hx_openloop_parse_table(&ol, text, strlen(text), "t.csv", err, sizeof(err)) == 0);
  CHECK(ol.n_rows == 3 && ol.source == HX_OL_TABLE);

  /* held: the earlier row until the next one's time, the first before, the last after */
  hx_openloop_eval(&ol, -1.0, &out);
  CHECK_NEAR(out.omega[0], 100, 0);
  hx_openloop_eval(&ol, 0.999, &out);
  CHECK_NEAR(out.omega[3], 100, 0);
  hx_openloop_eval(&ol, 1.0, &out);
  CHECK_NEAR(out.omega[3], 230, 0);
  CHECK(out.clamped == 0);
  int clamped = hx_openloop_eval(&ol, 5.0, &out);
  CHECK_NEAR(out.omega[0], 350, 0);  // 400 clamped to omega_max
  CHECK(clamped == 1 && out.clamped == 1);

  /* interpolated */
  ol.interp = HX_OL_LINEAR;
  hx_openloop_eval(&ol, 0.25, &out);
  CHECK_NEAR(out.omega[5], 100 + 0.25 * 150, 1e-12);
  hx_openloop_eval(&ol, 1.5, &out);
  CHECK_NEAR(out.omega[1], 105, 1e-12);
  hx_openloop_eval(&ol, 3.0, &out);
  CHECK_NEAR(out.omega[1], 0, 0);

  /* base added to every value */
  ol.base[2] = 10;
  hx_openloop_eval(&ol, 0.0, &out);
  CHECK_NEAR(out.values[2], 110, 0);
  CHECK_NEAR(out.omega[2], 110, 0);
}

/* table messages name the file and the line */
static void test_table_errors(void)
{
  hx_rotor_cfg rc;
  hx_openloop_cfg ol;
  char err[256];
  hexa(&rc);
  hx_openloop_init(&ol, &rc, HX_OL_VIRTUAL);
  static const struct {
    const char *text, *msg;
  } bad[] = {
    {"0 1 2 3 4\n1 1 2 3\n", "b.csv:2: expected t and 4 values (got 4 numbers)"},
    {"0 1 2 3 4\n0 1 2 3 4\n", "b.csv:2: time 0 not after the previous row's 0"},
    {"0 1 2 x 4\n", "b.csv:1: not a row of numbers"},
    {"# nothing\n", "b.csv:1: no rows"},
    {"0 1 2 3 nan\n", "b.csv:1: not a row of numbers"},
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    CHECK(hx_openloop_parse_table(&ol, bad[i].text, strlen(bad[i].text), "b.csv", err, sizeof(err)) == -1);
    CHECK_STR(err, bad[i].msg);
  }
}

/* virtual inputs through the mixer: a pitch doublet from a steps trajectory over the hover trim */
static void test_virtual(void)
{
  hx_rotor_cfg rc;
  hx_openloop_cfg ol;
  hx_openloop_out out;
  double w[HX_MAX_ROTORS];
  hexa(&rc);
  hx_openloop_init(&ol, &rc, HX_OL_VIRTUAL);
  ol.base[0] = 191.6;
  hx_traj *tr = &ol.traj[1];
  tr->kind = HX_TRAJ_STEPS;
  tr->t0 = 1.0;
  tr->n = 3;
  tr->t[0] = 0;
  tr->v[0] = 5;
  tr->t[1] = 0.5;
  tr->v[1] = -5;
  tr->t[2] = 1.0;
  tr->v[2] = 0;
  double u_in[4] = {191.6, 5, 0, 0};
  hx_openloop_eval(&ol, 1.2, &out);
  hx_mix(&rc, u_in, w);
  for (int i = 0; i < rc.n; i++)
    CHECK_NEAR(out.omega[i], w[i], 1e-12);
  for (int j = 0; j < 4; j++)
    CHECK_NEAR(out.u[j], u_in[j], 1e-9);  // the mixer's inputs are recovered from its speeds
  hx_openloop_eval(&ol, 1.7, &out);
  CHECK_NEAR(out.values[1], -5, 0);
  hx_openloop_eval(&ol, 0.5, &out);
  CHECK_NEAR(out.values[1], 5, 0);  // before t0: the value at t0
  hx_openloop_eval(&ol, 9.0, &out);
  CHECK_NEAR(out.values[1], 0, 0);
  CHECK_NEAR(out.omega[0], 191.6, 1e-12);
}

/* a wrench script: the allocation's speeds give that wrench through the rotor model */
static void test_wrench(void)
{
  hx_rotor_cfg rc;
  hx_openloop_cfg ol;
  hx_openloop_out out;
  double f[3], m[3], o[3] = {0, 0, 0};
  hexa(&rc);
  hx_openloop_init(&ol, &rc, HX_OL_WRENCH);
  ol.base[0] = 334;
  ol.traj[2].kind = HX_TRAJ_SINE;
  ol.traj[2].amplitude = 20;
  ol.traj[2].freq = 0.5;
  for (double t = 0; t < 2; t += 0.3) {
    hx_openloop_eval(&ol, t, &out);
    hx_rotor_wrench(&rc, out.omega, o, f, m);
    CHECK_REL(-f[2], 334, 1e-9, 1);
    CHECK_NEAR(m[0], 0, 1e-9);
    CHECK_NEAR(m[1], 20 * sin(2 * HX_PI * 0.5 * t), 1e-9);
    CHECK_NEAR(m[2], 0, 1e-9);
  }
  /* beyond the rotors: flagged, clamped, finite */
  ol.base[3] = 1e4;
  hx_openloop_eval(&ol, 0.0, &out);
  CHECK(out.sat_pos[HX_AX_MZ]);
}

/* non-finite values and times give finite, limited speeds */
static void test_nonfinite(void)
{
  hx_rotor_cfg rc;
  hx_openloop_cfg ol;
  hx_openloop_out out;
  hexa(&rc);
  for (int kind = HX_OL_ROTOR; kind <= HX_OL_WRENCH; kind++) {
    hx_openloop_init(&ol, &rc, (hx_ol_kind)kind);
    ol.base[0] = NAN;
    ol.base[1] = INFINITY;
    hx_openloop_eval(&ol, NAN, &out);
    for (int i = 0; i < rc.n; i++)
      CHECK(isfinite(out.omega[i]) && out.omega[i] >= rc.omega_min && out.omega[i] <= rc.omega_max);
    for (int j = 0; j < 4; j++)
      CHECK(isfinite(out.u[j]));
  }
  CHECK_STR(hx_openloop_kind_name(HX_OL_WRENCH), "wrench");
}

int main(void)
{
  test_table();
  test_table_errors();
  test_virtual();
  test_wrench();
  test_nonfinite();
  return hx_check_done();
}
