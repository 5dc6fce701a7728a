/* test_rotor: coefficients, geometry from data, the paper's mixer table and
 * the signs of the rotor moments (docs/model.md §2). */
#include <math.h>
#include <string.h>

#include "hx_check.h"
#include "hx_testcfg.h"
#include "hx_math.h"
#include "hx_rotor.h"

/* T = rho C_T A R^2 w^2, Q = rho C_Q A R^3 w^2 with Table 7 numbers */
static void test_coefficients(void)
{
  hx_rotor_cfg rc;
  hx_test_hexa_rotors(&rc, 1000);
  CHECK_REL(hx_rotor_kt(&rc), 1.293 * 0.01458 * 0.071 * 0.0225, 1e-15, 0);
  CHECK_REL(hx_rotor_kq(&rc), 1.293 * 1.037e-3 * 0.071 * 0.003375, 1e-15, 0);
}

/* hubs from the angle data: rotor 1 forward, rotor 2 aft, rotor 5 front right (60 deg) */
static void test_positions(void)
{
  hx_rotor_cfg rc;
  double p[3];
  hx_test_hexa_rotors(&rc, 1000);
  hx_rotor_pos(&rc, 0, p);
  CHECK_NEAR(p[0], 0.5, 1e-15);
  CHECK_NEAR(p[1], 0.0, 1e-15);
  CHECK_NEAR(p[2], -0.05, 1e-15);
  hx_rotor_pos(&rc, 1, p);
  CHECK_NEAR(p[0], -0.5, 1e-15);
  CHECK_NEAR(p[1], 0.0, 1e-15);
  hx_rotor_pos(&rc, 4, p);
  CHECK_NEAR(p[0], 0.25, 1e-15);
  CHECK_NEAR(p[1], 0.5 * sqrt(3) / 2, 1e-15);
  for (int i = 0; i < 6; i++) {
    hx_rotor_pos(&rc, i, p);
    CHECK_NEAR(hypot(p[0], p[1]), 0.5, 1e-15);
  }
}

/* the mixer reproduces the paper's printed table (0.866 = sin 60 deg, to 1e-3) */
static void test_mixer_table(void)
{
  hx_rotor_cfg rc;
  hx_test_hexa_rotors(&rc, 1000);
  const double us[4][4] = {
    {400, 0, 0, 0}, {400, 10, 0, 0}, {400, 0, 10, 0}, {423.1, -7.5, 12.25, -3.3}};
  for (int k = 0; k < 4; k++) {
    const double *u = us[k];
    double w[6], uT = u[0], up = u[1], ur = u[2], uy = u[3];
    const double table[6] = {
      uT + up + uy,
      uT - up - uy,
      uT + 0.5 * up - 0.866 * ur - uy,
      uT - 0.5 * up + 0.866 * ur + uy,
      uT + 0.5 * up + 0.866 * ur - uy,
      uT - 0.5 * up - 0.866 * ur + uy,
    };
    hx_mix(&rc, u, w);
    for (int i = 0; i < 6; i++)
      CHECK_NEAR(w[i], table[i], 1e-3);
  }
}

/* moment about O of the hover speeds plus one virtual input */
static void moment_of(const hx_rotor_cfg *rc, const double u[4], double f[3], double m[3])
{
  double w[HX_MAX_ROTORS], o[3] = {0, 0, 0};
  hx_mix(rc, u, w);
  hx_rotor_wrench(rc, w, o, f, m);
}

/* docs/model.md §2: u_p > 0 nose up (+M_y), u_r > 0 rolls left (-M_x), u_y > 0 yaws right (+M_z);
 * each input moves its own axis only (the hexagon's symmetry cancels the rest exactly) */
