/* test_math: vectors, matrices and quaternions of hx_math.
 *
 * Conventions are checked against independent constructions: Euler angles
 * against products of elementary rotations, the quaternion matrix against the
 * Euler matrix, hx_q_deriv against a finite difference of a quaternion whose
 * body rate is known in closed form.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "hx_check.h"
#include "hx_math.h"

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

/* largest |a_i - b_i| over n entries */
static double maxdiff(const double *a, const double *b, int n)
{
  double d = 0.0;
  for (int i = 0; i < n; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
  }
  return d;
}

/* elementary rotation about axis 0, 1 or 2, written out by hand */
static void elem_rot(double r[9], int axis, double a)
{
  double c = cos(a), s = sin(a);
  hx_m3_eye(r);
  int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r[3*i+i] = c;  r[3*i+j] = -s;
  r[3*j+i] = s;  r[3*j+j] = c;
}

/* scalar helpers, vector and matrix basics against hand-computed values */
static void test_basics(void)
{
  CHECK_NEAR(hx_deg2rad(180.0), HX_PI, 1e-15);
  CHECK_NEAR(hx_rad2deg(HX_PI / 2.0), 90.0, 1e-13);

  double a[3] = {1, 2, 3}, b[3] = {-4, 5, 0.5}, r[3], e[3];
  hx_v3_cross(r, a, b);
  e[0] = 2 * 0.5 - 3 * 5; e[1] = 3 * -4 - 1 * 0.5; e[2] = 1 * 5 - 2 * -4;
  CHECK(maxdiff(r, e, 3) == 0.0);
  CHECK_NEAR(hx_v3_dot(a, b), -4 + 10 + 1.5, 0);
  CHECK_NEAR(hx_v3_norm(a), sqrt(14.0), 1e-15);
  hx_v3_addscl(r, a, b, 2.0);
  CHECK(r[0] == -7 && r[1] == 12 && r[2] == 4);

  // skew: [a]x b = a x b
  double s[9], sb[3];
  hx_m3_skew(s, a);
  hx_m3_mulv(sb, s, b);
  hx_v3_cross(r, a, b);
  CHECK(maxdiff(sb, r, 3) < 1e-15);

  // steiner: |a|^2 I - a a^T, so steiner(a) b = -a x (a x b)
  double st[9], ab[3], aab[3];
  hx_m3_steiner(st, a);
  hx_m3_mulv(sb, st, b);
  hx_v3_cross(ab, a, b);
  hx_v3_cross(aab, a, ab);
  hx_v3_scale(aab, aab, -1.0);
  CHECK(maxdiff(sb, aab, 3) < 1e-13);

  // mul, transpose, mulTv, det on a fixed matrix
  double m[9] = {2, -1, 0, 1, 3, 4, -2, 0.5, 1}, mt[9], v1[3], v2[3];
  hx_m3_transpose(mt, m);
  hx_m3_mulTv(v1, m, a);
  hx_m3_mulv(v2, mt, a);
  CHECK(maxdiff(v1, v2, 3) == 0.0);
  CHECK_NEAR(hx_m3_det(m), 2 * (3 - 2) + 1 * (1 + 8) + 0, 1e-14);
  CHECK_NEAR(hx_m3_asymmetry(m), 3.5 / 4.0, 1e-15);
  double sym[9] = {1, 2, 3, 2, 5, 6, 3, 6, 9};
  CHECK(hx_m3_asymmetry(sym) == 0.0);
}

