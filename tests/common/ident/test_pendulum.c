/* test_pendulum: compound-pendulum inertia identification against a simulated swing.
 *
 * The reference is a body of known inertia swinging about a pivot: the test
 * integrates the full nonlinear pendulum J_pivot theta'' = -m g d sin(theta)
 * itself (classic RK4, 0.5 ms), measures the period from the upward zero
 * crossings (linear interpolation between samples; at a crossing theta'' = 0,
 * so the interpolation error is third order), and feeds that period to the
 * identification. A 2 deg swing must give the inertia about the CG to 0.5 %
 * (the finite amplitude lengthens the period by about theta0^2 / 16); with the
 * amplitude correction even a 40 deg swing must give it to 1e-6.
 */
#include <math.h>
#include <stdio.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_pendulum.h"

#define G_ACC 9.806
#define DT 5e-4
#define N_PERIODS 8

/* a body to identify: mass, pivot-to-CG distance, its true inertia about the CG */
typedef struct {
  double m;      /* kg */
  double d;      /* m */
  double j_cg;   /* kg m^2 */
} body;

/* theta'' of the nonlinear pendulum */
static double accel(const body *b, double theta)
{
  double j_pivot = b->j_cg + b->m * b->d * b->d;
  return -b->m * G_ACC * b->d * sin(theta) / j_pivot;
}

/* one RK4 step of (theta, omega) */
static void rk4_step(const body *b, double *th, double *om, double h)
{
  double k1t = *om, k1o = accel(b, *th);
  double k2t = *om + 0.5 * h * k1o, k2o = accel(b, *th + 0.5 * h * k1t);
  double k3t = *om + 0.5 * h * k2o, k3o = accel(b, *th + 0.5 * h * k2t);
  double k4t = *om + h * k3o, k4o = accel(b, *th + h * k3t);
  *th += h / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t);
  *om += h / 6.0 * (k1o + 2 * k2o + 2 * k3o + k4o);
}

/* release the body at rest at amplitude theta0 (rad), swing it, and return the mean period
 * (s) between upward zero crossings over N_PERIODS periods; -1 if it did not swing */
static double measure_period(const body *b, double theta0)
{
  double th = theta0, om = 0.0, t = 0.0;
  double first = -1.0, last = -1.0;
  int crossings = 0;
  while (crossings <= N_PERIODS && t < 1000.0) {
    double th_prev = th;
    rk4_step(b, &th, &om, DT);
    t += DT;
    if (th_prev < 0.0 && th >= 0.0) {
      double tc = t - DT + DT * (-th_prev) / (th - th_prev);
      if (crossings == 0)
        first = tc;
      last = tc;
      crossings++;
    }
  }
  return crossings > N_PERIODS ? (last - first) / N_PERIODS : -1.0;
}

/* identify b's inertia from a swing of amplitude theta0_deg; returns the relative error of J_cg */
static double recover(const body *b, double theta0_deg, int correct_amplitude)
{
  double theta0 = hx_deg2rad(theta0_deg);
  double t = measure_period(b, theta0);
  CHECK(t > 0.0);
  double t0 = correct_amplitude ? hx_pendulum_small_angle_period(t, theta0) : t;
  hx_pendulum_id id;
  CHECK(hx_pendulum_identify(b->m, b->d, t0, G_ACC, &id) == 0);
  double err = (id.j_cg - b->j_cg) / b->j_cg;
  printf("  m = %.3f kg, d = %.3f m, J_cg = %.4f kg m^2, %4.1f deg swing: T = %.6f s, "
         "J_cg = %.6f kg m^2 (error %+.4f %%)%s\n",
         b->m, b->d, b->j_cg, theta0_deg, t, id.j_cg, 100.0 * err,
         correct_amplitude ? " with the amplitude correction" : "");
  return err;
}

/* small swings of the whole manipulator (34.063 kg) about axes giving the paper's J_xx, J_yy, J_zz */
static void test_small_swing(void)
{
  const body bodies[] = {{34.063, 0.6, 10.67}, {34.063, 0.8, 28.42}, {34.063, 1.0, 47.31},
                         {0.78, 0.1, 0.0275}};
  for (size_t i = 0; i < sizeof bodies / sizeof bodies[0]; i++)
    CHECK(fabs(recover(&bodies[i], 2.0, 0)) <= 0.005);
}

/* a large swing: uncorrected it is off by more than 0.5 %, corrected it is exact */
static void test_amplitude_correction(void)
{
  const body b = {34.063, 0.6, 10.67};
  CHECK(fabs(recover(&b, 40.0, 0)) > 0.005);
  CHECK(fabs(recover(&b, 40.0, 1)) <= 1e-6);
  CHECK_NEAR(hx_pendulum_small_angle_period(2.0, 0.0), 2.0, 1e-15);
}

/* the forward model and the identification invert each other; bad inputs are refused */
static void test_formula(void)
{
  hx_pendulum_id id;
  double t0 = hx_pendulum_period(2.0, 0.5, 0.3, G_ACC);
  CHECK(hx_pendulum_identify(2.0, 0.5, t0, G_ACC, &id) == 0);
  CHECK_NEAR(id.j_cg, 0.3, 1e-12);
  CHECK_NEAR(id.j_pivot, 0.3 + 2.0 * 0.25, 1e-12);
  CHECK_NEAR(id.j_pivot, 2.0 * G_ACC * 0.5 * t0 * t0 / (4.0 * HX_PI * HX_PI), 1e-12);
  CHECK_NEAR(id.t_point, 2.0 * HX_PI * sqrt(0.5 / G_ACC), 1e-12);
  CHECK(hx_pendulum_identify(2.0, 0.5, 0.9 * id.t_point, G_ACC, &id) == -2);
  CHECK(id.j_cg < 0.0);
  CHECK(hx_pendulum_identify(0.0, 0.5, 1.0, G_ACC, &id) == -1);
  CHECK(hx_pendulum_identify(2.0, -0.5, 1.0, G_ACC, &id) == -1);
  CHECK(hx_pendulum_identify(2.0, 0.5, NAN, G_ACC, &id) == -1);
  CHECK(hx_pendulum_identify(2.0, 0.5, 1.0, 0.0, &id) == -1);
}

int main(void)
{
  test_formula();
  test_small_swing();
  test_amplitude_correction();
  return hx_check_done();
}
