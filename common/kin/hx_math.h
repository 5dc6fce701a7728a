/* hx_math: 3-vectors, 3x3 matrices and unit quaternions.
 *
 * Plain arrays, as MuJoCo does: a vector is double[3], a matrix double[9]
 * stored row-major (m[3*i+j] is row i, column j), a quaternion double[4]
 * as (w, x, y, z). Output arguments come first and may alias inputs unless
 * a function says otherwise.
 *
 * The small vector and matrix operations are defined here, inline: the arm's
 * kinematics and the equations of motion are chains of them, evaluated at
 * every integrator stage, and a call per 3-vector addition cost about a third
 * of their time. Inlined, each keeps its own order of operations, so the
 * results are the same to the bit where the compiler fuses no a * b + c into
 * one rounding (x86-64's baseline instruction set has no fused multiply-add).
 */
#ifndef HX_MATH_H
#define HX_MATH_H

#include <math.h>
#include <stdint.h>

#define HX_PI 3.14159265358979323846

/* degrees to radians */
double hx_deg2rad(double deg);
/* radians to degrees */
double hx_rad2deg(double rad);

/* res = 0 */
static inline void hx_v3_zero(double res[3])
{
  res[0] = res[1] = res[2] = 0.0;
}
/* res = a */
static inline void hx_v3_copy(double res[3], const double a[3])
{
  res[0] = a[0];
  res[1] = a[1];
  res[2] = a[2];
}
/* res = a + b */
static inline void hx_v3_add(double res[3], const double a[3], const double b[3])
{
  res[0] = a[0] + b[0];
  res[1] = a[1] + b[1];
  res[2] = a[2] + b[2];
}
/* res = a - b */
static inline void hx_v3_sub(double res[3], const double a[3], const double b[3])
{
  res[0] = a[0] - b[0];
  res[1] = a[1] - b[1];
  res[2] = a[2] - b[2];
}
/* res = s * a */
static inline void hx_v3_scale(double res[3], const double a[3], double s)
{
  res[0] = s * a[0];
  res[1] = s * a[1];
  res[2] = s * a[2];
}
/* res = a + s * b */
static inline void hx_v3_addscl(double res[3], const double a[3], const double b[3], double s)
{
  res[0] = a[0] + s * b[0];
  res[1] = a[1] + s * b[1];
  res[2] = a[2] + s * b[2];
}
/* a . b */
static inline double hx_v3_dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/* res = a x b (res must not alias a or b) */
static inline void hx_v3_cross(double res[3], const double a[3], const double b[3])
{
  res[0] = a[1] * b[2] - a[2] * b[1];
  res[1] = a[2] * b[0] - a[0] * b[2];
  res[2] = a[0] * b[1] - a[1] * b[0];
}
/* |a| */
static inline double hx_v3_norm(const double a[3])
{
  return sqrt(hx_v3_dot(a, a));
}

