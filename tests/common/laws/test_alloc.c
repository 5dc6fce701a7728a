/* test_alloc: control allocation (hx_alloc).
 *
 * Runs with the project root as working directory (tests/meson.build).
 * The wanted wrench is reproduced by hx_rotor_wrench of the output speeds,
 * about O and about an offset point; the inverse is a right inverse of the
 * effectiveness; a wrench beyond the rotors is given up in priority order
 * (yaw, then roll/pitch after a collective shift) with the saturation flags
 * on the right axes and sides; non-finite entries count as zero.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_alloc.h"
#include "hx_check.h"
#include "hx_rotor.h"
#include "hx_scenario.h"

#define ERRLEN 1024
#define SCEN_BASE "scenarios/manipulator.yaml"

/* load a scenario, reporting a failure */
static int load(const char *path, hx_scenario *sc)
{
  char err[ERRLEN];
  int rc = hx_scenario_load(path, NULL, 0, sc, err, sizeof(err));
  if (rc != 0)
    fprintf(stderr, "%s\n", err);
  return rc;
}

/* the wrench hx_rotor_wrench computes from speeds omega about point p, as (T, M) */
static void rotor_wrench(const hx_rotor_cfg *rc, const double *omega, const double p[3], double w[4])
{
  double f[3], m[3];
  hx_rotor_wrench(rc, omega, p, f, m);
  w[0] = -f[2];
  w[1] = m[0];
  w[2] = m[1];
  w[3] = m[2];
}

/* allocate w about p and check that the rotor model reproduces it, unsaturated */
static void alloc_case(const hx_rotor_cfg *rc, const double p[3], const double w[4])
{
  hx_alloc al;
  hx_alloc_result res;
  double got[4];
  CHECK(hx_alloc_build(&al, rc, p) == 0);
  hx_alloc_solve(&al, w, &res);
  rotor_wrench(rc, res.omega, p, got);
  for (int j = 0; j < 4; j++) {
    CHECK_REL(got[j], w[j], 1e-9, 1.0);
    CHECK(!res.sat_pos[j] && !res.sat_neg[j]);
  }
  CHECK(res.clamped == 0 && res.scale_rp == 1 && res.scale_yaw == 1 && res.shift == 0);
}

/* E P = I: the inverse is a right inverse of the effectiveness */
static void check_right_inverse(const hx_alloc *al)
{
  for (int r = 0; r < 4; r++)
    for (int c = 0; c < 4; c++) {
      double s = 0;
      for (int i = 0; i < al->n; i++)
        s += al->eff[r][i] * al->pinv[i][c];
      CHECK_NEAR(s, r == c ? 1.0 : 0.0, 1e-12);
    }
}

/* the wanted wrench is reproduced about O and about an offset CG */
static void test_alloc_reproduces(void)
{
  hx_scenario sc;
  if (load(SCEN_BASE, &sc) != 0) {
    CHECK(0);
    return;
  }
  const hx_rotor_cfg *rc = &sc.plant.rotor;
  double o[3] = {0, 0, 0}, c[3] = {0.25, -0.15, 0.3};
  double w1[4] = {334.0, 40.0, -60.0, 2.0}, w2[4] = {400.0, -80.0, 25.0, -1.5};
  alloc_case(rc, o, w1);
  alloc_case(rc, o, w2);
  alloc_case(rc, c, w1);
  alloc_case(rc, c, w2);

  hx_alloc al;
  CHECK(hx_alloc_build(&al, rc, c) == 0);
  check_right_inverse(&al);
  /* about c, the collective alone gives no moment about c, but one about O */
  hx_alloc_result res;
  double got_c[4], got_o[4];
  hx_alloc_solve(&al, (const double[4]){334.0, 0, 0, 0}, &res);
  rotor_wrench(rc, res.omega, c, got_c);
  rotor_wrench(rc, res.omega, o, got_o);
  CHECK_NEAR(got_c[1], 0, 1e-9);
  CHECK_NEAR(got_c[2], 0, 1e-9);
  CHECK_NEAR(got_o[1], -c[1] * 334.0, 1e-9);  // M_O = c x (0, 0, -T) = (-c_y T, c_x T, 0)
  CHECK_NEAR(got_o[2], c[0] * 334.0, 1e-9);

  /* the virtual inputs of the mixer give back the same speeds */
  double u[4], om[HX_MAX_ROTORS];
  hx_alloc_virtual(rc, res.omega, u);
  hx_mix(rc, u, om);
  double worst = 0;
  for (int i = 0; i < rc->n; i++)
    worst = fmax(worst, fabs(om[i] - res.omega[i]));
  printf("alloc: mixer least-squares residual %.3g rad/s (speeds are not in the mixer's range "
         "when the CG is off O)\n", worst);

  /* a geometry that cannot make every axis is refused */
  hx_rotor_cfg bad = *rc;
  for (int i = 0; i < bad.n; i++)
    bad.spin[i] = 1;
  CHECK(hx_alloc_build(&al, &bad, o) == -1);
}

