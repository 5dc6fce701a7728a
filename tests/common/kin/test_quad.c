/* test_quad: the point-mass reference of hx_quad against exact values.
 *
 * - the Gauss-Legendre rule: weights sum to 2, degree 2n-1 integrated exactly;
 * - each solid alone against its closed-form inertia (hx_shape_inertia);
 * - a paper-like arm (turned bodies of every kind) at the paper's Table 4 poses
 *   against hx_arm_massprops, and convergence as n grows.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_arm.h"
#include "hx_check.h"
#include "hx_math.h"
#include "hx_quad.h"

/* largest |a_i - b_i| / max |b| over nine entries */
static double mat_relerr(const double a[9], const double b[9])
{
  double d = 0.0, s = 0.0;
  for (int i = 0; i < 9; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  return d / s;
}

/* the rule's weights sum to 2 and it integrates x^k exactly for k <= 2n-1 */
static void test_rule(void)
{
  for (int n = 1; n <= HX_QUAD_MAX_N; n++) {
    double x[HX_QUAD_MAX_N], w[HX_QUAD_MAX_N];
    hx_quad_gauss_legendre(n, x, w);
    for (int k = 0; k <= 2 * n - 1; k++) {
      double sum = 0.0;
      for (int i = 0; i < n; i++)
        sum += w[i] * pow(x[i], k);
      CHECK_NEAR(sum, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-13);
    }
    for (int i = 1; i < n; i++)
      CHECK(x[i] > x[i - 1]);
  }
}

/* set one body of an arm, its axes turned by angle a about axis (1, 2, 3) */
static void set_body(hx_body_cfg *b, int frame, double mass, double px, double py, double pz,
                     hx_shape_kind shape, double s0, double s1, double a)
{
  double u[3] = {1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0)};
  memset(b, 0, sizeof *b);
  b->frame = frame;
  b->mass = mass;
  b->pos[0] = px; b->pos[1] = py; b->pos[2] = pz;
  b->shape = shape;
  b->size[0] = s0; b->size[1] = s1;
  hx_m3_axis_angle(b->rot, u, a);
}

/* a three-joint arm like the paper's on a box airframe, with a body of every kind */
static void arm_make(hx_arm_cfg *c)
{
  memset(c, 0, sizeof *c);
  c->airframe_mass = 25.0;
  double air[3] = {3.5, 2.0, 1.0};
  hx_shape_inertia(c->airframe_inertia, HX_SHAPE_BOX, air, 25.0);
  double ax[3][3] = {{0, 0, 1}, {0, 1, 0}, {0, 1, 0}}, org[3][3] = {{-0.04, 0, 0.05}, {0, 0, 0.1}, {0.8, 0, 0}};
  c->n_joints = 3;
  for (int j = 0; j < 3; j++) {
    memcpy(c->joint[j].axis, ax[j], sizeof ax[j]);
    memcpy(c->joint[j].origin, org[j], sizeof org[j]);
    c->joint[j].q_min = -2 * HX_PI;
    c->joint[j].q_max = 2 * HX_PI;
  }
  c->n_bodies = 5;
  set_body(&c->body[0], 1, 0.253, 0, 0, 0.1, HX_SHAPE_SPHERE, 0.06, 0, 0.3);
  set_body(&c->body[1], 2, 1.03, 0.4, 0, 0, HX_SHAPE_BOX, 0.8, 0.04, 0.7);
  c->body[1].size[2] = 0.03;
  set_body(&c->body[2], 3, 0.78, 0.33, 0, 0, HX_SHAPE_CYLINDER, 0.02, 0.65, -0.4);
  set_body(&c->body[3], 3, 7.0, 0.65, 0, 0, HX_SHAPE_POINT, 0, 0, 0);
  set_body(&c->body[4], 3, 0.3, 0.6, 0.02, 0, HX_SHAPE_INERTIA, 0, 0, 1.1);
  c->body[4].inertia[0] = 4e-4;
  c->body[4].inertia[4] = 6e-4;
  c->body[4].inertia[8] = 7e-4;
  hx_arm_derive(c);
}

/* each solid alone, at the origin and unturned: point masses against the closed forms */
static void test_solids(void)
{
  hx_arm_cfg c;
  arm_make(&c);
  for (int b = 0; b < 3; b++) {
    hx_arm_cfg one;
    memset(&one, 0, sizeof one);
    one.n_bodies = 1;
    one.body[0] = c.body[b];
    one.body[0].frame = 0;
    memset(one.body[0].pos, 0, sizeof one.body[0].pos);
    double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, want[9];
    memcpy(one.body[0].rot, eye, sizeof eye);
    hx_shape_inertia(want, one.body[0].shape, one.body[0].size, one.body[0].mass);
    hx_quad_props qp;
    CHECK(hx_quad_massprops(&one, NULL, HX_QUAD_DEFAULT_N, &qp) == 0);
    CHECK_REL(qp.mass, one.body[0].mass, 1e-12, 1.0);
    double e = mat_relerr(qp.J_c, want);
    printf("solid %d: point-mass inertia vs closed form, relative %.2e\n", b, e);
    CHECK(e < 1e-8);
  }
}

/* the composite at the Table 4 poses against hx_arm, and convergence in n */
static void test_composite(void)
{
  hx_arm_cfg c;
  arm_make(&c);
  const double pose[3][3] = {{0, -5, -31}, {72, -158, 46.5}, {216, -107, -62}};
  for (int p = 0; p < 3; p++) {
    double q[3];
    for (int j = 0; j < 3; j++)
      q[j] = hx_deg2rad(pose[p][j]);
    hx_massprops mp;
    hx_arm_massprops(&c, q, NULL, NULL, &mp);
    hx_quad_props q1, q4;
    CHECK(hx_quad_massprops(&c, q, 1, &q1) == 0);
    CHECK(hx_quad_massprops(&c, q, HX_QUAD_DEFAULT_N, &q4) == 0);
    double e1 = mat_relerr(q1.J_c, mp.J_c), e4 = mat_relerr(q4.J_c, mp.J_c);
    double eo = mat_relerr(q4.J_o, mp.J_o);
    printf("pose %d: J_c n=1 %.2e, n=%d %.2e; J_o %.2e; %ld points\n", p, e1, HX_QUAD_DEFAULT_N, e4,
           eo, q4.points);
    CHECK_REL(q4.mass, mp.mass, 1e-12, 1.0);
    for (int i = 0; i < 3; i++)
      CHECK_NEAR(q4.c[i], mp.c[i], 1e-12);
    CHECK(e4 < 1e-10);
    CHECK(eo < 1e-10);
    CHECK(e4 <= e1);
  }
  hx_quad_props qp;
  CHECK(hx_quad_massprops(&c, NULL, 0, &qp) == -1);
  CHECK(hx_quad_massprops(&c, NULL, HX_QUAD_MAX_N + 1, &qp) == -1);
}

int main(void)
{
  test_rule();
  test_solids();
  test_composite();
  return hx_check_done();
}
