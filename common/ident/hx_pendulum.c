/* hx_pendulum: compound-pendulum inertia identification (see hx_pendulum.h). */
#include "hx_pendulum.h"

#include <math.h>

#include "hx_math.h"

/* 1 if x is finite and > 0 */
static int positive(double x)
{
  return isfinite(x) && x > 0.0;
}

/* arithmetic-geometric mean of a and b (both > 0) */
static double agm(double a, double b)
{
  for (int i = 0; i < 64 && fabs(a - b) > 1e-15 * a; i++) {
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
  }
  return 0.5 * (a + b);
}

/* J_pivot = m g d t0^2 / (4 pi^2), J_cg = J_pivot - m d^2 */
int hx_pendulum_identify(double m, double d, double t0, double g, hx_pendulum_id *id)
{
  if (!positive(m) || !positive(d) || !positive(t0) || !positive(g))
    return -1;
  id->j_pivot = m * g * d * t0 * t0 / (4.0 * HX_PI * HX_PI);
  id->j_cg = id->j_pivot - m * d * d;
  id->t_point = 2.0 * HX_PI * sqrt(d / g);
  return t0 < id->t_point ? -2 : 0;
}

/* the period a swing of amplitude theta0 would have if it were infinitely small */
double hx_pendulum_small_angle_period(double t, double theta0)
{
  return t * agm(1.0, cos(0.5 * theta0));
}

/* T0 = 2 pi sqrt((j_cg + m d^2) / (m g d)) */
double hx_pendulum_period(double m, double d, double j_cg, double g)
{
  return 2.0 * HX_PI * sqrt((j_cg + m * d * d) / (m * g * d));
}
