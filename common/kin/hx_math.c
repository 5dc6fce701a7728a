/* hx_math: 3-vectors, 3x3 matrices and unit quaternions (see hx_math.h). */
#include "hx_math.h"

#include <math.h>
#include <string.h>

/* below this |cos(pitch)| the ZYX angles are at gimbal lock: roll is set to 0 */
#define HX_GIMBAL_EPS 1e-12

//---------------------------------- scalars -------------------------------------------------------

/* degrees to radians */
double hx_deg2rad(double deg)
{
  return deg * (HX_PI / 180.0);
}

/* radians to degrees */
double hx_rad2deg(double rad)
{
  return rad * (180.0 / HX_PI);
}

//---------------------------------- 3-vectors -----------------------------------------------------

/* res = 0 */
void hx_v3_zero(double res[3])
{
  res[0] = res[1] = res[2] = 0.0;
}

/* res = a */
void hx_v3_copy(double res[3], const double a[3])
{
  res[0] = a[0];
  res[1] = a[1];
  res[2] = a[2];
}

/* res = a + b */
void hx_v3_add(double res[3], const double a[3], const double b[3])
{
  res[0] = a[0] + b[0];
  res[1] = a[1] + b[1];
  res[2] = a[2] + b[2];
}

/* res = a - b */
void hx_v3_sub(double res[3], const double a[3], const double b[3])
{
  res[0] = a[0] - b[0];
  res[1] = a[1] - b[1];
  res[2] = a[2] - b[2];
}

/* res = s * a */
void hx_v3_scale(double res[3], const double a[3], double s)
{
  res[0] = s * a[0];
  res[1] = s * a[1];
  res[2] = s * a[2];
}

/* res = a + s * b */
void hx_v3_addscl(double res[3], const double a[3], const double b[3], double s)
{
  res[0] = a[0] + s * b[0];
  res[1] = a[1] + s * b[1];
  res[2] = a[2] + s * b[2];
}

/* a . b */
double hx_v3_dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* res = a x b (res must not alias a or b) */
void hx_v3_cross(double res[3], const double a[3], const double b[3])
{
  res[0] = a[1] * b[2] - a[2] * b[1];
  res[1] = a[2] * b[0] - a[0] * b[2];
  res[2] = a[0] * b[1] - a[1] * b[0];
}

/* |a| */
double hx_v3_norm(const double a[3])
{
  return sqrt(hx_v3_dot(a, a));
}

//---------------------------------- 3x3 matrices --------------------------------------------------

/* res = 0 */
void hx_m3_zero(double res[9])
{
  for (int i = 0; i < 9; i++) {
    res[i] = 0.0;
  }
}

/* res = identity */
void hx_m3_eye(double res[9])
{
  hx_m3_zero(res);
  res[0] = res[4] = res[8] = 1.0;
}

/* res = a */
void hx_m3_copy(double res[9], const double a[9])
{
  for (int i = 0; i < 9; i++) {
    res[i] = a[i];
  }
}

/* res = a + b */
void hx_m3_add(double res[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 9; i++) {
    res[i] = a[i] + b[i];
  }
}

/* res = a - b */
void hx_m3_sub(double res[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 9; i++) {
    res[i] = a[i] - b[i];
  }
}

/* res = s * a */
void hx_m3_scale(double res[9], const double a[9], double s)
{
  for (int i = 0; i < 9; i++) {
    res[i] = s * a[i];
  }
}

/* res = a + s * b */
void hx_m3_addscl(double res[9], const double a[9], const double b[9], double s)
{
  for (int i = 0; i < 9; i++) {
    res[i] = a[i] + s * b[i];
  }
}

/* res = a * b (res must not alias a or b) */
void hx_m3_mul(double res[9], const double a[9], const double b[9])
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      res[3*i+j] = a[3*i] * b[j] + a[3*i+1] * b[3+j] + a[3*i+2] * b[6+j];
    }
  }
}

