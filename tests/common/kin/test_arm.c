/* test_arm: arm kinematics, composite mass properties and the arm's wrench.
 *
 * Every reference here is built without the code under test:
 * - inertia by direct summation over Gauss-Legendre point masses filling each
 *   solid (airframe included), posed by the test's own forward kinematics;
 * - rates by Richardson-extrapolated central differences along the path
 *   q(t) = q0 + qd t + qdd t^2 / 2, body angular velocities from the log of
 *   R_k(t+h) R_k(t-h)^T, body inertias from the point masses;
 * - the wrench from finite-difference rates of the arm's momenta, in the
 *   world frame when the airframe itself moves.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_arm.h"
#include "hx_check.h"
#include "hx_math.h"

#define G_ACC 9.80665

/* xorshift64* state for reproducible random numbers */
typedef struct {
  uint64_t s;
} rng_t;

/* uniform in [lo, hi) */
static double urand(rng_t *g, double lo, double hi)
{
  g->s ^= g->s >> 12;
  g->s ^= g->s << 25;
  g->s ^= g->s >> 27;
  uint64_t x = g->s * 2685821657736338717ULL;
  return lo + (hi - lo) * ((double)(x >> 11) / 9007199254740992.0);
}

//---------------------------------- independent small linear algebra ------------------------------

/* c = a b, 3x3 row-major */
static void mm(double c[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      c[3*i+j] = 0.0;
      for (int k = 0; k < 3; k++) {
        c[3*i+j] += a[3*i+k] * b[3*k+j];
      }
    }
  }
}

/* c = a b^T */
static void mmt(double c[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      c[3*i+j] = 0.0;
      for (int k = 0; k < 3; k++) {
        c[3*i+j] += a[3*i+k] * b[3*j+k];
      }
    }
  }
}

/* y = a x */
static void mv(double y[3], const double a[9], const double x[3])
{
  for (int i = 0; i < 3; i++) {
    y[i] = a[3*i] * x[0] + a[3*i+1] * x[1] + a[3*i+2] * x[2];
  }
}

