/* hx_math: 3-vectors, 3x3 matrices and unit quaternions.
 *
 * Plain arrays, as MuJoCo does: a vector is double[3], a matrix double[9]
 * stored row-major (m[3*i+j] is row i, column j), a quaternion double[4]
 * as (w, x, y, z). Output arguments come first and may alias inputs unless
 * a function says otherwise.
 */
#ifndef HX_MATH_H
#define HX_MATH_H

#include <stdint.h>

#define HX_PI 3.14159265358979323846

/* degrees to radians */
double hx_deg2rad(double deg);
/* radians to degrees */
double hx_rad2deg(double rad);

/* res = 0 */
void hx_v3_zero(double res[3]);
/* res = a */
void hx_v3_copy(double res[3], const double a[3]);
/* res = a + b */
void hx_v3_add(double res[3], const double a[3], const double b[3]);
/* res = a - b */
void hx_v3_sub(double res[3], const double a[3], const double b[3]);
/* res = s * a */
void hx_v3_scale(double res[3], const double a[3], double s);
/* res = a + s * b */
void hx_v3_addscl(double res[3], const double a[3], const double b[3], double s);
/* a . b */
double hx_v3_dot(const double a[3], const double b[3]);
/* res = a x b (res must not alias a or b) */
void hx_v3_cross(double res[3], const double a[3], const double b[3]);
/* |a| */
double hx_v3_norm(const double a[3]);

/* res = 0 */
void hx_m3_zero(double res[9]);
/* res = identity */
void hx_m3_eye(double res[9]);
/* res = a */
void hx_m3_copy(double res[9], const double a[9]);
/* res = a + b */
void hx_m3_add(double res[9], const double a[9], const double b[9]);
/* res = a - b */
void hx_m3_sub(double res[9], const double a[9], const double b[9]);
/* res = s * a */
void hx_m3_scale(double res[9], const double a[9], double s);
/* res = a + s * b */
void hx_m3_addscl(double res[9], const double a[9], const double b[9], double s);
/* res = a * b (res must not alias a or b) */
void hx_m3_mul(double res[9], const double a[9], const double b[9]);
/* res = a^T (res must not alias a) */
void hx_m3_transpose(double res[9], const double a[9]);
/* res = a * v (res must not alias v) */
void hx_m3_mulv(double res[3], const double a[9], const double v[3]);
/* res = a^T * v (res must not alias v) */
void hx_m3_mulTv(double res[3], const double a[9], const double v[3]);
/* res = r * a * r^T: a tensor rotated by r (res must not alias a or r) */
void hx_m3_rotate(double res[9], const double r[9], const double a[9]);
/* res = [v]x, the cross-product matrix: [v]x * u = v x u */
void hx_m3_skew(double res[9], const double v[3]);
/* res = |v|^2 I - v v^T: the parallel-axis term for a unit mass at v */
void hx_m3_steiner(double res[9], const double v[3]);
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