/* res = a^T (res must not alias a) */
void hx_m3_transpose(double res[9], const double a[9])
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      res[3*i+j] = a[3*j+i];
    }
  }
}

/* res = a * v (res must not alias v) */
void hx_m3_mulv(double res[3], const double a[9], const double v[3])
{
  for (int i = 0; i < 3; i++) {
    res[i] = a[3*i] * v[0] + a[3*i+1] * v[1] + a[3*i+2] * v[2];
  }
}

/* res = a^T * v (res must not alias v) */
void hx_m3_mulTv(double res[3], const double a[9], const double v[3])
{
  for (int i = 0; i < 3; i++) {
    res[i] = a[i] * v[0] + a[3+i] * v[1] + a[6+i] * v[2];
  }
}

/* res = r * a * r^T (res must not alias a or r) */
void hx_m3_rotate(double res[9], const double r[9], const double a[9])
{
  double ra[9], rt[9];
  hx_m3_mul(ra, r, a);
  hx_m3_transpose(rt, r);
  hx_m3_mul(res, ra, rt);
}

/* res = [v]x, the cross-product matrix */
void hx_m3_skew(double res[9], const double v[3])
{
  // read v first: res may alias v's storage
  double x = v[0], y = v[1], z = v[2];
  res[0] = 0.0; res[1] = -z;  res[2] = y;
  res[3] = z;   res[4] = 0.0; res[5] = -x;
  res[6] = -y;  res[7] = x;   res[8] = 0.0;
}

/* res = |v|^2 I - v v^T */
void hx_m3_steiner(double res[9], const double v[3])
{
  double x = v[0], y = v[1], z = v[2];
  double n2 = x * x + y * y + z * z;
  res[0] = n2 - x * x; res[1] = -x * y;     res[2] = -x * z;
  res[3] = -y * x;     res[4] = n2 - y * y; res[5] = -y * z;
  res[6] = -z * x;     res[7] = -z * y;     res[8] = n2 - z * z;
}

