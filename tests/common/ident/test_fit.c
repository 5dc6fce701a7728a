/* test_fit: the mass-property sweep and the Levenberg-Marquardt fit.
 *
 * - The solver recovers the parameters of a smooth exponential model exactly, and
 *   stops at a bound that cuts the minimum off.
 * - The sweep of a one-joint arm carrying a point mass gives the extremes a hand
 *   calculation gives (the CG circles the joint axis), with the inertia about the composite
 *   CG and about O.
 * - Geometry recovery: synthetic tables made by the sweep itself at known dimensions of
 *   an aerial manipulator (airframe box, link lengths, mount offsets) are fitted from a
 *   start 10-30 % off, and the fit must give the known dimensions back to 1e-6 m.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_arm.h"
#include "hx_check.h"
#include "hx_fit.h"
#include "hx_math.h"

#define N_DATA 20
#define N_GEOM 7     /* box x, y, z, link 1, link 2, mount x, mount z */
#define GRID 9       /* sweep points per joint in the recovery test */

/* data of the exponential model */
typedef struct {
  double t[N_DATA], y[N_DATA];
} exp_data;

/* residuals of y = a exp(b t) + c */
static int exp_residuals(void *ctx, const double *p, double *r)
{
  const exp_data *d = ctx;
  for (int i = 0; i < N_DATA; i++)
    r[i] = p[0] * exp(p[1] * d->t[i]) + p[2] - d->y[i];
  return 0;
}

/* the solver on a smooth problem, free and bounded */
static void test_lm_exponential(void)
{
  exp_data d;
  for (int i = 0; i < N_DATA; i++) {
    d.t[i] = 0.1 * i;
    d.y[i] = 2.5 * exp(-1.3 * d.t[i]) + 0.7;
  }
  hx_fit_lm_cfg cfg;
  hx_fit_lm_defaults(&cfg, 3, N_DATA);
  double p[3] = {1.0, -0.2, 0.0};
  hx_fit_lm_result res;
  CHECK(hx_fit_lm_solve(&cfg, exp_residuals, NULL, &d, p, &res) == 0);
  CHECK(res.converged);
  CHECK_NEAR(p[0], 2.5, 1e-7);
  CHECK_NEAR(p[1], -1.3, 1e-7);
  CHECK_NEAR(p[2], 0.7, 1e-7);
  CHECK(res.cost < 1e-16);
  double q[3] = {1.0, -0.2, 0.0};
  cfg.hi[2] = 0.5;
  CHECK(hx_fit_lm_solve(&cfg, exp_residuals, NULL, &d, q, &res) == 0);
  CHECK_NEAR(q[2], 0.5, 1e-12);
  CHECK(res.cost > 1e-6);
  cfg.hi[2] = cfg.lo[2];
  CHECK(hx_fit_lm_solve(&cfg, exp_residuals, NULL, &d, q, &res) == -1);
}

/* a 10 kg point on a 0.5 m arm turning about z_B through O, on a 30 kg airframe */
static void test_sweep_point_mass(void)
{
  hx_arm_cfg arm;
  memset(&arm, 0, sizeof arm);
  arm.airframe_mass = 30.0;
  const double size[3] = {1.0, 2.0, 3.0};
  hx_shape_inertia(arm.airframe_inertia, HX_SHAPE_BOX, size, 30.0);
  arm.n_joints = 1;
  arm.joint[0].axis[2] = 1.0;
  arm.joint[0].q_min = 0.0;
  arm.joint[0].q_max = 2.0 * HX_PI;
  arm.n_bodies = 1;
  arm.body[0].frame = 1;
  arm.body[0].mass = 10.0;
  arm.body[0].pos[0] = 0.5;
  hx_m3_eye(arm.body[0].rot);
  arm.body[0].shape = HX_SHAPE_POINT;
  hx_fit_extremes ex;
  hx_fit_sweep(&arm, 5, HX_FIT_ABOUT_CG, &ex);
  CHECK(ex.poses == 5);
  double c = 10.0 * 0.5 / 40.0, mr2 = 10.0 * 30.0 / 40.0 * 0.25;
  CHECK_NEAR(ex.max[0], c, 1e-12);
  CHECK_NEAR(ex.min[0], -c, 1e-12);
  CHECK_NEAR(ex.max[1], c, 1e-12);
  CHECK_NEAR(ex.min[1], -c, 1e-12);
  CHECK_NEAR(ex.max[5], 30.0 * (1.0 + 4.0) / 12.0 + mr2, 1e-12);
  CHECK_NEAR(ex.min[5], ex.max[5], 1e-12);
  CHECK_NEAR(ex.min[3], 30.0 * (4.0 + 9.0) / 12.0, 1e-12);
  CHECK_NEAR(ex.max[3], 30.0 * (4.0 + 9.0) / 12.0 + mr2, 1e-12);
  CHECK_NEAR(ex.q_max[0][0], 0.0, 1e-12);
  CHECK_NEAR(ex.q_min[0][0], HX_PI, 1e-12);
  hx_fit_sweep(&arm, 5, HX_FIT_ABOUT_O, &ex);
  CHECK_NEAR(ex.max[5], 30.0 * (1.0 + 4.0) / 12.0 + 10.0 * 0.25, 1e-12);
  CHECK_NEAR(ex.min[3], 30.0 * (4.0 + 9.0) / 12.0, 1e-12);
  CHECK_NEAR(ex.max[3], 30.0 * (4.0 + 9.0) / 12.0 + 10.0 * 0.25, 1e-12);
  CHECK(hx_fit_figure_index("Jxz") == 7);
  CHECK_STR(hx_fit_figure_name(1), "Y_B");
  CHECK(hx_fit_figure_index("J_xz") == -1);
}