/* Euler matrix is Rz Ry Rx; the quaternion matrix agrees; Euler round trips */
static void test_euler(rng_t *g)
{
  double worst_m = 0.0, worst_q = 0.0, worst_ang = 0.0, worst_lock = 0.0, worst_qq = 0.0;
  for (int n = 0; n < 2000; n++) {
    double roll = urand(g, -HX_PI, HX_PI), yaw = urand(g, -HX_PI, HX_PI);
    double pitch = urand(g, -HX_PI / 2, HX_PI / 2);
    // every 4th sample sits at or within 1e-9..1e-3 rad of +-90 deg pitch
    if (n % 4 == 0) {
      double off = (n % 16 == 0) ? 0.0 : pow(10.0, urand(g, -9.0, -3.0));
      pitch = (n % 8 == 0 ? 1.0 : -1.0) * (HX_PI / 2 - off);
    }

    double rx[9], ry[9], rz[9], t[9], ref[9], rm[9], rq[9], q[4], e[3];
    elem_rot(rx, 0, roll);
    elem_rot(ry, 1, pitch);
    elem_rot(rz, 2, yaw);
    hx_m3_mul(t, ry, rx);
    hx_m3_mul(ref, rz, t);
    hx_m3_from_euler(rm, roll, pitch, yaw);
    worst_m = fmax(worst_m, maxdiff(rm, ref, 9));

    hx_q_from_euler(q, roll, pitch, yaw);
    CHECK_NEAR(sqrt(q[0]*q[0] + q[1]*q[1] + q[2]*q[2] + q[3]*q[3]), 1.0, 1e-15);
    hx_q_to_m3(rq, q);
    worst_q = fmax(worst_q, maxdiff(rq, ref, 9));

    // the recovered angles give back the same rotation everywhere, gimbal lock included
    hx_q_to_euler(e, q);
    double re[9];
    hx_m3_from_euler(re, e[0], e[1], e[2]);
    worst_lock = fmax(worst_lock, maxdiff(re, ref, 9));
    CHECK(fabs(e[1]) <= HX_PI / 2);

    // quaternion -> angles -> quaternion gives q back up to its sign
    double q2[4];
    hx_q_from_euler(q2, e[0], e[1], e[2]);
    double sgn = q2[0] * q[0] + q2[1] * q[1] + q2[2] * q[2] + q2[3] * q[3] < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; i++) {
      worst_qq = fmax(worst_qq, fabs(sgn * q2[i] - q[i]));
    }

    // and so does an arbitrary unit quaternion, not made from angles
    double qa[4] = {urand(g, -1, 1), urand(g, -1, 1), urand(g, -1, 1), urand(g, -1, 1)};
    double ea[3];
    hx_q_normalize(qa);
    hx_q_to_euler(ea, qa);
    hx_q_from_euler(q2, ea[0], ea[1], ea[2]);
    sgn = q2[0] * qa[0] + q2[1] * qa[1] + q2[2] * qa[2] + q2[3] * qa[3] < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; i++) {
      worst_qq = fmax(worst_qq, fabs(sgn * q2[i] - qa[i]));
    }

    // away from the lock the angles themselves come back (error ~ 1e-16 / cos(pitch))
    if (cos(pitch) > 1e-3) {
      double d0 = remainder(e[0] - roll, 2 * HX_PI), d2 = remainder(e[2] - yaw, 2 * HX_PI);
      worst_ang = fmax(worst_ang, fmax(fabs(d0), fmax(fabs(e[1] - pitch), fabs(d2))) * cos(pitch));
    }
  }
  printf("euler: |R_euler - Rz Ry Rx| %.2e, |R(q) - R| %.2e, round trip of R %.2e, "
         "angles*cos(pitch) %.2e, q round trip %.2e\n", worst_m, worst_q, worst_lock, worst_ang,
         worst_qq);
  CHECK(worst_m < 1e-15);
  CHECK(worst_q < 1e-14);
  CHECK(worst_lock < 1e-14);
  CHECK(worst_ang < 1e-14);
  CHECK(worst_qq < 1e-14);

  // the exact lock: pitch +-90 deg, roll set to 0, yaw carrying roll -+ yaw
  double q[4], e[3];
  hx_q_from_euler(q, 0.3, HX_PI / 2, 0.5);
  hx_q_to_euler(e, q);
  CHECK_NEAR(e[1], HX_PI / 2, 1e-7);
  CHECK(e[0] == 0.0);
  CHECK_NEAR(e[2], 0.5 - 0.3, 1e-7);
  hx_q_from_euler(q, 0.3, -HX_PI / 2, 0.5);
  hx_q_to_euler(e, q);
  CHECK_NEAR(e[1], -HX_PI / 2, 1e-7);
  CHECK_NEAR(e[2], 0.5 + 0.3, 1e-7);

  // signs: a positive pitch noses up in FRD (body x gets a -z world component)
  double r[9];
  hx_m3_from_euler(r, 0, 0.1, 0);
  CHECK(r[6] < 0.0);
}