/* determinant of a */
double hx_m3_det(const double a[9])
{
  return a[0] * (a[4] * a[8] - a[5] * a[7])
       - a[1] * (a[3] * a[8] - a[5] * a[6])
       + a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* Eigenvalues of a symmetric 3x3 by the trigonometric form of the cubic's roots: with
 * q = tr(a)/3 and a = q I + p B, the eigenvalues are q + 2p cos(phi + 2 pi k / 3) where
 * cos(3 phi) = det(B)/2. Exact for a diagonal a (p1 == 0 below), which keeps a diagonal
 * inertia's principal moments the very numbers of the file. */
void hx_m3_sym_eigenvalues(const double a[9], double ev[3])
{
  double p1 = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
  if (p1 == 0.0) {
    ev[0] = fmin(a[0], fmin(a[4], a[8]));
    ev[2] = fmax(a[0], fmax(a[4], a[8]));
    ev[1] = a[0] == ev[0] ? fmin(a[4], a[8]) : a[0] == ev[2] ? fmax(a[4], a[8]) : a[0];
    return;
  }
  double q = (a[0] + a[4] + a[8]) / 3.0;
  double d0 = a[0] - q, d1 = a[4] - q, d2 = a[8] - q;
  double p = sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
  double b[9] = {d0 / p, a[1] / p, a[2] / p, a[1] / p, d1 / p, a[5] / p, a[2] / p, a[5] / p, d2 / p};
  double r = fmax(-1.0, fmin(1.0, hx_m3_det(b) / 2.0));
  double phi = acos(r) / 3.0;
  ev[2] = q + 2.0 * p * cos(phi);
  ev[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
  ev[1] = fmin(fmax(3.0 * q - ev[0] - ev[2], ev[0]), ev[2]);   /* rounding keeps the order */
}

/* res = a^-1 by the adjugate; 0 on success, -1 if singular */
int hx_m3_inv(double res[9], const double a[9])
{
  double det = hx_m3_det(a);
  if (!(fabs(det) >= 1e-300)) {
    return -1;
  }
  double adj[9] = {
    a[4] * a[8] - a[5] * a[7], a[2] * a[7] - a[1] * a[8], a[1] * a[5] - a[2] * a[4],
    a[5] * a[6] - a[3] * a[8], a[0] * a[8] - a[2] * a[6], a[2] * a[3] - a[0] * a[5],
    a[3] * a[7] - a[4] * a[6], a[1] * a[6] - a[0] * a[7], a[0] * a[4] - a[1] * a[3]
  };
  hx_m3_scale(res, adj, 1.0 / det);
  return 0;
}

/* solve a x = b by Cholesky (lower triangle of a is used); 0, or -1 if a is not PD */
int hx_m3_solve_spd(double x[3], const double a[9], const double b[3])
{
  double l[9] = {0};
  for (int j = 0; j < 3; j++) {
    double d = a[3*j+j];
    for (int k = 0; k < j; k++) {
      d -= l[3*j+k] * l[3*j+k];
    }
    if (!(d > 0.0)) {
      return -1;
    }
    l[3*j+j] = sqrt(d);
    for (int i = j + 1; i < 3; i++) {
      double s = a[3*i+j];
      for (int k = 0; k < j; k++) {
        s -= l[3*i+k] * l[3*j+k];
      }
      l[3*i+j] = s / l[3*j+j];
    }
  }

  // forward substitution L y = b, then back substitution L^T x = y (x may alias b)
  double y[3];
  for (int i = 0; i < 3; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) {
      s -= l[3*i+k] * y[k];
    }
    y[i] = s / l[3*i+i];
  }
  for (int i = 2; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < 3; k++) {
      s -= l[3*k+i] * x[k];
    }
    x[i] = s / l[3*i+i];
  }
  return 0;
}

/* largest |a_ij - a_ji| relative to the largest |a_ij| */
double hx_m3_asymmetry(const double a[9])
{
  double amax = 0.0, dmax = 0.0;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      amax = fmax(amax, fabs(a[3*i+j]));
      dmax = fmax(dmax, fabs(a[3*i+j] - a[3*j+i]));
    }
  }
  return amax > 0.0 ? dmax / amax : 0.0;
}

/* 1 if the leading principal minors are all positive (Sylvester), else 0 */
int hx_m3_is_spd(const double a[9])
{
  double m1 = a[0];
  double m2 = a[0] * a[4] - a[1] * a[3];
  double m3 = hx_m3_det(a);
  return m1 > 0.0 && m2 > 0.0 && m3 > 0.0;
}

/* Rodrigues: R = I + sin(a) [u]x + (1 - cos(a)) [u]x^2; u is normalised here */
void hx_m3_axis_angle(double res[9], const double u[3], double a)
{
  double n = hx_v3_norm(u);
  double x = u[0], y = u[1], z = u[2];
  if (n > 0.0) {
    x /= n; y /= n; z /= n;
  }
  double s = sin(a), c = cos(a), t = 1.0 - c;
  res[0] = c + t * x * x;     res[1] = t * x * y - s * z; res[2] = t * x * z + s * y;
  res[3] = t * y * x + s * z; res[4] = c + t * y * y;     res[5] = t * y * z - s * x;
  res[6] = t * z * x - s * y; res[7] = t * z * y + s * x; res[8] = c + t * z * z;
}

/* R = Rz(yaw) Ry(pitch) Rx(roll) */
void hx_m3_from_euler(double res[9], double roll, double pitch, double yaw)
{
  double cf = cos(roll), sf = sin(roll);
  double ct = cos(pitch), st = sin(pitch);
  double cp = cos(yaw), sp = sin(yaw);
  res[0] = cp * ct; res[1] = cp * st * sf - sp * cf; res[2] = cp * st * cf + sp * sf;
  res[3] = sp * ct; res[4] = sp * st * sf + cp * cf; res[5] = sp * st * cf - cp * sf;
  res[6] = -st;     res[7] = ct * sf;                res[8] = ct * cf;
}