/* the aerial manipulator's arm with dimensions p: box edges, link lengths, mount x and z */
static void make_vehicle(const double *p, hx_arm_cfg *arm)
{
  memset(arm, 0, sizeof *arm);
  arm->airframe_mass = 25.0;
  hx_shape_inertia(arm->airframe_inertia, HX_SHAPE_BOX, p, 25.0);
  const double lim[3][2] = {{0, 360}, {-175, -5}, {-155, 155}};
  const double axis[3][3] = {{0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
  const double origin[3][3] = {{p[5], 0, p[6]}, {0, 0, 0.1}, {p[3], 0, 0}};
  arm->n_joints = 3;
  for (int j = 0; j < 3; j++) {
    memcpy(arm->joint[j].axis, axis[j], sizeof axis[j]);
    memcpy(arm->joint[j].origin, origin[j], sizeof origin[j]);
    arm->joint[j].q_min = hx_deg2rad(lim[j][0]);
    arm->joint[j].q_max = hx_deg2rad(lim[j][1]);
  }
  const int frame[4] = {1, 2, 3, 3};
  const double mass[4] = {0.253, 1.03, 0.78, 7.0};
  const double pos[4][3] = {{0, 0, 0.1}, {0.5 * p[3], 0, 0}, {0.5 * p[4], 0, 0}, {p[4], 0, 0}};
  const hx_shape_kind shape[4] = {HX_SHAPE_SPHERE, HX_SHAPE_CYLINDER, HX_SHAPE_CYLINDER, HX_SHAPE_SPHERE};
  const double size[4][3] = {{0.06, 0, 0}, {0.03, p[3], 0}, {0.025, p[4], 0}, {0.1, 0, 0}};
  arm->n_bodies = 4;
  for (int k = 0; k < 4; k++) {
    hx_body_cfg *b = &arm->body[k];
    b->frame = frame[k];
    b->mass = mass[k];
    memcpy(b->pos, pos[k], sizeof pos[k]);
    hx_m3_from_euler(b->rot, 0.0, (k == 1 || k == 2) ? 0.5 * HX_PI : 0.0, 0.0);
    b->shape = shape[k];
    memcpy(b->size, size[k], sizeof size[k]);
  }
  hx_arm_derive(arm);
}

/* residuals of the vehicle at p against the tables in ctx */
static int geom_residuals(void *ctx, const double *p, double *r)
{
  hx_arm_cfg arm;
  hx_fit_extremes ex;
  make_vehicle(p, &arm);
  hx_fit_sweep(&arm, GRID, HX_FIT_ABOUT_CG, &ex);
  hx_fit_table_residuals(ctx, &ex, r);
  return 0;
}

/* tables made by our own sweep at known dimensions are fitted back to those dimensions */
static void test_recover_geometry(void)
{
  const double truth[N_GEOM] = {2.8, 1.6, 0.7, 0.95, 0.7, -0.12, 0.05};
  const double start[N_GEOM] = {3.5, 2.0, 1.0, 0.8, 0.65, 0.0, 0.1};
  hx_arm_cfg arm;
  hx_fit_extremes ex;
  hx_fit_tables t;
  make_vehicle(truth, &arm);
  hx_fit_sweep(&arm, GRID, HX_FIT_ABOUT_CG, &ex);
  for (int i = 0; i < HX_FIT_NFIG; i++) {
    t.min[i] = ex.min[i];
    t.max[i] = ex.max[i];
    t.weight[i] = 1.0;
    t.scale[i] = ex.max[i] - ex.min[i] > 1e-9 ? ex.max[i] - ex.min[i] : 1.0;
  }
  hx_fit_lm_cfg cfg;
  hx_fit_lm_defaults(&cfg, N_GEOM, HX_FIT_NRES);
  for (int j = 0; j < N_GEOM; j++) {
    cfg.lo[j] = j < 5 ? 0.05 : -1.0;
    cfg.hi[j] = 5.0;
  }
  double p[N_GEOM];
  memcpy(p, start, sizeof p);
  hx_fit_lm_result res;
  CHECK(hx_fit_lm_solve(&cfg, geom_residuals, NULL, &t, p, &res) == 0);
  printf("  recovery: %d iterations, %d sweeps, cost %.3g\n", res.iterations, res.evaluations, res.cost);
  for (int j = 0; j < N_GEOM; j++)
    CHECK_NEAR(p[j], truth[j], 1e-6);
}

int main(void)
{
  test_lm_exponential();
  test_sweep_point_mass();
  test_recover_geometry();
  return hx_check_done();
}