/* Rodrigues against Euler, against the axis-angle quaternion, and its own identities */
static void test_axis_angle(rng_t *g)
{
  double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  double worst = 0.0;
  for (int n = 0; n < 500; n++) {
    double roll = urand(g, -3, 3), pitch = urand(g, -1.5, 1.5), yaw = urand(g, -3, 3);
    double rx[9], ry[9], rz[9], t[9], r[9], re[9];
    hx_m3_axis_angle(rx, ex, roll);
    hx_m3_axis_angle(ry, ey, pitch);
    hx_m3_axis_angle(rz, ez, yaw);
    hx_m3_mul(t, ry, rx);
    hx_m3_mul(r, rz, t);
    hx_m3_from_euler(re, roll, pitch, yaw);
    worst = fmax(worst, maxdiff(r, re, 9));

    // general axis: R = R(q) with q = (cos a/2, sin a/2 u); R u = u; R(a) R(-a) = I
    double u[3] = {urand(g, -1, 1), urand(g, -1, 1), urand(g, -1, 1)}, a = urand(g, -4, 4);
    double nu = hx_v3_norm(u);
    hx_v3_scale(u, u, 1.0 / nu);
    double q[4] = {cos(a / 2), sin(a / 2) * u[0], sin(a / 2) * u[1], sin(a / 2) * u[2]};
    double rq[9], ra[9], rb[9], ru[3], id[9], eye[9];
    hx_q_to_m3(rq, q);
    hx_m3_axis_angle(ra, u, a);
    worst = fmax(worst, maxdiff(ra, rq, 9));
    hx_m3_mulv(ru, ra, u);
    worst = fmax(worst, maxdiff(ru, u, 3));
    hx_m3_axis_angle(rb, u, -a);
    hx_m3_mul(id, ra, rb);
    hx_m3_eye(eye);
    worst = fmax(worst, maxdiff(id, eye, 9));
    CHECK_NEAR(hx_m3_det(ra), 1.0, 1e-14);
  }
  printf("axis-angle: worst deviation %.2e\n", worst);
  CHECK(worst < 1e-14);
}

/* the quaternion product composes rotations: R(a (x) b) = R(a) R(b); normalise */
static void test_quat(rng_t *g)
{
  double worst = 0.0;
  for (int n = 0; n < 500; n++) {
    double a[4], b[4], ab[4], ra[9], rb[9], rab[9], rr[9];
    for (int i = 0; i < 4; i++) {
      a[i] = urand(g, -1, 1);
      b[i] = urand(g, -1, 1);
    }
    hx_q_normalize(a);
    hx_q_normalize(b);
    hx_q_mul(ab, a, b);
    hx_q_to_m3(ra, a);
    hx_q_to_m3(rb, b);
    hx_q_to_m3(rab, ab);
    hx_m3_mul(rr, ra, rb);
    worst = fmax(worst, maxdiff(rab, rr, 9));
  }
  printf("quaternion product: worst deviation %.2e\n", worst);
  CHECK(worst < 1e-14);

  double q[4] = {0, 3, 0, 4}, id[4];
  CHECK_NEAR(hx_q_normalize(q), 5.0, 1e-15);
  CHECK_NEAR(q[1], 0.6, 1e-16);
  hx_q_identity(id);
  CHECK(id[0] == 1 && id[1] == 0 && id[2] == 0 && id[3] == 0);
}

/* inverse of random matrices, a singular one refused */
static void test_inverse(rng_t *g)
{
  double worst = 0.0;
  for (int n = 0; n < 500; n++) {
    double a[9], ai[9], p[9], eye[9];
    for (int i = 0; i < 9; i++) {
      a[i] = urand(g, -1, 1);
    }
    // skip the rare badly conditioned draw: the check is of the algebra, not conditioning
    if (fabs(hx_m3_det(a)) < 0.05) {
      continue;
    }
    CHECK(hx_m3_inv(ai, a) == 0);
    hx_m3_mul(p, a, ai);
    hx_m3_eye(eye);
    worst = fmax(worst, maxdiff(p, eye, 9));
    // in place
    double b[9];
    hx_m3_copy(b, a);
    CHECK(hx_m3_inv(b, b) == 0);
    CHECK(maxdiff(b, ai, 9) == 0.0);
  }
  printf("inverse: worst |A A^-1 - I| %.2e\n", worst);
  CHECK(worst < 1e-12);

  double sing[9] = {1, 2, 3, 2, 4, 6, 0, 1, 1}, r[9];
  CHECK(hx_m3_inv(r, sing) == -1);
  double zero[9] = {0};
  CHECK(hx_m3_inv(r, zero) == -1);
}