//---------------------------------- quaternions ---------------------------------------------------

/* res = (1, 0, 0, 0) */
void hx_q_identity(double res[4])
{
  res[0] = 1.0;
  res[1] = res[2] = res[3] = 0.0;
}

/* res = a (x) b, Hamilton product (res must not alias a or b) */
void hx_q_mul(double res[4], const double a[4], const double b[4])
{
  res[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  res[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  res[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  res[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* normalise q in place, returning its former norm; a zero q becomes the identity */
double hx_q_normalize(double q[4])
{
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0.0) {
    for (int i = 0; i < 4; i++) {
      q[i] /= n;
    }
  } else {
    hx_q_identity(q);
  }
  return n;
}

/* q = qz(yaw) (x) qy(pitch) (x) qx(roll), expanded */
void hx_q_from_euler(double res[4], double roll, double pitch, double yaw)
{
  double cf = cos(0.5 * roll), sf = sin(0.5 * roll);
  double ct = cos(0.5 * pitch), st = sin(0.5 * pitch);
  double cp = cos(0.5 * yaw), sp = sin(0.5 * yaw);
  res[0] = cf * ct * cp + sf * st * sp;
  res[1] = sf * ct * cp - cf * st * sp;
  res[2] = cf * st * cp + sf * ct * sp;
  res[3] = cf * ct * sp - sf * st * cp;
}

/* ZYX angles of a unit quaternion, through its rotation matrix; roll = 0 at gimbal lock */
void hx_q_to_euler(double e[3], const double q[4])
{
  double r[9];
  hx_q_to_m3(r, q);

  // atan2, not asin: asin loses half the digits of pitch near +-90 deg
  double cpitch = hypot(r[0], r[3]);
  e[1] = atan2(-r[6], cpitch);

  // at the lock only roll -+ yaw is defined: choose roll = 0
  e[0] = cpitch > HX_GIMBAL_EPS ? atan2(r[7], r[8]) : 0.0;

  // near the lock roll and yaw each rest on elements of size cos(pitch), but roll -+ yaw
  // does not; so yaw is solved from O(1) elements given roll (Rz = R Rx^T Ry^T, middle
  // column), which keeps the three angles a faithful rotation
  double sf = sin(e[0]), cf = cos(e[0]);
  e[2] = atan2(r[2] * sf - r[1] * cf, r[4] * cf - r[5] * sf);
}

/* rotation matrix of a unit quaternion */
void hx_q_to_m3(double res[9], const double q[4])
{
  double w = q[0], x = q[1], y = q[2], z = q[3];
  res[0] = 1.0 - 2.0 * (y * y + z * z);
  res[1] = 2.0 * (x * y - w * z);
  res[2] = 2.0 * (x * z + w * y);
  res[3] = 2.0 * (x * y + w * z);
  res[4] = 1.0 - 2.0 * (x * x + z * z);
  res[5] = 2.0 * (y * z - w * x);
  res[6] = 2.0 * (x * z - w * y);
  res[7] = 2.0 * (y * z + w * x);
  res[8] = 1.0 - 2.0 * (x * x + y * y);
}

/* qdot = 0.5 q (x) (0, w); qdot may alias q */
void hx_q_deriv(double qdot[4], const double q[4], const double w[3])
{
  double qw[4] = {0.0, w[0], w[1], w[2]};
  double qc[4] = {q[0], q[1], q[2], q[3]};
  double r[4];
  hx_q_mul(r, qc, qw);
  for (int i = 0; i < 4; i++) {
    qdot[i] = 0.5 * r[i];
  }
}

/* solve a x = b for symmetric positive definite a (n x n, overwritten) by Cholesky; 0 or -1 */
int hx_mn_solve_spd(double *a, int n, const double *b, double *x)
{
  for (int j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (int k = 0; k < j; k++)
      d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0))
      return -1;
    a[j * n + j] = sqrt(d);
    for (int i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (int k = 0; k < j; k++)
        s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / a[j * n + j];
    }
  }
  for (int i = 0; i < n; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++)
      s -= a[i * n + k] * x[k];
    x[i] = s / a[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = x[i];
    for (int k = i + 1; k < n; k++)
      s -= a[k * n + i] * x[k];
    x[i] = s / a[i * n + i];
  }
  return 0;
}

/* x = a^-1 b for a 4x4 system, Gaussian elimination with partial pivoting; -1 if singular */
int hx_m4_solve(double x[4], const double a_in[16], const double b_in[4])
{
  double a[16], b[4], big = 0;
  memcpy(a, a_in, sizeof(a));
  memcpy(b, b_in, sizeof(b));
  for (int i = 0; i < 16; i++)
    big = fmax(big, fabs(a[i]));
  for (int k = 0; k < 4; k++) {
    int p = k;
    for (int i = k + 1; i < 4; i++)
      if (fabs(a[4 * i + k]) > fabs(a[4 * p + k]))
        p = i;
    if (!(fabs(a[4 * p + k]) > 1e-13 * big))
      return -1;
    for (int j = 0; j < 4 && p != k; j++) {
      double t = a[4 * k + j];
      a[4 * k + j] = a[4 * p + j];
      a[4 * p + j] = t;
    }
    double t = b[k];
    b[k] = b[p];
    b[p] = t;
    for (int i = k + 1; i < 4; i++) {
      double f = a[4 * i + k] / a[4 * k + k];
      for (int j = k; j < 4; j++)
        a[4 * i + j] -= f * a[4 * k + j];
      b[i] -= f * b[k];
    }
  }
  for (int k = 3; k >= 0; k--) {
    double s = b[k];
    for (int j = k + 1; j < 4; j++)
      s -= a[4 * k + j] * x[j];
    x[k] = s / a[4 * k + k];
  }
  return 0;
}

/* next number of the splitmix64 sequence */
uint64_t hx_splitmix64(uint64_t *s)
{
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* uniform double in [0, 1) from the top 53 bits (exact, so machine independent) */
double hx_rand_unit(uint64_t *s)
{
  return (double)(hx_splitmix64(s) >> 11) * 0x1.0p-53;
}

/* unit quaternion of a rotation matrix (Shepperd's method) */
void hx_q_from_m3(double q[4], const double r[9])
{
  double tr = r[0] + r[4] + r[8];
  if (tr > 0) {
    double s = 2 * sqrt(tr + 1);
    q[0] = 0.25 * s;
    q[1] = (r[7] - r[5]) / s;
    q[2] = (r[2] - r[6]) / s;
    q[3] = (r[3] - r[1]) / s;
  } else if (r[0] > r[4] && r[0] > r[8]) {
    double s = 2 * sqrt(1 + r[0] - r[4] - r[8]);
    q[0] = (r[7] - r[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (r[1] + r[3]) / s;
    q[3] = (r[2] + r[6]) / s;
  } else if (r[4] > r[8]) {
    double s = 2 * sqrt(1 + r[4] - r[0] - r[8]);
    q[0] = (r[2] - r[6]) / s;
    q[1] = (r[1] + r[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (r[5] + r[7]) / s;
  } else {
    double s = 2 * sqrt(1 + r[8] - r[0] - r[4]);
    q[0] = (r[3] - r[1]) / s;
    q[1] = (r[2] + r[6]) / s;
    q[2] = (r[5] + r[7]) / s;
    q[3] = 0.25 * s;
  }
  hx_q_normalize(q);
}