static void test_moment_signs(void)
{
  hx_rotor_cfg rc;
  double f[3], m[3], f0[3], m0[3];
  hx_test_hexa_rotors(&rc, 1000);
  double kt = hx_rotor_kt(&rc);

  const double hover[4] = {450, 0, 0, 0};
  moment_of(&rc, hover, f0, m0);
  CHECK_REL(f0[2], -6 * kt * 450 * 450, 1e-14, 0);
  CHECK_NEAR(f0[0], 0, 0);
  CHECK_NEAR(f0[1], 0, 0);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(m0[k], 0, 1e-12);

  const double pitch[4] = {450, 10, 0, 0};
  moment_of(&rc, pitch, f, m);
  /* linear part: sum x_i 2 kt u_T cos(a_i) u_p = 2 kt u_T u_p l sum cos^2 = 6 kt u_T u_p l */
  CHECK_REL(m[1], 6 * kt * 450 * 10 * 0.5, 1e-12, 0);
  CHECK(m[1] > 0);
  CHECK_NEAR(m[0], 0, 1e-12);
  CHECK_NEAR(m[2], 0, 1e-12);

  const double roll[4] = {450, 0, 10, 0};
  moment_of(&rc, roll, f, m);
  CHECK_REL(m[0], -6 * kt * 450 * 10 * 0.5, 1e-12, 0);
  CHECK(m[0] < 0);
  CHECK_NEAR(m[1], 0, 1e-12);
  CHECK_NEAR(m[2], 0, 1e-12);

  const double yaw[4] = {450, 0, 0, 10};
  moment_of(&rc, yaw, f, m);
  /* sum s_i kq (u_T + s_i u_y)^2 = kq sum (2 u_T u_y) over 6 rotors (s_i^2 = 1, sum s_i = 0) */
  CHECK_REL(m[2], 12 * hx_rotor_kq(&rc) * 450 * 10, 1e-12, 0);
  CHECK(m[2] > 0);
  CHECK_NEAR(m[0], 0, 1e-12);
  CHECK_NEAR(m[1], 0, 1e-12);
  /* the thrust changes by 6 kt u_y^2 only (second order) */
  CHECK_REL(f[2], -6 * kt * (450.0 * 450 + 100), 1e-14, 0);
}

/* lever arms from the moving composite CG: M_c = M_O - c x F; a CG forward and right of O
 * puts the thrust behind and left of it: nose down (-M_y) and roll right (+M_x) */
static void test_moment_about_cg(void)
{
  hx_rotor_cfg rc;
  double w[6] = {450, 460, 470, 480, 490, 500};
  double o[3] = {0, 0, 0}, c[3] = {0.03, -0.02, 0.2}, fo[3], mo[3], fc[3], mc[3], cxf[3];
  hx_test_hexa_rotors(&rc, 1000);
  hx_rotor_wrench(&rc, w, o, fo, mo);
  hx_rotor_wrench(&rc, w, c, fc, mc);
  hx_v3_cross(cxf, c, fo);
  for (int k = 0; k < 3; k++) {
    CHECK_NEAR(fc[k], fo[k], 0);
    CHECK_NEAR(mc[k], mo[k] - cxf[k], 1e-12);
  }

  double even[6] = {450, 450, 450, 450, 450, 450}, cf[3] = {0.04, 0.03, 0.3};
  hx_rotor_wrench(&rc, even, cf, fc, mc);
  double thrust = -fc[2];
  CHECK_REL(mc[1], -0.04 * thrust, 1e-12, 0);
  CHECK_REL(mc[0], 0.03 * thrust, 1e-12, 0);
  CHECK(mc[1] < 0);
  CHECK(mc[0] > 0);
}

/* speeds are clamped into [omega_min, omega_max], and the count is returned */
static void test_clamp(void)
{
  hx_rotor_cfg rc;
  hx_test_hexa_rotors(&rc, 1000);
  rc.omega_min = 100;
  rc.omega_max = 800;
  double w[6] = {50, 100, 500, 800, 900, -3};
  CHECK(hx_rotor_clamp(&rc, w) == 3);
  CHECK_NEAR(w[0], 100, 0);
  CHECK_NEAR(w[1], 100, 0);
  CHECK_NEAR(w[2], 500, 0);
  CHECK_NEAR(w[3], 800, 0);
  CHECK_NEAR(w[4], 800, 0);
  CHECK_NEAR(w[5], 100, 0);
}