/* SPD check and Cholesky solve against the inverse */
static void test_spd(rng_t *g)
{
  double worst = 0.0;
  for (int n = 0; n < 500; n++) {
    double b[9], bt[9], a[9], rhs[3], x[3], ai[9], xr[3];
    for (int i = 0; i < 9; i++) {
      b[i] = urand(g, -1, 1);
    }
    hx_m3_transpose(bt, b);
    hx_m3_mul(a, b, bt);
    a[0] += 0.1; a[4] += 0.1; a[8] += 0.1;
    CHECK(hx_m3_is_spd(a));
    for (int i = 0; i < 3; i++) {
      rhs[i] = urand(g, -1, 1);
    }
    CHECK(hx_m3_solve_spd(x, a, rhs) == 0);
    hx_m3_inv(ai, a);
    hx_m3_mulv(xr, ai, rhs);
    worst = fmax(worst, maxdiff(x, xr, 3) / fmax(1.0, hx_v3_norm(xr)));

    // in place, x aliasing b
    double y[3] = {rhs[0], rhs[1], rhs[2]};
    CHECK(hx_m3_solve_spd(y, a, y) == 0);
    CHECK(maxdiff(y, x, 3) == 0.0);

    // -a is negative definite; a with one eigenvalue pushed negative is indefinite
    double na[9];
    hx_m3_scale(na, a, -1.0);
    CHECK(!hx_m3_is_spd(na));
    CHECK(hx_m3_solve_spd(x, na, rhs) == -1);
  }
  printf("spd solve: worst relative deviation from A^-1 b %.2e\n", worst);
  CHECK(worst < 1e-10);

  double indef[9] = {2, 0, 0, 0, 1, 0, 0, 0, -1e-9}, x[3], b[3] = {1, 1, 1};
  CHECK(!hx_m3_is_spd(indef));
  CHECK(hx_m3_solve_spd(x, indef, b) == -1);
  // det > 0 and a_00 > 0, but the 2x2 minor is negative: needs every leading minor
  double twoneg[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  CHECK(!hx_m3_is_spd(twoneg));
  CHECK(hx_m3_solve_spd(x, twoneg, b) == -1);
  double semi[9] = {1, 1, 0, 1, 1, 0, 0, 0, 1};
  CHECK(!hx_m3_is_spd(semi));
  double pd[9] = {4, 1, 0, 1, 3, 0.5, 0, 0.5, 2};
  CHECK(hx_m3_is_spd(pd));
}

/* eigenvalues of R D R^T are D's, sorted, for random rotations, also with repeated ones */
static void test_sym_eigenvalues(rng_t *g)
{
  double worst = 0.0;
  for (int n = 0; n < 2000; n++) {
    double d[3] = {urand(g, 0.1, 5), urand(g, 0.1, 5), urand(g, 0.1, 5)};
    if (n % 4 == 1) {
      d[1] = d[0];   /* a double eigenvalue */
    }
    if (n % 4 == 2) {
      d[2] = d[1] = d[0];   /* a triple one: a multiple of I */
    }
    double dm[9] = {d[0], 0, 0, 0, d[1], 0, 0, 0, d[2]}, r[9], a[9], ev[3];
    hx_m3_from_euler(r, urand(g, -3, 3), urand(g, -1.5, 1.5), urand(g, -3, 3));
    hx_m3_rotate(a, r, dm);
    hx_m3_sym_eigenvalues(a, ev);
    double lo = fmin(d[0], fmin(d[1], d[2])), hi = fmax(d[0], fmax(d[1], d[2]));
    double want[3] = {lo, d[0] + d[1] + d[2] - lo - hi, hi};
    worst = fmax(worst, maxdiff(ev, want, 3) / hi);
    CHECK(ev[0] <= ev[1] && ev[1] <= ev[2]);
  }
  printf("symmetric eigenvalues: worst relative deviation %.2e\n", worst);
  CHECK(worst < 1e-7);   /* near repeated eigenvalues acos loses half the digits */
  double diag[9] = {3, 0, 0, 0, 1, 0, 0, 0, 2}, ev[3];
  hx_m3_sym_eigenvalues(diag, ev);
  CHECK(ev[0] == 1 && ev[1] == 2 && ev[2] == 3);
}

/* body rate of ZYX Euler angles with rates (droll, dpitch, dyaw), in body axes */
static void euler_body_rate(double w[3], const double e[3], const double de[3])
{
  double sf = sin(e[0]), cf = cos(e[0]), st = sin(e[1]), ct = cos(e[1]);
  w[0] = de[0] - de[2] * st;
  w[1] = de[1] * cf + de[2] * ct * sf;
  w[2] = -de[1] * sf + de[2] * ct * cf;
}

/* hx_q_deriv against central differences of a quaternion with a known body rate */
static void test_qderiv(rng_t *g)
{
  const double h = 1e-4;
  double worst = 0.0;
  for (int n = 0; n < 200; n++) {
    // constant body rate: q(t) = q0 (x) (cos(|w|t/2), sin(|w|t/2) w/|w|)
    double q0[4], w[3];
    for (int i = 0; i < 4; i++) {
      q0[i] = urand(g, -1, 1);
    }
    hx_q_normalize(q0);
    for (int i = 0; i < 3; i++) {
      w[i] = urand(g, -3, 3);
    }
    double t = urand(g, -1, 1), qt[3][4], nw = hx_v3_norm(w);
    for (int k = 0; k < 3; k++) {
      double tk = t + (k - 1) * h, a = 0.5 * nw * tk;
      double e[4] = {cos(a), sin(a) * w[0] / nw, sin(a) * w[1] / nw, sin(a) * w[2] / nw};
      hx_q_mul(qt[k], q0, e);
    }
    double qd[4], fd[4];
    hx_q_deriv(qd, qt[1], w);
    for (int i = 0; i < 4; i++) {
      fd[i] = (qt[2][i] - qt[0][i]) / (2 * h);
    }
    worst = fmax(worst, maxdiff(qd, fd, 4) / (0.5 * nw));

    // time-varying body rate: Euler angles moving, w from the Euler rate relation
    double e0[3] = {urand(g, -3, 3), urand(g, -1.4, 1.4), urand(g, -3, 3)};
    double de[3] = {urand(g, -2, 2), urand(g, -2, 2), urand(g, -2, 2)};
    double dde[3] = {urand(g, -2, 2), urand(g, -2, 2), urand(g, -2, 2)};
    double qe[3][4];
    for (int k = 0; k < 3; k++) {
      double tk = (k - 1) * h, ek[3];
      for (int i = 0; i < 3; i++) {
        ek[i] = e0[i] + de[i] * tk + 0.5 * dde[i] * tk * tk;
      }
      hx_q_from_euler(qe[k], ek[0], ek[1], ek[2]);
    }
    double wb[3];
    euler_body_rate(wb, e0, de);
    hx_q_deriv(qd, qe[1], wb);
    for (int i = 0; i < 4; i++) {
      fd[i] = (qe[2][i] - qe[0][i]) / (2 * h);
    }
    worst = fmax(worst, maxdiff(qd, fd, 4) / fmax(0.5 * hx_v3_norm(wb), 1e-3));

    // in place
    double qq[4] = {qe[1][0], qe[1][1], qe[1][2], qe[1][3]};
    hx_q_deriv(qq, qq, wb);
    double qref[4];
    hx_q_deriv(qref, qe[1], wb);
    CHECK(maxdiff(qq, qref, 4) == 0.0);
  }
  printf("q_deriv vs central difference (h = %g): worst relative error %.2e\n", h, worst);
  CHECK(worst < 1e-6);
}

/* hx_m3_rotate is R A R^T */
static void test_rotate(rng_t *g)
{
  double r[9], a[9], res[9], rt[9], t[9], ref[9];
  double u[3] = {urand(g, -1, 1), urand(g, -1, 1), urand(g, -1, 1)};
  hx_m3_axis_angle(r, u, 1.234);
  for (int i = 0; i < 9; i++) {
    a[i] = urand(g, -1, 1);
  }
  hx_m3_rotate(res, r, a);
  hx_m3_transpose(rt, r);
  hx_m3_mul(t, a, rt);
  hx_m3_mul(ref, r, t);
  CHECK(maxdiff(res, ref, 9) < 1e-15);
}

/* run every check; exit code 0 when all pass */
int main(void)
{
  rng_t g = {0x9E3779B97F4A7C15ULL};
  test_basics();
  test_euler(&g);
  test_axis_angle(&g);
  test_quat(&g);
  test_inverse(&g);
  test_spd(&g);
  test_sym_eigenvalues(&g);
  test_qderiv(&g);
  test_rotate(&g);
  return hx_check_done();
}