/* res = 0 */
static inline void hx_m3_zero(double res[9])
{
  res[0] = res[1] = res[2] = res[3] = res[4] = res[5] = res[6] = res[7] = res[8] = 0.0;
}
/* res = identity */
static inline void hx_m3_eye(double res[9])
{
  hx_m3_zero(res);
  res[0] = res[4] = res[8] = 1.0;
}
/* res = a */
static inline void hx_m3_copy(double res[9], const double a[9])
{
  hx_v3_copy(res, a);
  hx_v3_copy(res + 3, a + 3);
  hx_v3_copy(res + 6, a + 6);
}
/* res = a + b */
static inline void hx_m3_add(double res[9], const double a[9], const double b[9])
{
  hx_v3_add(res, a, b);
  hx_v3_add(res + 3, a + 3, b + 3);
  hx_v3_add(res + 6, a + 6, b + 6);
}
/* res = a - b */
static inline void hx_m3_sub(double res[9], const double a[9], const double b[9])
{
  hx_v3_sub(res, a, b);
  hx_v3_sub(res + 3, a + 3, b + 3);
  hx_v3_sub(res + 6, a + 6, b + 6);
}
/* res = s * a */
static inline void hx_m3_scale(double res[9], const double a[9], double s)
{
  hx_v3_scale(res, a, s);
  hx_v3_scale(res + 3, a + 3, s);
  hx_v3_scale(res + 6, a + 6, s);
}
/* res = a + s * b */
static inline void hx_m3_addscl(double res[9], const double a[9], const double b[9], double s)
{
  hx_v3_addscl(res, a, b, s);
  hx_v3_addscl(res + 3, a + 3, b + 3, s);
  hx_v3_addscl(res + 6, a + 6, b + 6, s);
}
/* res = a * b (res may alias a or b: both are read first) */
static inline void hx_m3_mul(double res[9], const double a[9], const double b[9])
{
  double a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4], a5 = a[5], a6 = a[6], a7 = a[7],
         a8 = a[8];
  double b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3], b4 = b[4], b5 = b[5], b6 = b[6], b7 = b[7],
         b8 = b[8];
  res[0] = a0 * b0 + a1 * b3 + a2 * b6;
  res[1] = a0 * b1 + a1 * b4 + a2 * b7;
  res[2] = a0 * b2 + a1 * b5 + a2 * b8;
  res[3] = a3 * b0 + a4 * b3 + a5 * b6;
  res[4] = a3 * b1 + a4 * b4 + a5 * b7;
  res[5] = a3 * b2 + a4 * b5 + a5 * b8;
  res[6] = a6 * b0 + a7 * b3 + a8 * b6;
  res[7] = a6 * b1 + a7 * b4 + a8 * b7;
  res[8] = a6 * b2 + a7 * b5 + a8 * b8;
}
/* res = a^T (res must not alias a) */
static inline void hx_m3_transpose(double res[9], const double a[9])
{
  res[0] = a[0]; res[1] = a[3]; res[2] = a[6];
  res[3] = a[1]; res[4] = a[4]; res[5] = a[7];
  res[6] = a[2]; res[7] = a[5]; res[8] = a[8];
}
/* res = a * v (res may alias v: v is read first) */
static inline void hx_m3_mulv(double res[3], const double a[9], const double v[3])
{
  double x = v[0], y = v[1], z = v[2];
  res[0] = a[0] * x + a[1] * y + a[2] * z;
  res[1] = a[3] * x + a[4] * y + a[5] * z;
  res[2] = a[6] * x + a[7] * y + a[8] * z;
}
/* res = a^T * v (res may alias v: v is read first) */
static inline void hx_m3_mulTv(double res[3], const double a[9], const double v[3])
{
  double x = v[0], y = v[1], z = v[2];
  res[0] = a[0] * x + a[3] * y + a[6] * z;
  res[1] = a[1] * x + a[4] * y + a[7] * z;
  res[2] = a[2] * x + a[5] * y + a[8] * z;
}
/* res = r * a * r^T: a tensor rotated by r (res may alias a or r) */
static inline void hx_m3_rotate(double res[9], const double r[9], const double a[9])
{
  double ra[9], rt[9];
  hx_m3_mul(ra, r, a);
  hx_m3_transpose(rt, r);
  hx_m3_mul(res, ra, rt);
}
/* res = [v]x, the cross-product matrix: [v]x * u = v x u */
static inline void hx_m3_skew(double res[9], const double v[3])
{
  // read v first: res may alias v's storage
  double x = v[0], y = v[1], z = v[2];
  res[0] = 0.0; res[1] = -z;  res[2] = y;
  res[3] = z;   res[4] = 0.0; res[5] = -x;
  res[6] = -y;  res[7] = x;   res[8] = 0.0;
}
/* res = |v|^2 I - v v^T: the parallel-axis term for a unit mass at v */
static inline void hx_m3_steiner(double res[9], const double v[3])
{
  double x = v[0], y = v[1], z = v[2];
  double n2 = x * x + y * y + z * z;
  res[0] = n2 - x * x; res[1] = -x * y;     res[2] = -x * z;
  res[3] = -y * x;     res[4] = n2 - y * y; res[5] = -y * z;
  res[6] = -z * x;     res[7] = -z * y;     res[8] = n2 - z * z;
}
/* determinant of a */
double hx_m3_det(const double a[9]);
/* res = a^-1; returns 0 on success, -1 when a is singular (|det| < 1e-300) */
int hx_m3_inv(double res[9], const double a[9]);
/* solve a * x = b for x by Cholesky; a symmetric positive definite; returns 0, or -1 if not PD */
int hx_m3_solve_spd(double x[3], const double a[9], const double b[3]);
/* largest |a_ij - a_ji| relative to the largest |a_ij| (0 for a symmetric matrix) */
double hx_m3_asymmetry(const double a[9]);
/* 1 if the symmetric matrix a is positive definite (Sylvester's criterion), else 0 */
int hx_m3_is_spd(const double a[9]);
/* ev = the eigenvalues of the symmetric matrix a, ascending (closed form; a's upper triangle) */
void hx_m3_sym_eigenvalues(const double a[9], double ev[3]);
/* x = a^-1 b for a 4x4 row-major system (partial pivoting); returns 0, or -1 if a is singular */
int hx_m4_solve(double x[4], const double a[16], const double b[4]);
/* solve a x = b for a symmetric positive definite n x n a (row-major, overwritten by its
 * Cholesky factor); 0, or -1 if a is not positive definite */
int hx_mn_solve_spd(double *a, int n, const double *b, double *x);
/* rotation matrix of angle a (rad) about the unit axis u (Rodrigues) */
void hx_m3_axis_angle(double res[9], const double u[3], double a);
/* rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll), angles in rad (body to world) */
void hx_m3_from_euler(double res[9], double roll, double pitch, double yaw);

/* res = identity quaternion (1, 0, 0, 0) */
void hx_q_identity(double res[4]);
/* res = a (x) b, Hamilton product (res must not alias a or b) */
void hx_q_mul(double res[4], const double a[4], const double b[4]);
/* normalise q in place; returns its norm before normalising */
double hx_q_normalize(double q[4]);
/* quaternion body to world from ZYX Euler angles (rad) */
void hx_q_from_euler(double res[4], double roll, double pitch, double yaw);
/* ZYX Euler angles (rad) of a unit quaternion: e = (roll, pitch, yaw); pitch in [-pi/2, pi/2],
 * and at pitch = +-pi/2 (gimbal lock) roll = 0 and yaw carries the rest */
void hx_q_to_euler(double e[3], const double q[4]);
/* rotation matrix (body to world) of a unit quaternion */
void hx_q_to_m3(double res[9], const double q[4]);
/* unit quaternion of a rotation matrix (Shepperd's method) */
void hx_q_from_m3(double q[4], const double r[9]);
/* qdot = 0.5 * q (x) (0, w): the kinematics of a body-to-world quaternion, w in body axes */
void hx_q_deriv(double qdot[4], const double q[4], const double w[3]);

/* next number of the splitmix64 sequence in *s: integer arithmetic only, the same draw on every machine */
uint64_t hx_splitmix64(uint64_t *s);
/* uniform double in [0, 1) from the top 53 bits of the next splitmix64 number (exact) */
double hx_rand_unit(uint64_t *s);

#endif
