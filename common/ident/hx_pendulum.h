/* hx_pendulum: a moment of inertia from a compound-pendulum swing (docs/model.md §6).
 *
 * A rigid body of mass m swings freely about a horizontal pivot axis at distance d
 * from its centre of gravity. For small swings the period is
 *   T0 = 2 pi sqrt(J_pivot / (m g d)),
 * so the inertia about the pivot axis and, by the parallel-axis theorem, about the
 * parallel axis through the CG are
 *   J_pivot = m g d T0^2 / (4 pi^2),    J_cg = J_pivot - m d^2.
 * A swing of finite amplitude theta0 has the longer period T = T0 / agm(1, cos(theta0 / 2))
 * (exact for the nonlinear pendulum), which hx_pendulum_small_angle_period undoes.
 * SI units, angles in radians.
 */
#ifndef HX_PENDULUM_H
#define HX_PENDULUM_H

typedef struct {
  double j_pivot;   /* kg m^2, inertia about the pivot axis */
  double j_cg;      /* kg m^2, inertia about the parallel axis through the CG */
  double t_point;   /* s, small-angle period of a point mass at distance d: no body swings faster */
} hx_pendulum_id;

/* identify the inertia from mass m (kg), pivot-to-CG distance d (m), small-angle period t0 (s)
 * and gravity g (m/s^2); returns 0, -1 if an input is not finite and > 0, or -2 if t0 < t_point
 * (the result is then filled in, with j_cg < 0) */
int hx_pendulum_identify(double m, double d, double t0, double g, hx_pendulum_id *id);

/* small-angle period (s) of the body whose swing of amplitude theta0 (rad, 0 <= theta0 < pi)
 * has period t (s): t * agm(1, cos(theta0 / 2)) */
double hx_pendulum_small_angle_period(double t, double theta0);

/* the forward model: small-angle period (s) of mass m (kg) with inertia j_cg (kg m^2) about its
 * CG, swinging about an axis at distance d (m), under gravity g (m/s^2) */
double hx_pendulum_period(double m, double d, double j_cg, double g);

#endif