/* c = a x b */
static void cross(double c[3], const double a[3], const double b[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* rotation by angle a about unit axis u, from the exponential series summed in closed form */
static void rodrigues(double r[9], const double u[3], double a)
{
  double c = cos(a), s = sin(a);
  double k[9] = {0, -u[2], u[1], u[2], 0, -u[0], -u[1], u[0], 0}, k2[9];
  mm(k2, k, k);
  for (int i = 0; i < 9; i++) {
    r[i] = (i % 4 == 0 ? 1.0 : 0.0) + s * k[i] + (1.0 - c) * k2[i];
  }
}

/* a random rotation: random axis, random angle */
static void random_rot(rng_t *g, double r[9])
{
  double u[3] = {urand(g, -1, 1), urand(g, -1, 1), urand(g, -1, 1)};
  double n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (int i = 0; i < 3; i++) {
    u[i] /= n;
  }
  rodrigues(r, u, urand(g, -HX_PI, HX_PI));
}

/* rotation vector of r (its log): angle times axis */
static void rot_log(double v[3], const double r[9])
{
  double s[3] = {0.5 * (r[7] - r[5]), 0.5 * (r[2] - r[6]), 0.5 * (r[3] - r[1])};
  double sn = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  double cs = 0.5 * (r[0] + r[4] + r[8] - 1.0);
  double ang = atan2(sn, cs);
  double f = sn > 1e-300 ? ang / sn : 1.0;
  for (int i = 0; i < 3; i++) {
    v[i] = f * s[i];
  }
}

/* |a - b| / max(|b|, floor) over n entries (2-norms) */
static double relerr(const double *a, const double *b, int n, double floor)
{
  double d = 0.0, nb = 0.0;
  for (int i = 0; i < n; i++) {
    d += (a[i] - b[i]) * (a[i] - b[i]);
    nb += b[i] * b[i];
  }
  return sqrt(d) / fmax(sqrt(nb), floor);
}

/* 2-norm of n entries */
static double norm(const double *a, int n)
{
  double s = 0.0;
  for (int i = 0; i < n; i++) {
    s += a[i] * a[i];
  }
  return sqrt(s);
}

//---------------------------------- point-mass models of the solids -------------------------------

/* 4-point Gauss-Legendre on [-1, 1] */
static const double GL_X[4] = {-0.8611363115940526, -0.3399810435848563,
                               0.3399810435848563, 0.8611363115940526};
static const double GL_W[4] = {0.3478548451374538, 0.6521451548625461,
                               0.6521451548625461, 0.3478548451374538};
#define GL_N 4

/* a solid as point masses about its CG, in its principal axes */
typedef struct {
  int n;        /* number of points */
  double *x;    /* m, positions (n x 3) */
  double *m;    /* kg, masses (n) */
} cloud_t;

/* nodes and weights of a composite Gauss-Legendre rule on [a, b] with `cells` cells */
static int gl_rule(double *x, double *w, double a, double b, int cells)
{
  double h = (b - a) / cells;
  int n = 0;
  for (int c = 0; c < cells; c++) {
    double mid = a + (c + 0.5) * h;
    for (int k = 0; k < GL_N; k++) {
      x[n] = mid + 0.5 * h * GL_X[k];
      w[n] = 0.5 * h * GL_W[k];
      n++;
    }
  }
  return n;
}

/* append a point of mass m at p */
static void cloud_add(cloud_t *c, double px, double py, double pz, double m)
{
  c->x[3*c->n] = px;
  c->x[3*c->n+1] = py;
  c->x[3*c->n+2] = pz;
  c->m[c->n] = m;
  c->n++;
}

/* fill a solid of mass m: box in Cartesian cells, cylinder in (s, phi, z), sphere in (s, theta, phi) */
static void cloud_make(cloud_t *c, const hx_body_cfg *b)
{
  enum { CELLS = 6, MAXQ = CELLS * GL_N * 2 };
  double x1[MAXQ], w1[MAXQ], x2[MAXQ], w2[MAXQ], x3[MAXQ], w3[MAXQ];
  int cap = MAXQ * MAXQ * MAXQ + 8;
  c->x = malloc(sizeof(double) * 3 * cap);
  c->m = malloc(sizeof(double) * cap);
  c->n = 0;
  double m = b->mass;

  if (b->shape == HX_SHAPE_BOX) {
    // density times the product weights: the weights of each rule sum to the edge length
    double vol = b->size[0] * b->size[1] * b->size[2];
    int n1 = gl_rule(x1, w1, -0.5 * b->size[0], 0.5 * b->size[0], CELLS);
    int n2 = gl_rule(x2, w2, -0.5 * b->size[1], 0.5 * b->size[1], CELLS);
    int n3 = gl_rule(x3, w3, -0.5 * b->size[2], 0.5 * b->size[2], CELLS);
    for (int i = 0; i < n1; i++)
      for (int j = 0; j < n2; j++)
        for (int k = 0; k < n3; k++)
          cloud_add(c, x1[i], x2[j], x3[k], m * w1[i] * w2[j] * w3[k] / vol);
  } else if (b->shape == HX_SHAPE_CYLINDER) {
    double rad = b->size[0], len = b->size[1], vol = HX_PI * rad * rad * len;
    int n1 = gl_rule(x1, w1, 0.0, rad, 2);
    int n2 = gl_rule(x2, w2, 0.0, 2 * HX_PI, 2 * CELLS);
    int n3 = gl_rule(x3, w3, -0.5 * len, 0.5 * len, 2);
    for (int i = 0; i < n1; i++)
      for (int j = 0; j < n2; j++)
        for (int k = 0; k < n3; k++)
          cloud_add(c, x1[i] * cos(x2[j]), x1[i] * sin(x2[j]), x3[k],
                    m * x1[i] * w1[i] * w2[j] * w3[k] / vol);
  } else if (b->shape == HX_SHAPE_SPHERE) {
    double rad = b->size[0], vol = 4.0 / 3.0 * HX_PI * rad * rad * rad;
    int n1 = gl_rule(x1, w1, 0.0, rad, 2);
    int n2 = gl_rule(x2, w2, 0.0, HX_PI, CELLS);
    int n3 = gl_rule(x3, w3, 0.0, 2 * HX_PI, 2 * CELLS);
    for (int i = 0; i < n1; i++)
      for (int j = 0; j < n2; j++)
        for (int k = 0; k < n3; k++) {
          double s = x1[i], th = x2[j], ph = x3[k];
          cloud_add(c, s * sin(th) * cos(ph), s * sin(th) * sin(ph), s * cos(th),
                    m * s * s * sin(th) * w1[i] * w2[j] * w3[k] / vol);
        }
  } else if (b->shape == HX_SHAPE_INERTIA) {
    // a diagonal inertia as six point masses on the axes plus one at the centre:
    // second moments S_x = (Iyy + Izz - Ixx) / 2 etc., a pair of mass mu at +-d gives 2 mu d^2
    double mu = m / 8.0;
    const double *in = b->inertia;
    double sx = 0.5 * (in[4] + in[8] - in[0]), sy = 0.5 * (in[0] + in[8] - in[4]);
    double sz = 0.5 * (in[0] + in[4] - in[8]);
    double dx = sqrt(sx / (2 * mu)), dy = sqrt(sy / (2 * mu)), dz = sqrt(sz / (2 * mu));
    cloud_add(c, dx, 0, 0, mu);
    cloud_add(c, -dx, 0, 0, mu);
    cloud_add(c, 0, dy, 0, mu);
    cloud_add(c, 0, -dy, 0, mu);
    cloud_add(c, 0, 0, dz, mu);
    cloud_add(c, 0, 0, -dz, mu);
    cloud_add(c, 0, 0, 0, m - 6 * mu);
  } else {
    cloud_add(c, 0, 0, 0, m);
  }
}

/* free a cloud */
static void cloud_free(cloud_t *c)
{
  free(c->x);
  free(c->m);
}

/* mass, first moment and inertia about the origin of a cloud turned by r and moved by p, added in */
static void cloud_accum(const cloud_t *c, const double r[9], const double p[3],
                        double *mass, double mx[3], double J[9])
{
  for (int i = 0; i < c->n; i++) {
    double x[3], m = c->m[i];
    mv(x, r, c->x + 3 * i);
    x[0] += p[0]; x[1] += p[1]; x[2] += p[2];
    *mass += m;
    mx[0] += m * x[0]; mx[1] += m * x[1]; mx[2] += m * x[2];
    // the definition J = sum m (|x|^2 delta_ij - x_i x_j), written out
    J[0] += m * (x[1] * x[1] + x[2] * x[2]);
    J[4] += m * (x[0] * x[0] + x[2] * x[2]);
    J[8] += m * (x[0] * x[0] + x[1] * x[1]);
    J[1] -= m * x[0] * x[1]; J[3] -= m * x[0] * x[1];
    J[2] -= m * x[0] * x[2]; J[6] -= m * x[0] * x[2];
    J[5] -= m * x[1] * x[2]; J[7] -= m * x[1] * x[2];
  }
}

//---------------------------------- the test vehicle ----------------------------------------------

/* everything a test needs: the cfg, the airframe and body clouds, local reference inertias */
typedef struct {
  hx_arm_cfg cfg;
  cloud_t air;                     /* airframe points, in B about O */
  double air_rot[9];               /* airframe box axes in B */
  cloud_t body[HX_MAX_BODIES];     /* body points in principal axes about the CG */
  double J_loc[HX_MAX_BODIES][9];  /* body inertia about its CG, principal axes, from its points */
} vehicle_t;

/* set one joint */
static void set_joint(hx_joint_cfg *j, const char *name, double ox, double oy, double oz,
                      double ax, double ay, double az, double lo, double hi)
{
  double n = sqrt(ax * ax + ay * ay + az * az);
  snprintf(j->name, HX_NAME_MAX, "%s", name);
  j->origin[0] = ox; j->origin[1] = oy; j->origin[2] = oz;
  j->axis[0] = ax / n; j->axis[1] = ay / n; j->axis[2] = az / n;
  j->q_min = lo;
  j->q_max = hi;
}

/* set one body, its principal axes turned at random */
static void set_body(rng_t *g, hx_body_cfg *b, const char *name, int frame, double mass,
                     double px, double py, double pz, hx_shape_kind shape,
                     double s0, double s1, double s2)
{
  snprintf(b->name, HX_NAME_MAX, "%s", name);
  b->frame = frame;
  b->mass = mass;
  b->pos[0] = px; b->pos[1] = py; b->pos[2] = pz;
  random_rot(g, b->rot);
  b->shape = shape;
  b->size[0] = s0; b->size[1] = s1; b->size[2] = s2;
}

/* a 4-joint arm (the paper's yaw, shoulder, elbow plus an oblique wrist) with seven bodies of every kind */
static void vehicle_make(vehicle_t *v, rng_t *g)
{
  memset(v, 0, sizeof(*v));
  hx_arm_cfg *c = &v->cfg;
  c->n_joints = 4;
  set_joint(&c->joint[0], "theta1", 0.02, -0.01, 0.12, 0, 0, 1, 0, 2 * HX_PI);
  set_joint(&c->joint[1], "theta2", 0.0, 0.0, 0.05, 0, 1, 0, hx_deg2rad(-175), hx_deg2rad(-5));
  set_joint(&c->joint[2], "theta3", 0.35, 0.0, 0.0, 0, 1, 0, hx_deg2rad(-155), hx_deg2rad(155));
  set_joint(&c->joint[3], "wrist", 0.30, 0.02, -0.01, 0.3, -0.5, 0.8, -HX_PI, HX_PI);

  c->n_bodies = 7;
  set_body(g, &c->body[0], "mount", 0, 0.4, 0.01, 0.0, 0.09, HX_SHAPE_BOX, 0.08, 0.06, 0.03);
  set_body(g, &c->body[1], "joint", 1, 0.253, 0.0, 0.0, 0.03, HX_SHAPE_CYLINDER, 0.03, 0.05, 0);
  set_body(g, &c->body[2], "link1", 2, 1.03, 0.17, 0.0, 0.01, HX_SHAPE_BOX, 0.36, 0.04, 0.03);
  set_body(g, &c->body[3], "link2", 3, 0.78, 0.14, 0.01, 0.0, HX_SHAPE_CYLINDER, 0.02, 0.30, 0);
  set_body(g, &c->body[4], "screw", 3, 0.05, 0.02, -0.02, 0.01, HX_SHAPE_POINT, 0, 0, 0);
  set_body(g, &c->body[5], "load", 4, 7.0, 0.06, 0.0, 0.02, HX_SHAPE_SPHERE, 0.08, 0, 0);
  set_body(g, &c->body[6], "gripper", 4, 0.3, 0.01, 0.03, 0.0, HX_SHAPE_INERTIA, 0, 0, 0);
  c->body[6].inertia[0] = 4e-4;
  c->body[6].inertia[4] = 6e-4;
  c->body[6].inertia[8] = 7e-4;
  hx_arm_derive(c);

  // the airframe: a 25 kg box at O with axes turned, its inertia from its own points
  hx_body_cfg air = {0};
  air.mass = 25.0;
  air.shape = HX_SHAPE_BOX;
  air.size[0] = 0.7; air.size[1] = 0.6; air.size[2] = 0.25;
  cloud_make(&v->air, &air);
  random_rot(g, v->air_rot);
  double zero[3] = {0}, mass = 0.0, mx[3] = {0};
  c->airframe_mass = 25.0;
  cloud_accum(&v->air, v->air_rot, zero, &mass, mx, c->airframe_inertia);

  double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < c->n_bodies; i++) {
    double mb = 0.0, mxb[3] = {0};
    cloud_make(&v->body[i], &c->body[i]);
    cloud_accum(&v->body[i], eye, zero, &mb, mxb, v->J_loc[i]);
  }
}

/* free the clouds */
static void vehicle_free(vehicle_t *v)
{
  cloud_free(&v->air);
  for (int i = 0; i < v->cfg.n_bodies; i++) {
    cloud_free(&v->body[i]);
  }
}

/* the test's own forward kinematics: body CG positions and principal axes in B */
static void ref_fk(const hx_arm_cfg *c, const double *q, double r[][3], double R[][9])
{
  double Rf[HX_MAX_JOINTS + 1][9], pf[HX_MAX_JOINTS + 1][3];
  double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(Rf[0], eye, sizeof(eye));
  pf[0][0] = pf[0][1] = pf[0][2] = 0.0;
  for (int k = 1; k <= c->n_joints; k++) {
    double d[3], rot[9];
    mv(d, Rf[k-1], c->joint[k-1].origin);
    for (int i = 0; i < 3; i++) {
      pf[k][i] = pf[k-1][i] + d[i];
    }
    rodrigues(rot, c->joint[k-1].axis, q[k-1]);
    mm(Rf[k], Rf[k-1], rot);
  }
  for (int b = 0; b < c->n_bodies; b++) {
    int f = c->body[b].frame;
    double s[3];
    mv(s, Rf[f], c->body[b].pos);
    for (int i = 0; i < 3; i++) {
      r[b][i] = pf[f][i] + s[i];
    }
    mm(R[b], Rf[f], c->body[b].rot);
  }
}

/* a prescribed joint motion q(t) = q0 + qd t + qdd t^2 / 2 */
typedef struct {
  double q0[HX_MAX_JOINTS], qd[HX_MAX_JOINTS], qdd[HX_MAX_JOINTS];
} path_t;

/* q, qd at time t along the path */
static void path_at(const path_t *p, int n, double t, double *q, double *qd)
{
  for (int i = 0; i < n; i++) {
    q[i] = p->q0[i] + p->qd[i] * t + 0.5 * p->qdd[i] * t * t;
    if (qd) {
      qd[i] = p->qd[i] + p->qdd[i] * t;
    }
  }
}

/* a random path: angles within the limits, rates up to 2 rad/s, accelerations up to 5 rad/s^2 */
static void path_random(rng_t *g, const hx_arm_cfg *c, path_t *p)
{
  for (int i = 0; i < c->n_joints; i++) {
    p->q0[i] = urand(g, c->joint[i].q_min, c->joint[i].q_max);
    p->qd[i] = urand(g, -2, 2);
    p->qdd[i] = urand(g, -5, 5);
  }
}

/* code's mass properties at time t along the path */
static void code_mp(const hx_arm_cfg *c, const path_t *p, double t, hx_massprops *mp)
{
  double q[HX_MAX_JOINTS], qd[HX_MAX_JOINTS];
  path_at(p, c->n_joints, t, q, qd);
  hx_arm_massprops(c, q, qd, p->qdd, mp);
}

//---------------------------------- 1. composite inertia by direct summation ----------------------

/* J_o, J_c, c, M of the code against point-mass sums at several poses */
static void test_inertia(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  double zero[3] = {0};

  // the solids alone: point-mass inertia vs the closed forms
  double worst_shape = 0.0;
  for (int i = 0; i < c->n_bodies; i++) {
    double js[9];
    hx_shape_inertia(js, c->body[i].shape, c->body[i].size, c->body[i].mass);
    if (c->body[i].shape == HX_SHAPE_INERTIA) {
      memcpy(js, c->body[i].inertia, sizeof(js));
    }
    double fl = c->body[i].shape == HX_SHAPE_POINT ? 1.0 : 0.0;
    worst_shape = fmax(worst_shape, relerr(js, v->J_loc[i], 9, fl));
    CHECK(memcmp(js, c->body[i].inertia, sizeof(js)) == 0);
  }
  printf("shape inertia vs point masses: worst relative error %.2e\n", worst_shape);
  CHECK(worst_shape < 1e-8);

  double worst_o = 0.0, worst_c = 0.0, worst_cg = 0.0, worst_arm = 0.0;
  int npts = v->air.n;
  for (int i = 0; i < c->n_bodies; i++) {
    npts += v->body[i].n;
  }
  for (int pose = 0; pose < 8; pose++) {
    double q[HX_MAX_JOINTS];
    if (pose == 0) {
      // the paper's initial pose (theta1, theta2, theta3) = (0, -5, -155) deg
      q[0] = 0.0; q[1] = hx_deg2rad(-5); q[2] = hx_deg2rad(-155); q[3] = 0.0;
    } else {
      for (int i = 0; i < c->n_joints; i++) {
        q[i] = urand(g, c->joint[i].q_min, c->joint[i].q_max);
      }
    }
    double r[HX_MAX_BODIES][3], R[HX_MAX_BODIES][9];
    ref_fk(c, q, r, R);

    // pass 1: mass and CG; pass 2: inertia about O and about the CG, from the same points
    double mass = 0.0, mx[3] = {0}, Jo[9] = {0};
    cloud_accum(&v->air, v->air_rot, zero, &mass, mx, Jo);
    for (int i = 0; i < c->n_bodies; i++) {
      cloud_accum(&v->body[i], R[i], r[i], &mass, mx, Jo);
    }
    double cg[3] = {mx[0] / mass, mx[1] / mass, mx[2] / mass}, shift[3], Rair[9];
    double m2 = 0.0, mx2[3] = {0}, Jc[9] = {0};
    for (int i = 0; i < 3; i++) {
      shift[i] = -cg[i];
    }
    memcpy(Rair, v->air_rot, sizeof(Rair));
    cloud_accum(&v->air, Rair, shift, &m2, mx2, Jc);
    for (int i = 0; i < c->n_bodies; i++) {
      double rs[3] = {r[i][0] - cg[0], r[i][1] - cg[1], r[i][2] - cg[2]};
      cloud_accum(&v->body[i], R[i], rs, &m2, mx2, Jc);
    }

    hx_massprops mp;
    hx_arm_massprops(c, q, NULL, NULL, &mp);
    CHECK_REL(mp.mass, mass, 1e-12, 1.0);
    worst_cg = fmax(worst_cg, relerr(mp.c, cg, 3, 1e-3));
    worst_o = fmax(worst_o, relerr(mp.J_o, Jo, 9, 0.0));
    // the arm's share alone, so the airframe's large (and common) inertia cannot dilute it
    double arm_code[9], arm_ref[9];
    for (int i = 0; i < 9; i++) {
      arm_code[i] = mp.J_o[i] - c->airframe_inertia[i];
      arm_ref[i] = Jo[i] - c->airframe_inertia[i];
    }
    worst_arm = fmax(worst_arm, relerr(arm_code, arm_ref, 9, 0.0));
    worst_c = fmax(worst_c, relerr(mp.J_c, Jc, 9, 0.0));
    CHECK(hx_m3_is_spd(mp.J_c));
    CHECK(hx_m3_asymmetry(mp.J_c) < 1e-14);
  }
  printf("composite inertia vs %d point masses at 8 poses: J_o %.2e (arm share %.2e), J_c %.2e, "
         "c %.2e (relative)\n", npts, worst_o, worst_arm, worst_c, worst_cg);
  CHECK(worst_o < 1e-6);
  CHECK(worst_arm < 1e-6);
  CHECK(worst_c < 1e-6);
  CHECK(worst_cg < 1e-9);
}

//---------------------------------- 2. rates against finite differences ---------------------------

/* Richardson step pair: D(h) and D(h/2) combine to (4 D(h/2) - D(h)) / 3, error O(h^4) */
#define FD_H 2e-3

/* independent momenta at t from differences of poses: h_rel about the CG, h_o about O, arm's linear */
static void ref_momenta(const vehicle_t *v, const path_t *p, double t,
                        double h_rel[3], double h_o[3], double lin[3])
{
  const hx_arm_cfg *c = &v->cfg;
  int nb = c->n_bodies, nj = c->n_joints;
  double q[HX_MAX_JOINTS];
  double r0[HX_MAX_BODIES][3], R0[HX_MAX_BODIES][9];
  path_at(p, nj, t, q, NULL);
  ref_fk(c, q, r0, R0);

  // central differences at h and h/2, Richardson-combined
  double rd[HX_MAX_BODIES][3] = {{0}}, w[HX_MAX_BODIES][3] = {{0}};
  for (int level = 0; level < 2; level++) {
    double h = level == 0 ? FD_H : 0.5 * FD_H, wt = level == 0 ? -1.0 / 3.0 : 4.0 / 3.0;
    double rp[HX_MAX_BODIES][3], Rp[HX_MAX_BODIES][9], rm[HX_MAX_BODIES][3], Rm[HX_MAX_BODIES][9];
    path_at(p, nj, t + h, q, NULL);
    ref_fk(c, q, rp, Rp);
    path_at(p, nj, t - h, q, NULL);
    ref_fk(c, q, rm, Rm);
    for (int b = 0; b < nb; b++) {
      double a[9], lg[3];
      mmt(a, Rp[b], Rm[b]);
      rot_log(lg, a);
      for (int i = 0; i < 3; i++) {
        rd[b][i] += wt * (rp[b][i] - rm[b][i]) / (2 * h);
        w[b][i] += wt * lg[i] / (2 * h);
      }
    }
  }

  double M = c->airframe_mass, mr[3] = {0};
  for (int i = 0; i < 3; i++) {
    h_o[i] = lin[i] = 0.0;
  }
  for (int b = 0; b < nb; b++) {
    double m = c->body[b].mass, Jb[9], t9[9], Jw[3], rxv[3];
    mm(t9, R0[b], v->J_loc[b]);
    mmt(Jb, t9, R0[b]);
    mv(Jw, Jb, w[b]);
    cross(rxv, r0[b], rd[b]);
    M += m;
    for (int i = 0; i < 3; i++) {
      h_o[i] += Jw[i] + m * rxv[i];
      lin[i] += m * rd[b][i];
      mr[i] += m * r0[b][i];
    }
  }
  // h_rel = sum over all bodies of J w + m rho x rho_dot, rho = r - c; the airframe has rho = -c
  double cg[3], cgd[3], mcc[3];
  for (int i = 0; i < 3; i++) {
    cg[i] = mr[i] / M;
    cgd[i] = lin[i] / M;
  }
  for (int i = 0; i < 3; i++) {
    h_rel[i] = 0.0;
  }
  for (int b = 0; b < nb; b++) {
    double m = c->body[b].mass, Jb[9], t9[9], Jw[3], rho[3], rhod[3], x[3];
    mm(t9, R0[b], v->J_loc[b]);
    mmt(Jb, t9, R0[b]);
    mv(Jw, Jb, w[b]);
    for (int i = 0; i < 3; i++) {
      rho[i] = r0[b][i] - cg[i];
      rhod[i] = rd[b][i] - cgd[i];
    }
    cross(x, rho, rhod);
    for (int i = 0; i < 3; i++) {
      h_rel[i] += Jw[i] + m * x[i];
    }
  }
  cross(mcc, cg, cgd);
  for (int i = 0; i < 3; i++) {
    h_rel[i] += c->airframe_mass * mcc[i];
  }
}

/* Richardson derivative at 0 of a vector function from its samples at -h, +h, -h/2, +h/2 */
static void richardson(double *res, int n, const double *fm, const double *fp,
                       const double *fm2, const double *fp2, double h)
{
  for (int i = 0; i < n; i++) {
    double d1 = (fp[i] - fm[i]) / (2 * h), d2 = (fp2[i] - fm2[i]) / h;
    res[i] = (4.0 * d2 - d1) / 3.0;
  }
}

/* the worst errors found over the random samples */
typedef struct {
  double rd, rdd, w, wd, Idot;
  double cd, cdd, cdd2, Jcd, h, hd, hd_code;
} worst_t;

/* the code's body kinematics rates against differences of the test's own poses */
static void check_body_rates(const vehicle_t *v, const path_t *p, worst_t *wr)
{
  const hx_arm_cfg *c = &v->cfg;
  int nj = c->n_joints;
  double q[HX_MAX_JOINTS], qd[HX_MAX_JOINTS];
  hx_arm_kin k0, km, kp, km2, kp2;
  const double h = FD_H;
  double ts[4] = {-h, h, -0.5 * h, 0.5 * h};
  hx_arm_kin *ks[4] = {&km, &kp, &km2, &kp2};
  for (int s = 0; s < 4; s++) {
    path_at(p, nj, ts[s], q, qd);
    hx_arm_kinematics(c, q, qd, p->qdd, ks[s]);
  }
  path_at(p, nj, 0.0, q, qd);
  hx_arm_kinematics(c, q, qd, p->qdd, &k0);

  double r[HX_MAX_BODIES][3], R[HX_MAX_BODIES][9];
  ref_fk(c, q, r, R);
  for (int b = 0; b < c->n_bodies; b++) {
    double fd[9];
    CHECK(relerr(k0.r[b], r[b], 3, 1e-3) < 1e-14);
    CHECK(relerr(k0.R[b], R[b], 9, 1.0) < 1e-14);
    richardson(fd, 3, km.r[b], kp.r[b], km2.r[b], kp2.r[b], h);
    wr->rd = fmax(wr->rd, relerr(k0.rd[b], fd, 3, 1e-3));
    richardson(fd, 3, km.rd[b], kp.rd[b], km2.rd[b], kp2.rd[b], h);
    wr->rdd = fmax(wr->rdd, relerr(k0.rdd[b], fd, 3, 1e-3));
    // w from the log of R(+h) R(-h)^T of the test's own poses, Richardson-combined
    double wref[3] = {0};
    for (int level = 0; level < 2; level++) {
      double hh = level == 0 ? h : 0.5 * h, wt = level == 0 ? -1.0 / 3.0 : 4.0 / 3.0;
      double qq[HX_MAX_JOINTS], rp[HX_MAX_BODIES][3], Rp[HX_MAX_BODIES][9];
      double rm[HX_MAX_BODIES][3], Rm[HX_MAX_BODIES][9], d[9], lg[3];
      path_at(p, nj, hh, qq, NULL);
      ref_fk(c, qq, rp, Rp);
      path_at(p, nj, -hh, qq, NULL);
      ref_fk(c, qq, rm, Rm);
      mmt(d, Rp[b], Rm[b]);
      rot_log(lg, d);
      for (int i = 0; i < 3; i++) {
        wref[i] += wt * lg[i] / (2 * hh);
      }
    }
    wr->w = fmax(wr->w, relerr(k0.w[b], wref, 3, 1e-3));
    richardson(fd, 3, km.w[b], kp.w[b], km2.w[b], kp2.w[b], h);
    wr->wd = fmax(wr->wd, relerr(k0.wd[b], fd, 3, 1e-3));
    richardson(fd, 9, km.I[b], kp.I[b], km2.I[b], kp2.I[b], h);
    // a sphere's I_dot is zero: measure against |I| x 1 rad/s where the rate itself is tiny
    wr->Idot = fmax(wr->Idot, relerr(k0.I_dot[b], fd, 9, fmax(norm(k0.I[b], 9), 1e-12)));
  }
}

/* cd, cdd, J_c_dot, h_rel, h_rel_dot against central differences at 50 random samples */
static void test_rates(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  worst_t wr = {0};
  const double h = FD_H;
  for (int n = 0; n < 50; n++) {
    path_t p;
    path_random(g, c, &p);
    check_body_rates(v, &p, &wr);

    hx_massprops m0, mm_, mp_, mm2, mp2;
    code_mp(c, &p, 0.0, &m0);
    code_mp(c, &p, -h, &mm_);
    code_mp(c, &p, h, &mp_);
    code_mp(c, &p, -0.5 * h, &mm2);
    code_mp(c, &p, 0.5 * h, &mp2);

    double fd[9];
    richardson(fd, 3, mm_.c, mp_.c, mm2.c, mp2.c, h);
    wr.cd = fmax(wr.cd, relerr(m0.cd, fd, 3, 1e-9));
    richardson(fd, 3, mm_.cd, mp_.cd, mm2.cd, mp2.cd, h);
    wr.cdd = fmax(wr.cdd, relerr(m0.cdd, fd, 3, 1e-9));
    // cdd also from second differences of positions alone
    for (int i = 0; i < 3; i++) {
      double d1 = (mp_.c[i] - 2 * m0.c[i] + mm_.c[i]) / (h * h);
      double d2 = (mp2.c[i] - 2 * m0.c[i] + mm2.c[i]) / (0.25 * h * h);
      fd[i] = (4 * d2 - d1) / 3;
    }
    wr.cdd2 = fmax(wr.cdd2, relerr(m0.cdd, fd, 3, 1e-9));
    richardson(fd, 9, mm_.J_c, mp_.J_c, mm2.J_c, mp2.J_c, h);
    wr.Jcd = fmax(wr.Jcd, relerr(m0.J_c_dot, fd, 9, 1e-9));
    richardson(fd, 3, mm_.h_rel, mp_.h_rel, mm2.h_rel, mp2.h_rel, h);
    wr.hd_code = fmax(wr.hd_code, relerr(m0.h_rel_dot, fd, 3, 1e-9));

    // h_rel and its rate from the independent momenta
    double hr[5][3], ho[3], lin[3], ts[5] = {0.0, -h, h, -0.5 * h, 0.5 * h};
    for (int s = 0; s < 5; s++) {
      ref_momenta(v, &p, ts[s], hr[s], ho, lin);
    }
    wr.h = fmax(wr.h, relerr(m0.h_rel, hr[0], 3, 1e-9));
    richardson(fd, 3, hr[1], hr[2], hr[3], hr[4], h);
    wr.hd = fmax(wr.hd, relerr(m0.h_rel_dot, fd, 3, 1e-9));

    // the airframe's share -M c x cd must be in h_rel: without it the error is large
    if (n == 0) {
      double cxcd[3], without[3];
      hx_v3_cross(cxcd, m0.c, m0.cd);
      hx_v3_addscl(without, m0.h_rel, cxcd, c->airframe_mass);
      printf("h_rel without the airframe term would be off by %.1f%%\n",
             100 * relerr(without, hr[0], 3, 1e-9));
    }
  }
  printf("body kinematics vs differences (50 samples): rd %.2e, rdd %.2e, w %.2e, wd %.2e, "
         "I_dot %.2e\n", wr.rd, wr.rdd, wr.w, wr.wd, wr.Idot);
  printf("mass-property rates vs differences (50 samples, h = %g, Richardson): cd %.2e, cdd %.2e "
         "(from c: %.2e), J_c_dot %.2e\n", h, wr.cd, wr.cdd, wr.cdd2, wr.Jcd);
  printf("h_rel vs pose differences %.2e, h_rel_dot vs their differences %.2e, "
         "vs differences of code h_rel %.2e\n", wr.h, wr.hd, wr.hd_code);
  CHECK(wr.rd < 1e-6);
  CHECK(wr.rdd < 1e-6);
  CHECK(wr.w < 1e-6);
  CHECK(wr.wd < 1e-6);
  CHECK(wr.Idot < 1e-6);
  CHECK(wr.cd < 1e-6);
  CHECK(wr.cdd < 1e-6);
  CHECK(wr.cdd2 < 1e-6);
  CHECK(wr.Jcd < 1e-6);
  CHECK(wr.h < 1e-6);
  CHECK(wr.hd < 1e-6);
  CHECK(wr.hd_code < 1e-6);
}

/* hx_arm_massprops is kinematics then massprops_kin; NULL rates are zero rates */
static void test_consistency(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  path_t p;
  path_random(g, c, &p);
  hx_arm_kin kin;
  hx_massprops a, b;
  hx_arm_kinematics(c, p.q0, p.qd, p.qdd, &kin);
  hx_arm_massprops_kin(c, &kin, &a);
  hx_arm_massprops(c, p.q0, p.qd, p.qdd, &b);
  CHECK(memcmp(&a, &b, sizeof(a)) == 0);

  double zero[HX_MAX_JOINTS] = {0};
  hx_arm_massprops(c, p.q0, zero, zero, &a);
  hx_arm_massprops(c, p.q0, NULL, NULL, &b);
  CHECK(memcmp(&a, &b, sizeof(a)) == 0);
  CHECK(norm(b.cd, 3) == 0.0 && norm(b.h_rel, 3) == 0.0 && norm(b.J_c_dot, 9) == 0.0);

  // no arm at all: the airframe alone
  hx_arm_cfg bare = *c;
  bare.n_joints = 0;
  bare.n_bodies = 0;
  hx_arm_massprops(&bare, NULL, NULL, NULL, &a);
  CHECK(a.mass == c->airframe_mass);
  CHECK(norm(a.c, 3) == 0.0);
  CHECK(memcmp(a.J_c, c->airframe_inertia, sizeof(a.J_c)) == 0);
}

//---------------------------------- 3. the disturbance wrench -------------------------------------

/* airframe held still: the wrench is the weight less the rates of the arm's momenta */
static void test_wrench_still_airframe(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  const double h = FD_H;
  double worst_f = 0.0, worst_m = 0.0, worst_fd = 0.0, worst_md = 0.0;
  double aog[3] = {0, 0, -G_ACC}, zero[3] = {0};
  for (int n = 0; n < 50; n++) {
    path_t p;
    path_random(g, c, &p);
    hx_arm_kin kin;
    hx_arm_kinematics(c, p.q0, p.qd, p.qdd, &kin);
    double F[3], Mo[3];
    hx_arm_wrench(c, &kin, aog, zero, zero, F, Mo);

    double hr[4][3], ho[4][3], lin[4][3], ts[4] = {-h, h, -0.5 * h, 0.5 * h};
    for (int s = 0; s < 4; s++) {
      ref_momenta(v, &p, ts[s], hr[s], ho[s], lin[s]);
    }
    double pdot[3], hdot[3];
    richardson(pdot, 3, lin[0], lin[1], lin[2], lin[3], h);
    richardson(hdot, 3, ho[0], ho[1], ho[2], ho[3], h);

    // weight and its moment about O, from the test's own poses
    double r[HX_MAX_BODIES][3], R[HX_MAX_BODIES][9], W[3] = {0}, MW[3] = {0};
    ref_fk(c, p.q0, r, R);
    for (int b = 0; b < c->n_bodies; b++) {
      double wb[3] = {0, 0, c->body[b].mass * G_ACC}, x[3];
      cross(x, r[b], wb);
      for (int i = 0; i < 3; i++) {
        W[i] += wb[i];
        MW[i] += x[i];
      }
    }
    double Fref[3], Mref[3], Fdyn[3], Mdyn[3], mpdot[3], mhdot[3];
    for (int i = 0; i < 3; i++) {
      Fref[i] = W[i] - pdot[i];
      Mref[i] = MW[i] - hdot[i];
      Fdyn[i] = F[i] - W[i];
      Mdyn[i] = Mo[i] - MW[i];
      mpdot[i] = -pdot[i];
      mhdot[i] = -hdot[i];
    }
    worst_f = fmax(worst_f, relerr(F, Fref, 3, 1e-9));
    worst_m = fmax(worst_m, relerr(Mo, Mref, 3, 1e-9));
    // the dynamic part alone, far smaller than the weight, to the same relative accuracy
    worst_fd = fmax(worst_fd, relerr(Fdyn, mpdot, 3, 1e-9));
    worst_md = fmax(worst_md, relerr(Mdyn, mhdot, 3, 1e-9));
  }
  printf("wrench, airframe still (50 samples): F %.2e, M %.2e; dynamic parts alone: "
         "F - W %.2e, M - M_W %.2e\n", worst_f, worst_m, worst_fd, worst_md);
  CHECK(worst_f < 1e-6);
  CHECK(worst_m < 1e-6);
  CHECK(worst_fd < 1e-6);
  CHECK(worst_md < 1e-6);
}

/* arm still, airframe hovering: exactly the weight and its moment */
static void test_wrench_still_arm(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  double aog[3] = {0, 0, -G_ACC}, zero[3] = {0};
  double worst_f = 0.0, worst_m = 0.0;
  for (int n = 0; n < 10; n++) {
    path_t p;
    path_random(g, c, &p);
    hx_arm_kin kin;
    hx_arm_kinematics(c, p.q0, NULL, NULL, &kin);
    double F[3], Mo[3], W[3] = {0}, MW[3] = {0};
    hx_arm_wrench(c, &kin, aog, zero, zero, F, Mo);
    double r[HX_MAX_BODIES][3], R[HX_MAX_BODIES][9];
    ref_fk(c, p.q0, r, R);
    for (int b = 0; b < c->n_bodies; b++) {
      double wb[3] = {0, 0, c->body[b].mass * G_ACC}, x[3];
      cross(x, r[b], wb);
      for (int i = 0; i < 3; i++) {
        W[i] += wb[i];
        MW[i] += x[i];
      }
    }
    worst_f = fmax(worst_f, relerr(F, W, 3, 1.0));
    worst_m = fmax(worst_m, relerr(Mo, MW, 3, 1.0));
    CHECK(F[0] == 0.0 && F[1] == 0.0);
  }
  printf("wrench, arm still: |F - W| / |W| %.2e, |M - r x W| / |r x W| %.2e\n", worst_f, worst_m);
  CHECK(worst_f < 1e-14);
  CHECK(worst_m < 1e-13);
}

/* airframe attitude from Euler angles moving quadratically, and its position */
typedef struct {
  double e0[3], de[3], dde[3];   /* rad, rad/s, rad/s^2 */
  double p0[3], v0[3], a0[3];    /* m, m/s, m/s^2 in W */
} air_path_t;

/* airframe rotation and origin at t */
static void air_at(const air_path_t *a, double t, double R[9], double p[3])
{
  double e[3];
  for (int i = 0; i < 3; i++) {
    e[i] = a->e0[i] + a->de[i] * t + 0.5 * a->dde[i] * t * t;
    p[i] = a->p0[i] + a->v0[i] * t + 0.5 * a->a0[i] * t * t;
  }
  double rx[9], ry[9], rz[9], t9[9], ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  rodrigues(rx, ex, e[0]);
  rodrigues(ry, ey, e[1]);
  rodrigues(rz, ez, e[2]);
  mm(t9, ry, rx);
  mm(R, rz, t9);
}

/* body rate (in B) of the airframe at t: log(R(t-h)^T R(t+h)) / 2h, even in h, Richardson */
static void air_rate(const air_path_t *a, double t, double w[3])
{
  w[0] = w[1] = w[2] = 0.0;
  for (int level = 0; level < 2; level++) {
    double h = level == 0 ? FD_H : 0.5 * FD_H, wt = level == 0 ? -1.0 / 3.0 : 4.0 / 3.0;
    double Rp[9], Rm[9], p[3], rt[9], d[9], lg[3];
    air_at(a, t + h, Rp, p);
    air_at(a, t - h, Rm, p);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        rt[3*i+j] = Rm[3*j+i];
    mm(d, rt, Rp);
    rot_log(lg, d);
    for (int i = 0; i < 3; i++) {
      w[i] += wt * lg[i] / (2 * h);
    }
  }
}

/* world CG positions of the arm bodies at t and (if spin) the sum of their own spins, world frame */
static void world_state(const vehicle_t *v, const path_t *p, const air_path_t *a, double t,
                        double x[][3], double spin[3])
{
  const hx_arm_cfg *c = &v->cfg;
  double q[HX_MAX_JOINTS], r[HX_MAX_BODIES][3], R[HX_MAX_BODIES][9], RB[9], pO[3];
  path_at(p, c->n_joints, t, q, NULL);
  ref_fk(c, q, r, R);
  air_at(a, t, RB, pO);
  for (int b = 0; b < c->n_bodies; b++) {
    double y[3];
    mv(y, RB, r[b]);
    for (int i = 0; i < 3; i++) {
      x[b][i] = pO[i] + y[i];
    }
  }
  if (!spin) {
    return;
  }
  // spin: J_world Omega_world per body, Omega from the world orientations at t +- h, h/2
  double Om[HX_MAX_BODIES][3] = {{0}};
  for (int level = 0; level < 2; level++) {
    double h = level == 0 ? FD_H : 0.5 * FD_H, wt = level == 0 ? -1.0 / 3.0 : 4.0 / 3.0;
    double rp[HX_MAX_BODIES][3], Rp[HX_MAX_BODIES][9], rm[HX_MAX_BODIES][3], Rm[HX_MAX_BODIES][9];
    double RBp[9], RBm[9], pp[3];
    path_at(p, c->n_joints, t + h, q, NULL);
    ref_fk(c, q, rp, Rp);
    air_at(a, t + h, RBp, pp);
    path_at(p, c->n_joints, t - h, q, NULL);
    ref_fk(c, q, rm, Rm);
    air_at(a, t - h, RBm, pp);
    for (int b = 0; b < c->n_bodies; b++) {
      double Qp[9], Qm[9], d[9], lg[3];
      mm(Qp, RBp, Rp[b]);
      mm(Qm, RBm, Rm[b]);
      mmt(d, Qp, Qm);
      rot_log(lg, d);
      for (int i = 0; i < 3; i++) {
        Om[b][i] += wt * lg[i] / (2 * h);
      }
    }
  }
  spin[0] = spin[1] = spin[2] = 0.0;
  for (int b = 0; b < c->n_bodies; b++) {
    double Q[9], t9[9], Jw[9], s[3];
    mm(Q, RB, R[b]);
    mm(t9, Q, v->J_loc[b]);
    mmt(Jw, t9, Q);
    mv(s, Jw, Om[b]);
    for (int i = 0; i < 3; i++) {
      spin[i] += s[i];
    }
  }
}

/* airframe accelerating and turning: Newton-Euler in the world frame, turned into B */
static void test_wrench_moving(const vehicle_t *v, rng_t *g)
{
  const hx_arm_cfg *c = &v->cfg;
  const double h = FD_H;
  double worst_f = 0.0, worst_m = 0.0;
  for (int n = 0; n < 50; n++) {
    path_t p;
    path_random(g, c, &p);
    air_path_t a;
    for (int i = 0; i < 3; i++) {
      a.e0[i] = urand(g, -1, 1);
      a.de[i] = urand(g, -2, 2);
      a.dde[i] = urand(g, -4, 4);
      a.p0[i] = urand(g, -1, 1);
      a.v0[i] = urand(g, -3, 3);
      a.a0[i] = urand(g, -6, 6);
    }

    // the code's inputs: specific force of O in B, body rate and its rate
    double RB[9], pO[3], w[3], wd[3], aog[3], aw[3];
    air_at(&a, 0.0, RB, pO);
    air_rate(&a, 0.0, w);
    double wp[3], wm[3], wp2[3], wm2[3];
    air_rate(&a, h, wp);
    air_rate(&a, -h, wm);
    air_rate(&a, 0.5 * h, wp2);
    air_rate(&a, -0.5 * h, wm2);
    richardson(wd, 3, wm, wp, wm2, wp2, h);
    for (int i = 0; i < 3; i++) {
      aw[i] = a.a0[i];
    }
    aw[2] -= G_ACC;
    for (int i = 0; i < 3; i++) {
      aog[i] = RB[i] * aw[0] + RB[3+i] * aw[1] + RB[6+i] * aw[2];
    }
    hx_arm_kin kin;
    hx_arm_kinematics(c, p.q0, p.qd, p.qdd, &kin);
    double F[3], Mo[3];
    hx_arm_wrench(c, &kin, aog, w, wd, F, Mo);

    // reference: accelerations of each body CG by second differences of world positions
    double x0[HX_MAX_BODIES][3], xs[4][HX_MAX_BODIES][3], sp[4][3], ts[4] = {-h, h, -0.5 * h, 0.5 * h};
    world_state(v, &p, &a, 0.0, x0, NULL);
    for (int s = 0; s < 4; s++) {
      world_state(v, &p, &a, ts[s], xs[s], sp[s]);
    }
    double spin_dot[3], Fw[3] = {0}, Mw[3] = {0};
    richardson(spin_dot, 3, sp[0], sp[1], sp[2], sp[3], h);
    for (int b = 0; b < c->n_bodies; b++) {
      double m = c->body[b].mass, f[3], arm[3], mom[3];
      for (int i = 0; i < 3; i++) {
        double d1 = (xs[1][b][i] - 2 * x0[b][i] + xs[0][b][i]) / (h * h);
        double d2 = (xs[3][b][i] - 2 * x0[b][i] + xs[2][b][i]) / (0.25 * h * h);
        double acc = (4 * d2 - d1) / 3;
        f[i] = m * ((i == 2 ? G_ACC : 0.0) - acc);
        arm[i] = x0[b][i] - pO[i];
        Fw[i] += f[i];
      }
      cross(mom, arm, f);
      for (int i = 0; i < 3; i++) {
        Mw[i] += mom[i];
      }
    }
    double Fref[3], Mref[3];
    for (int i = 0; i < 3; i++) {
      Mw[i] -= spin_dot[i];
    }
    for (int i = 0; i < 3; i++) {
      Fref[i] = RB[i] * Fw[0] + RB[3+i] * Fw[1] + RB[6+i] * Fw[2];
      Mref[i] = RB[i] * Mw[0] + RB[3+i] * Mw[1] + RB[6+i] * Mw[2];
    }
    worst_f = fmax(worst_f, relerr(F, Fref, 3, 1e-9));
    worst_m = fmax(worst_m, relerr(Mo, Mref, 3, 1e-9));
  }
  printf("wrench, airframe accelerating and turning (50 samples): F %.2e, M %.2e\n",
         worst_f, worst_m);
  CHECK(worst_f < 1e-6);
  CHECK(worst_m < 1e-6);
}

/* run every check; exit code 0 when all pass */
/* a quintic's value, rate and acceleration at t */
static void quintic(const double c[6], double t, double *y, double *yd, double *ydd)
{
  *y = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  *yd = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
  *ydd = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
}

/* the motion over a step is the quintic Hermite of its ends: a quintic motion is reproduced
 * exactly (angle, rate and acceleration) anywhere in the step, and the ends come back bit for
 * bit; a sine is matched to O(h^6), O(h^5), O(h^4) (the errors fall 64, 32, 16 times when the
 * step halves) */
static void test_motion_interp(void)
{
  const double c[3][6] = {{0.3, -1.2, 0.7, 2.1, -4.0, 3.3}, {-1.0, 0.4, -2.2, 0.9, 1.5, -0.8},
                          {2.0, 0.0, 0.5, -3.0, 0.2, 6.0}};
  double t0 = 0.4, h = 0.05, worst = 0;
  hx_arm_motion m;
  memset(&m, 0, sizeof(m));
  for (int j = 0; j < 3; j++) {
    quintic(c[j], t0, &m.q0[j], &m.qd0[j], &m.qdd0[j]);
    quintic(c[j], t0 + h, &m.q1[j], &m.qd1[j], &m.qdd1[j]);
  }
  for (int i = 0; i <= 20; i++) {
    double s = i / 20.0, q[3], qd[3], qdd[3];
    hx_arm_motion_at(&m, 3, h, s, q, qd, qdd);
    for (int j = 0; j < 3; j++) {
      double y, yd, ydd;
      quintic(c[j], t0 + s * h, &y, &yd, &ydd);
      worst = fmax(worst, fmax(fabs(q[j] - y), fmax(fabs(qd[j] - yd) * h, fabs(qdd[j] - ydd) * h * h)));
      if (i == 0)
        CHECK(q[j] == m.q0[j] && qd[j] == m.qd0[j] && qdd[j] == m.qdd0[j]);
      if (i == 20)
        CHECK(q[j] == m.q1[j] && qd[j] == m.qd1[j] && qdd[j] == m.qdd1[j]);
    }
  }
  printf("motion interpolation of a quintic: worst error %.2e (rates and accelerations scaled by h, h^2)\n",
         worst);
  CHECK(worst < 1e-14);

  double err[2][3];
  for (int r = 0; r < 2; r++) {
    double hh = r ? 0.01 : 0.02, w = 3.0, q, qd, qdd;
    memset(&m, 0, sizeof(m));
    m.q0[0] = sin(w * t0), m.qd0[0] = w * cos(w * t0), m.qdd0[0] = -w * w * sin(w * t0);
    m.q1[0] = sin(w * (t0 + hh)), m.qd1[0] = w * cos(w * (t0 + hh));
    m.qdd1[0] = -w * w * sin(w * (t0 + hh));
    err[r][0] = err[r][1] = err[r][2] = 0;
    for (int i = 1; i < 20; i++) {
      double t = t0 + hh * i / 20.0;
      hx_arm_motion_at(&m, 1, hh, i / 20.0, &q, &qd, &qdd);
      err[r][0] = fmax(err[r][0], fabs(q - sin(w * t)));
      err[r][1] = fmax(err[r][1], fabs(qd - w * cos(w * t)));
      err[r][2] = fmax(err[r][2], fabs(qdd + w * w * sin(w * t)));
    }
  }
  printf("motion interpolation of a sine, h halved: errors fall x%.1f (angle), x%.1f (rate), "
         "x%.1f (acceleration)\n", err[0][0] / err[1][0], err[0][1] / err[1][1],
         err[0][2] / err[1][2]);
  CHECK(err[0][0] / err[1][0] > 50);
  CHECK(err[0][1] / err[1][1] > 25);
  CHECK(err[0][2] / err[1][2] > 13);
}

int main(void)
{
  rng_t g = {0x2545F4914F6CDD1DULL};
  vehicle_t *v = malloc(sizeof(*v));
  vehicle_make(v, &g);
  test_inertia(v, &g);
  test_consistency(v, &g);
  test_rates(v, &g);
  test_wrench_still_arm(v, &g);
  test_wrench_still_airframe(v, &g);
  test_wrench_moving(v, &g);
  test_motion_interp();
  vehicle_free(v);
  free(v);
  return hx_check_done();
}
