/* test_metrics: the step-response figures against an analytic second-order response.
 *
 * y(t) = y0 + S [1 - exp(-zeta wn t) / sqrt(1 - zeta^2) sin(wd t + acos zeta)],
 * wd = wn sqrt(1 - zeta^2), has overshoot exp(-zeta pi / sqrt(1 - zeta^2)) at
 * t = pi / wd. The settling and rise times have no closed form; they are
 * solved here by bisection on the analytic function, independently of the
 * tracker. A tracker fed samples every dt reports sample times, so its times
 * must agree to within one dt, and its peak to |y''| dt^2 / 8.
 */
#include <math.h>
#include <stdio.h>

#include "hx_check.h"
#include "hx_metrics.h"

/* the analytic response, normalised: 0 at t = 0, 1 at infinity */
typedef struct {
  double zeta, wn;
} second_order;

/* normalised step response at t (>= 0) */
static double so_y(const second_order *p, double t)
{
  double r = sqrt(1 - p->zeta * p->zeta), wd = p->wn * r;
  return 1 - exp(-p->zeta * p->wn * t) / r * sin(wd * t + acos(p->zeta));
}

/* the t in [a, b] where so_y(t) - level changes sign, by bisection */
static double so_cross(const second_order *p, double level, double a, double b)
{
  double fa = so_y(p, a) - level;
  for (int i = 0; i < 200 && b - a > 1e-14; i++) {
    double m = 0.5 * (a + b), fm = so_y(p, m) - level;
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/* the true 2 % settling time: the last crossing of 1 +- 0.02, found backwards from t_end */
static double so_settling(const second_order *p, double t_end)
{
  const double h = 1e-3;  // far below the half-period pi / wd, so no excursion is stepped over
  for (double t = t_end; t > 0; t -= h) {
    if (fabs(so_y(p, t - h) - 1) > 0.02) {
      double level = so_y(p, t - h) > 1 ? 1.02 : 0.98;
      return so_cross(p, level, t - h, t);
    }
  }
  return 0;
}

/* mean of so_y over [a, b], from the antiderivative of exp(-s t) sin(wd t + phi) */
static double so_mean(const second_order *p, double a, double b)
{
  double r = sqrt(1 - p->zeta * p->zeta), wd = p->wn * r, s = p->zeta * p->wn;
  double phi = acos(p->zeta);
  double k = s * s + wd * wd;
  double prim_b = -exp(-s * b) * (s * sin(wd * b + phi) + wd * cos(wd * b + phi)) / k;
  double prim_a = -exp(-s * a) * (s * sin(wd * a + phi) + wd * cos(wd * a + phi)) / k;
  return 1 - (prim_b - prim_a) / (r * (b - a));
}

/* feed the tracker the response of a step from y0 by `step` at t_step, sampled every dt */
static void run_tracker(const second_order *p, double y0, double step, double t_step,
                        double t_end, double dt, hx_step_metrics *m)
{
  hx_metric_tracker mt;
  hx_metric_begin(&mt, t_step, t_end, y0, y0 + step, 1e-6);
  for (long i = 0; t_step + i * dt <= t_end + 1e-12; i++) {
    hx_metric_add(&mt, t_step + i * dt, y0 + step * so_y(p, i * dt));
  }
  hx_metric_add(&mt, t_step - 1.0, 1e9);  // before the step: ignored
  hx_metric_finish(&mt, m);
}

/* the figures of an analytic step response, up and down, to the sampling resolution */
static void test_second_order(double zeta, double y0, double step, double t_end)
{
  second_order p = {zeta, 2.0};
  double t_step = 1.0, dt = 1e-3;
  double r = sqrt(1 - zeta * zeta);
  double os = exp(-zeta * M_PI / r);
  double ts = so_settling(&p, t_end - t_step);
  double t10 = so_cross(&p, 0.1, 0, M_PI / (p.wn * r));
  double t90 = so_cross(&p, 0.9, 0, M_PI / (p.wn * r));
  double tail = so_mean(&p, 0.9 * (t_end - t_step), t_end - t_step);
  hx_step_metrics m;
  run_tracker(&p, y0, step, t_step, t_end, dt, &m);
  double peak_tol = p.wn * p.wn / r * dt * dt / 8;  // |y''| <= wn^2 / sqrt(1 - zeta^2)
  printf("zeta %.2f step %+.1f: overshoot %.6f (exact %.6f, diff %.1e, tol %.1e), settling "
         "%.4f s (exact %.5f), rise %.4f s (exact %.5f), sse %.4e (exact %.4e), dt %g\n", zeta,
         step, m.overshoot, os, fabs(m.overshoot - os), peak_tol, m.response_time, ts,
         m.rise_time, t90 - t10, m.steady_state_error, -step * (tail - 1), dt);
  CHECK_NEAR(m.overshoot, os, peak_tol);
  CHECK_NEAR(m.response_time, ts, dt);
  CHECK_NEAR(m.rise_time, t90 - t10, dt);
  // the tail mean over samples against the integral mean: the samples at both ends of the
  // window weigh one sample too many, each off the mean by at most the envelope there
  double t_tail = 0.9 * (t_end - t_step), envelope = exp(-zeta * p.wn * t_tail) / r;
  double sse_tol = fabs(step) * envelope * 2 * dt / (0.1 * (t_end - t_step));
  printf("  sse diff %.1e, tol %.1e\n", fabs(m.steady_state_error + step * (tail - 1)), sse_tol);
  CHECK_NEAR(m.steady_state_error, -step * (tail - 1), sse_tol);
  CHECK_NEAR(m.max_abs_error, fabs(step), 1e-12);  // at the step itself
}

/* a zero step, an output that never settles, an empty tracker */
static void test_edges(void)
{
  hx_metric_tracker mt;
  hx_step_metrics m;
  // regulation at zero: the absolute band decides; overshoot and rise do not exist
  hx_metric_begin(&mt, 0, 10, 0, 0, 0.05);
  for (int i = 0; i <= 1000; i++) {
    double t = i * 0.01;
    hx_metric_add(&mt, t, 0.2 * exp(-t) * sin(5 * t));
  }
  hx_metric_finish(&mt, &m);
  CHECK(isnan(m.overshoot) && isnan(m.rise_time));
  CHECK(m.response_time > 0.5 && m.response_time < 2.0);
  CHECK(fabs(0.2 * exp(-m.response_time) * sin(5 * m.response_time)) > 0.05);
  CHECK(m.max_abs_error > 0.1 && m.max_abs_error < 0.2);

  // a growing oscillation never settles
  hx_metric_begin(&mt, 0, 10, 0, 1, 0);
  for (int i = 0; i <= 1000; i++) {
    double t = i * 0.01;
    hx_metric_add(&mt, t, 1 + 0.01 * exp(0.5 * t) * sin(3 * t));
  }
  hx_metric_finish(&mt, &m);
  CHECK(isnan(m.response_time));

  // a step that stays short of 90 %: no rise time, no overshoot, a steady-state error of 0.3
  hx_metric_begin(&mt, 0, 10, 0, 1, 0);
  for (int i = 0; i <= 1000; i++) hx_metric_add(&mt, i * 0.01, 0.7 * (1 - exp(-i * 0.01)));
  hx_metric_finish(&mt, &m);
  CHECK(isnan(m.rise_time) && m.overshoot == 0 && isnan(m.response_time));
  CHECK_NEAR(m.steady_state_error, 0.3, 1e-3);

  // a diverged output: never settled, unbounded error
  hx_metric_begin(&mt, 0, 1, 0, 1, 0);
  hx_metric_add(&mt, 0.5, 1.0);
  hx_metric_add(&mt, 1.0, NAN);
  hx_metric_finish(&mt, &m);
  CHECK(isnan(m.response_time) && isinf(m.max_abs_error));

  // nothing added yet
  hx_metric_begin(&mt, 0, 1, 0, 1, 0);
  hx_metric_finish(&mt, &m);
  CHECK(isnan(m.response_time) && isnan(m.steady_state_error));
}

int main(void)
{
  test_second_order(0.3, 0.0, 1.0, 11.0);
  test_second_order(0.5, 2.0, -3.0, 11.0);  // a downward step from an offset start
  test_second_order(0.15, -1.0, 0.5, 16.0);  // still ringing at the end: a real steady-state error
  test_edges();
  return hx_check_done();
}