/* a wrench beyond the rotors: yaw goes first, then roll/pitch with a collective shift */
static void test_alloc_priorities(void)
{
  hx_scenario sc;
  if (load(SCEN_BASE, &sc) != 0) {
    CHECK(0);
    return;
  }
  const hx_rotor_cfg *rc = &sc.plant.rotor;
  hx_alloc al;
  hx_alloc_result res;
  double got[4];
  CHECK(hx_alloc_build(&al, rc, NULL) == 0);

  /* yaw far beyond the drag torques: roll, pitch and thrust kept exactly, yaw short in + */
  double wy[4] = {334.0, 30.0, -20.0, 500.0};
  hx_alloc_solve(&al, wy, &res);
  rotor_wrench(rc, res.omega, al.point, got);
  CHECK_REL(got[0], wy[0], 1e-9, 1.0);
  CHECK_REL(got[1], wy[1], 1e-9, 1.0);
  CHECK_REL(got[2], wy[2], 1e-9, 1.0);
  CHECK(got[3] > 0 && got[3] < wy[3]);
  CHECK(res.sat_pos[HX_AX_MZ] && !res.sat_neg[HX_AX_MZ]);
  CHECK(!res.sat_pos[HX_AX_MX] && !res.sat_pos[HX_AX_MY] && !res.sat_neg[HX_AX_MX]);
  CHECK(res.scale_yaw > 0 && res.scale_yaw < 1 && res.scale_rp == 1);

  /* a roll moment that fits only with more collective: thrust raised, roll kept, thrust short in - */
  double max_roll = hx_alloc_max_moment(&al, 100.0, HX_AX_MX, +1);
  double wr[4] = {100.0, 1.5 * max_roll, 0, 0};
  hx_alloc_solve(&al, wr, &res);
  rotor_wrench(rc, res.omega, al.point, got);
  CHECK(res.shift > 0);
  CHECK_REL(got[1], wr[1], 1e-9, 1.0);
  CHECK(got[0] > wr[0]);
  CHECK(res.sat_neg[HX_AX_THRUST] && !res.sat_pos[HX_AX_THRUST]);

  /* a pitch moment beyond everything: scaled down, short in -, thrusts within the limits */
  double wp[4] = {334.0, 0, -1e5, 0};
  hx_alloc_solve(&al, wp, &res);
  rotor_wrench(rc, res.omega, al.point, got);
  CHECK(res.scale_rp > 0 && res.scale_rp < 1);
  CHECK(res.sat_neg[HX_AX_MY] && !res.sat_pos[HX_AX_MY]);
  CHECK(got[2] < 0 && got[2] > wp[2]);
  for (int i = 0; i < rc->n; i++)
    CHECK(res.omega[i] >= rc->omega_min && res.omega[i] <= rc->omega_max);

  /* non-finite wrench entries count as zero */
  double wn[4] = {334.0, NAN, INFINITY, 0};
  hx_alloc_solve(&al, wn, &res);
  rotor_wrench(rc, res.omega, al.point, got);
  CHECK_REL(got[0], 334.0, 1e-9, 1.0);
  CHECK_NEAR(got[1], 0, 1e-9);
}

int main(void)
{
  test_alloc_reproduces();
  test_alloc_priorities();
  return hx_check_done();
}
