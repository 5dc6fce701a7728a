/* hx_quad: numerical (point-mass) mass properties of the vehicle; see hx_quad.h. */
#include "hx_quad.h"

#include <math.h>
#include <string.h>

#define QUAD_PI 3.14159265358979323846
#define CELLS 6                          /* cells per coordinate (angles: up to 2 x CELLS) */
#define MAX_NODES (2 * CELLS * HX_QUAD_MAX_N)

/* sums over point masses about a chosen origin: mass, first moment, second moment sum m x x^T */
typedef struct {
  double origin[3];  /* m, in B */
  double mass;       /* kg */
  double mx[3];      /* kg m */
  double S[9];       /* kg m^2 */
  long points;       /* points added */
} quad_acc;

/* where a body's local points go: x_B = R x + p */
typedef struct {
  double R[9];  /* body axes in B */
  double p[3];  /* m, body CG in B */
} quad_pose;

/* a composite rule on one coordinate */
typedef struct {
  int n;                /* nodes */
  double x[MAX_NODES];  /* nodes */
  double w[MAX_NODES];  /* weights */
} quad_rule;

/* c = a b, 3x3 row-major */
static void mat_mul(double c[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

/* y = a x */
static void mat_vec(double y[3], const double a[9], const double x[3])
{
  for (int i = 0; i < 3; i++)
    y[i] = a[3 * i] * x[0] + a[3 * i + 1] * x[1] + a[3 * i + 2] * x[2];
}

/* rotation by angle a about axis u (normalised here), Rodrigues' formula */
static void axis_angle(double r[9], const double u_in[3], double a)
{
  double n = sqrt(u_in[0] * u_in[0] + u_in[1] * u_in[1] + u_in[2] * u_in[2]);
  double u[3] = {u_in[0] / n, u_in[1] / n, u_in[2] / n}, c = cos(a), s = sin(a), t = 1.0 - c;
  r[0] = c + t * u[0] * u[0];        r[1] = t * u[0] * u[1] - s * u[2]; r[2] = t * u[0] * u[2] + s * u[1];
  r[3] = t * u[1] * u[0] + s * u[2]; r[4] = c + t * u[1] * u[1];        r[5] = t * u[1] * u[2] - s * u[0];
  r[6] = t * u[2] * u[0] - s * u[1]; r[7] = t * u[2] * u[1] + s * u[0]; r[8] = c + t * u[2] * u[2];
}

/* Legendre polynomial P_n(x) and its derivative, by the three-term recurrence */
static void legendre(int n, double x, double *p, double *dp)
{
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; k++) {
    double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  *p = n == 0 ? 1.0 : p1;
  *dp = n == 0 ? 0.0 : n * (x * p1 - p0) / (x * x - 1.0);
}

/* nodes and weights of the n-point Gauss-Legendre rule on [-1, 1], by Newton's method */
void hx_quad_gauss_legendre(int n, double *x, double *w)
{
  for (int i = 0; i < n; i++) {
    double z = cos(QUAD_PI * (i + 0.75) / (n + 0.5)), p, dp;
    for (int it = 0; it < 100; it++) {
      legendre(n, z, &p, &dp);
      double dz = p / dp;
      z -= dz;
      if (fabs(dz) < 1e-16)
        break;
    }
    legendre(n, z, &p, &dp);
    x[n - 1 - i] = z;
    w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

/* the composite n-point rule on [a, b] with `cells` equal cells */
static void rule_make(quad_rule *r, int n, int cells, double a, double b)
{
  double gx[HX_QUAD_MAX_N], gw[HX_QUAD_MAX_N], h = (b - a) / cells;
  hx_quad_gauss_legendre(n, gx, gw);
  r->n = 0;
  for (int c = 0; c < cells; c++) {
    double mid = a + (c + 0.5) * h;
    for (int k = 0; k < n; k++) {
      r->x[r->n] = mid + 0.5 * h * gx[k];
      r->w[r->n] = 0.5 * h * gw[k];
      r->n++;
    }
  }
}

/* add a point of mass m at local position (x0, x1, x2) of a body posed by ps */
static void point_add(quad_acc *acc, const quad_pose *ps, double x0, double x1, double x2, double m)
{
  double xl[3] = {x0, x1, x2}, x[3];
  mat_vec(x, ps->R, xl);
  for (int i = 0; i < 3; i++)
    x[i] += ps->p[i] - acc->origin[i];
  acc->mass += m;
  for (int i = 0; i < 3; i++) {
    acc->mx[i] += m * x[i];
    for (int j = 0; j < 3; j++)
      acc->S[3 * i + j] += m * x[i] * x[j];
  }
  acc->points++;
}

/* a solid box of edges size (x, y, z) in Cartesian cells */
static void fill_box(quad_acc *acc, const quad_pose *ps, const hx_body_cfg *b, int n)
{
  quad_rule r[3];
  double rho = b->mass / (b->size[0] * b->size[1] * b->size[2]);
  for (int k = 0; k < 3; k++)
    rule_make(&r[k], n, CELLS, -0.5 * b->size[k], 0.5 * b->size[k]);
  for (int i = 0; i < r[0].n; i++)
    for (int j = 0; j < r[1].n; j++)
      for (int k = 0; k < r[2].n; k++)
        point_add(acc, ps, r[0].x[i], r[1].x[j], r[2].x[k], rho * r[0].w[i] * r[1].w[j] * r[2].w[k]);
}

/* a solid cylinder along local z, radius size[0], length size[1], in (s, phi, z) */
static void fill_cylinder(quad_acc *acc, const quad_pose *ps, const hx_body_cfg *b, int n)
{
  quad_rule rs, rp, rz;
  double rad = b->size[0], len = b->size[1], rho = b->mass / (QUAD_PI * rad * rad * len);
  rule_make(&rs, n, 2, 0.0, rad);
  rule_make(&rp, n, 2 * CELLS, 0.0, 2 * QUAD_PI);
  rule_make(&rz, n, 2, -0.5 * len, 0.5 * len);
  for (int i = 0; i < rs.n; i++)
    for (int j = 0; j < rp.n; j++)
      for (int k = 0; k < rz.n; k++)
        point_add(acc, ps, rs.x[i] * cos(rp.x[j]), rs.x[i] * sin(rp.x[j]), rz.x[k],
                  rho * rs.x[i] * rs.w[i] * rp.w[j] * rz.w[k]);
}

/* a solid sphere of radius size[0], in (s, theta, phi) */
static void fill_sphere(quad_acc *acc, const quad_pose *ps, const hx_body_cfg *b, int n)
{
  quad_rule rs, rt, rp;
  double rad = b->size[0], rho = b->mass / (4.0 / 3.0 * QUAD_PI * rad * rad * rad);
  rule_make(&rs, n, 2, 0.0, rad);
  rule_make(&rt, n, CELLS, 0.0, QUAD_PI);
  rule_make(&rp, n, 2 * CELLS, 0.0, 2 * QUAD_PI);
  for (int i = 0; i < rs.n; i++)
    for (int j = 0; j < rt.n; j++)
      for (int k = 0; k < rp.n; k++) {
        double s = rs.x[i], th = rt.x[j], ph = rp.x[k];
        point_add(acc, ps, s * sin(th) * cos(ph), s * sin(th) * sin(ph), s * cos(th),
                  rho * s * s * sin(th) * rs.w[i] * rt.w[j] * rp.w[k]);
      }
}

/* a given diagonal inertia as six points on the axes plus one at the centre */
static void fill_inertia(quad_acc *acc, const quad_pose *ps, const hx_body_cfg *b)
{
  // a pair of mass mu at +-d on axis x gives second moment 2 mu d^2 = (Iyy + Izz - Ixx) / 2
  const double *in = b->inertia;
  double mu = b->mass / 8.0;
  double s[3] = {0.5 * (in[4] + in[8] - in[0]), 0.5 * (in[0] + in[8] - in[4]),
                 0.5 * (in[0] + in[4] - in[8])};
  for (int k = 0; k < 3; k++) {
    double d = sqrt(fmax(s[k], 0.0) / (2.0 * mu)), x[3] = {0, 0, 0};
    x[k] = d;
    point_add(acc, ps, x[0], x[1], x[2], mu);
    point_add(acc, ps, -x[0], -x[1], -x[2], mu);
  }
  point_add(acc, ps, 0, 0, 0, b->mass - 6.0 * mu);
}

/* add one body's points */
static void fill_body(quad_acc *acc, const quad_pose *ps, const hx_body_cfg *b, int n)
{
  switch (b->shape) {
  case HX_SHAPE_BOX: fill_box(acc, ps, b, n); break;
  case HX_SHAPE_CYLINDER: fill_cylinder(acc, ps, b, n); break;
  case HX_SHAPE_SPHERE: fill_sphere(acc, ps, b, n); break;
  case HX_SHAPE_INERTIA: fill_inertia(acc, ps, b); break;
  default: point_add(acc, ps, 0, 0, 0, b->mass); break;
  }
}

/* this file's forward kinematics: each body's CG and principal axes in B */
static void body_poses(const hx_arm_cfg *cfg, const double *q, quad_pose *pose)
{
  double Rf[HX_MAX_JOINTS + 1][9] = {{1, 0, 0, 0, 1, 0, 0, 0, 1}}, pf[HX_MAX_JOINTS + 1][3] = {{0}};
  for (int k = 1; k <= cfg->n_joints; k++) {
    double d[3], rot[9];
    mat_vec(d, Rf[k - 1], cfg->joint[k - 1].origin);
    for (int i = 0; i < 3; i++)
      pf[k][i] = pf[k - 1][i] + d[i];
    axis_angle(rot, cfg->joint[k - 1].axis, q ? q[k - 1] : 0.0);
    mat_mul(Rf[k], Rf[k - 1], rot);
  }
  for (int b = 0; b < cfg->n_bodies; b++) {
    int f = cfg->body[b].frame;
    double s[3];
    mat_vec(s, Rf[f], cfg->body[b].pos);
    for (int i = 0; i < 3; i++)
      pose[b].p[i] = pf[f][i] + s[i];
    mat_mul(pose[b].R, Rf[f], cfg->body[b].rot);
  }
}

/* sum every arm body's points about `origin` */
static void arm_pass(const hx_arm_cfg *cfg, const quad_pose *pose, const double origin[3], int n,
                     quad_acc *acc)
{
  memset(acc, 0, sizeof *acc);
  memcpy(acc->origin, origin, sizeof acc->origin);
  for (int b = 0; b < cfg->n_bodies; b++)
    fill_body(acc, &pose[b], &cfg->body[b], n);
}

/* J = tr(S) I - S from the second moments, plus the airframe tensor moved by d (its CG O minus the origin) */
static void inertia_of(const quad_acc *acc, const hx_arm_cfg *cfg, const double d[3], double J[9])
{
  double tr = acc->S[0] + acc->S[4] + acc->S[8], dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double air = cfg->airframe_inertia[3 * i + j] +
                   cfg->airframe_mass * ((i == j ? dd : 0.0) - d[i] * d[j]);
      J[3 * i + j] = (i == j ? tr : 0.0) - acc->S[3 * i + j] + air;
    }
}

/* mass properties at q by point masses: pass 1 about O gives M, c, J_o; pass 2 about c gives J_c */
int hx_quad_massprops(const hx_arm_cfg *cfg, const double *q, int n, hx_quad_props *out)
{
  if (n < 1 || n > HX_QUAD_MAX_N)
    return -1;
  quad_pose pose[HX_MAX_BODIES];
  quad_acc acc;
  double zero[3] = {0, 0, 0};
  body_poses(cfg, q, pose);
  arm_pass(cfg, pose, zero, n, &acc);
  out->mass = acc.mass + cfg->airframe_mass;
  for (int i = 0; i < 3; i++)
    out->c[i] = acc.mx[i] / out->mass;
  inertia_of(&acc, cfg, zero, out->J_o);
  arm_pass(cfg, pose, out->c, n, &acc);
  double d[3] = {-out->c[0], -out->c[1], -out->c[2]};
  inertia_of(&acc, cfg, d, out->J_c);
  out->points = acc.points;
  return 0;
}