/* geometry is data: a "+" quadcopter from its own angles mixes and signs the same way */
static void test_other_geometry(void)
{
  hx_rotor_cfg rc;
  hx_test_hexa_rotors(&rc, 1000);
  rc.n = 4;
  const double deg[4] = {0, 90, 180, 270};
  const int spin[4] = {+1, -1, +1, -1};
  for (int i = 0; i < 4; i++) {
    rc.angle[i] = hx_deg2rad(deg[i]);
    rc.spin[i] = spin[i];
  }
  double u[4] = {400, 5, 6, 7}, w[4], f[3], m[3], o[3] = {0, 0, 0};
  hx_mix(&rc, u, w);
  CHECK_NEAR(w[0], 400 + 5 + 7, 1e-12);
  CHECK_NEAR(w[1], 400 + 6 - 7, 1e-12);
  CHECK_NEAR(w[2], 400 - 5 + 7, 1e-12);
  CHECK_NEAR(w[3], 400 - 6 - 7, 1e-12);
  hx_rotor_wrench(&rc, w, o, f, m);
  CHECK(m[0] < 0);
  CHECK(m[1] > 0);
  CHECK(m[2] > 0);
}

/* the wrench, the mixer and the hub positions of cfg, in one array (to compare bit for bit) */
static void rotor_outputs(const hx_rotor_cfg *rc, double out[6 + 2 * HX_MAX_ROTORS + 3 * HX_MAX_ROTORS])
{
  double w[6] = {450, 460, 470, 480, 490, 500}, c[3] = {0.011, -0.023, 0.07};
  double u[4] = {480, 3.5, -2.25, 1.125};
  memset(out, 0, sizeof(double) * (6 + 5 * HX_MAX_ROTORS));
  hx_rotor_wrench(rc, w, c, out, out + 3);
  hx_mix(rc, u, out + 6);
  for (int i = 0; i < rc->n; i++)
    hx_rotor_pos(rc, i, out + 6 + HX_MAX_ROTORS + 3 * i);
}

/* the prepared table of cos and sin gives the same bits as computing them, and a table left
 * stale by a later change of the angles is not read */
static void test_trig_table(void)
{
  enum { N = 6 + 5 * HX_MAX_ROTORS };
  hx_rotor_cfg rc, fresh;
  double plain[N], prepared[N], stale[N], changed[N];
  hx_test_hexa_rotors(&rc, 1000);
  /* a geometry whose angles are no multiples of anything */
  for (int i = 0; i < rc.n; i++)
    rc.angle[i] += 0.1234567 * (i + 1);
  rotor_outputs(&rc, plain);
  hx_rotor_prepare(&rc);
  CHECK(rc.trig_n == rc.n);
  rotor_outputs(&rc, prepared);
  CHECK(memcmp(plain, prepared, sizeof(plain)) == 0);

  /* change an angle after the table was made: the results follow the new angle */
  rc.angle[3] += 0.5;
  rotor_outputs(&rc, stale);
  fresh = rc;
  fresh.trig_n = 0;
  rotor_outputs(&fresh, changed);
  CHECK(memcmp(stale, changed, sizeof(stale)) == 0);
  CHECK(memcmp(stale, prepared, sizeof(stale)) != 0);
  /* and a table poisoned by hand is read only while it is current */
  hx_rotor_prepare(&rc);
  rc.trig[0][0] = 123;
  rotor_outputs(&rc, stale);
  CHECK(stale[6] != changed[6]);
  rc.angle[0] += 1e-12;
  rotor_outputs(&rc, stale);
  fresh = rc;
  fresh.trig_n = 0;
  rotor_outputs(&fresh, changed);
  CHECK(memcmp(stale, changed, sizeof(stale)) == 0);
}

int main(void)
{
  test_coefficients();
  test_positions();
  test_mixer_table();
  test_moment_signs();
  test_moment_about_cg();
  test_clamp();
  test_other_geometry();
  test_trig_table();
  return hx_check_done();
}
