/* hx_quad: the vehicle's mass properties by numerical integration, an independent
 * reference for hx_arm's closed-form parallel-axis composition.
 *
 * Every solid body of the arm is filled with point masses on a composite
 * Gauss-Legendre rule (box: Cartesian cells; cylinder: (s, phi, z); sphere:
 * (s, theta, phi)), posed by this file's own forward kinematics and rotation
 * code (nothing from hx_arm.c or hx_math.c), and the inertia is the sum
 * J = sum m (|x|^2 I - x x^T), once about O and once about the composite CG.
 * A point body is one point; an HX_SHAPE_INERTIA body is seven points with its
 * diagonal inertia. The airframe is given only as a tensor about O (hx_arm_cfg
 * keeps no solid for it), so it is added as given, moved to the CG by the
 * parallel-axis theorem for that one tensor.
 */
#ifndef HX_QUAD_H
#define HX_QUAD_H

#include "hx_arm.h"

#define HX_QUAD_MAX_N 16     /* largest number of Gauss-Legendre points per cell and axis */
#define HX_QUAD_DEFAULT_N 4  /* default: relative error 1e-8 or better on a lone solid */

/* mass properties from point masses */
typedef struct {
  double mass;    /* kg, total */
  double c[3];    /* m, composite CG in B */
  double J_o[9];  /* kg m^2, inertia about O, axes of B */
  double J_c[9];  /* kg m^2, inertia about the composite CG, axes of B */
  long points;    /* point masses summed per pass */
} hx_quad_props;

/* nodes x and weights w of the n-point Gauss-Legendre rule on [-1, 1] (1 <= n <= HX_QUAD_MAX_N) */
void hx_quad_gauss_legendre(int n, double *x, double *w);

/* mass properties at joint angles q (rad) with n points per cell and axis;
 * returns 0, or -1 if n is out of range */
int hx_quad_massprops(const hx_arm_cfg *cfg, const double *q, int n, hx_quad_props *out);

#endif
