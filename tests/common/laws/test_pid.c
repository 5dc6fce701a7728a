/* test_pid: the ideal-form PID and the paper's four-loop controller.
 *
 * The closed-loop check: a PI on the first-order plant tau y' = -y + K u with
 * a unit reference step has the second-order closed loop
 *   Y/R = (K k_c / tau)(s + 1/T_i) / (s^2 + 2 sigma s + wn^2),
 *   2 sigma = (1 + K k_c) / tau,  wn^2 = K k_c / (tau T_i),
 * whose step response is y = 1 - exp(-sigma t) (cos wd t + B sin wd t),
 * wd = sqrt(wn^2 - sigma^2), B = (sigma - K k_c / tau) / wd (so y'(0+) = K k_c / tau).
 * The plant is stepped exactly (zero-order hold), so every difference comes
 * from the controller's sampling: a hold acts as a delay of dt/2 and the
 * integral is a left rectangle rule, both first order in dt.
 */
#include <math.h>
#include <stdio.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_pid.h"

/* the PI test loop: plant, gains and the analytic closed loop */
typedef struct {
  double tau, k;     /* plant time constant s, gain */
  double kc, ti;     /* PI gains */
} pi_loop;

/* analytic closed-loop step response y(t) and its rate */
static void pi_exact(const pi_loop *p, double t, double *y, double *yd)
{
  double sigma = (1 + p->k * p->kc) / (2 * p->tau);
  double wn2 = p->k * p->kc / (p->tau * p->ti);
  double wd = sqrt(wn2 - sigma * sigma);
  double b = (sigma - p->k * p->kc / p->tau) / wd;
  double ex = exp(-sigma * t), c = cos(wd * t), s = sin(wd * t);
  *y = 1 - ex * (c + b * s);
  *yd = ex * ((sigma - b * wd) * c + (sigma * b + wd) * s);
}

/* largest |y_sim - y_exact| over [0, t_end] with the controller at period dt; also max |y'| */
static double pi_max_error(const pi_loop *p, double dt, double t_end, double *max_rate)
{
  hx_pid_cfg cfg = {.kc = p->kc, .ti = p->ti};
  hx_pid_state st;
  hx_pid_reset(&st);
  double a = exp(-dt / p->tau), y = 0, worst = 0;
  long n = lround(t_end / dt);
  *max_rate = 0;
  for (long i = 0; i <= n; i++) {
    double ye, yde;
    pi_exact(p, i * dt, &ye, &yde);
    if (fabs(y - ye) > worst) worst = fabs(y - ye);
    if (fabs(yde) > *max_rate) *max_rate = fabs(yde);
    double u = hx_pid_update(&cfg, &st, 1.0, y, dt);
    y = a * y + (1 - a) * p->k * u;  // exact step of the plant under a held input
  }
  return worst;
}

/* PI on a first-order plant matches its analytic second-order closed loop, first order in dt */
static void test_pi_closed_loop(void)
{
  pi_loop p = {.tau = 1.0, .k = 1.0, .kc = 2.0, .ti = 0.4};  // zeta = 0.67, wn = 2.24 rad/s
  double rate, dt = 1e-3;
  double e1 = pi_max_error(&p, dt, 8.0, &rate);
  double e2 = pi_max_error(&p, dt / 2, 8.0, &rate);
  // a half-sample delay moves the response by at most (dt/2) max|y'|; twice that for the
  // rectangle-rule integral and the loop's amplification
  double tol = dt * rate;
  printf("pi closed loop: err(dt=%g) = %.3e, err(dt/2) = %.3e, ratio %.3f, tol %.3e\n",
         dt, e1, e2, e1 / e2, tol);
  CHECK(e1 <= tol);
  CHECK(e2 <= tol / 2);
  CHECK(e1 / e2 > 1.8 && e1 / e2 < 2.2);  // first order, as the discretisation predicts
}

/* simulate tau y' = -y + K u under the PID for duration s from state y; returns the final y,
 * and the time after t_from at which |y - ref| last exceeded band (recovery) */
static double run_plant(const hx_pid_cfg *cfg, hx_pid_state *st, double y, double ref,
                        double duration, double dt, double band, double *recovery)
{
  double a = exp(-dt), t_last = 0;
  long n = lround(duration / dt);
  for (long i = 0; i < n; i++) {
    if (fabs(y - ref) > band) t_last = (i + 1) * dt;
    double u = hx_pid_update(cfg, st, ref, y, dt);
    y = a * y + (1 - a) * u;
  }
  if (recovery) *recovery = t_last;
  return y;
}

/* a saturating loop does not wind up, and recovers as fast as a fresh controller would */
static void test_anti_windup(void)
{
  hx_pid_cfg cfg = {.kc = 2.0, .ti = 0.4, .u_min = -1.0, .u_max = 1.0};
  hx_pid_state st;
  hx_pid_reset(&st);
  double dt = 1e-3;
  // unreachable reference: u sits at u_max for 20 s (y can reach only 1)
  double y = run_plant(&cfg, &st, 0.0, 2.0, 20.0, dt, 0, NULL);
  printf("anti-windup: integral after 20 s saturated = %.4f (unfrozen: about 20)\n", st.integ);
  CHECK(st.saturated == 1);
  CHECK(fabs(st.integ) < 0.1);
  // then a reachable one: compare with a fresh controller starting from the same y
  double rec, rec_fresh;
  run_plant(&cfg, &st, y, 0.5, 10.0, dt, 0.01, &rec);
  hx_pid_state fresh;
  hx_pid_reset(&fresh);
  run_plant(&cfg, &fresh, y, 0.5, 10.0, dt, 0.01, &rec_fresh);
  printf("anti-windup: recovery to 0.5 +- 0.01 in %.3f s (fresh controller %.3f s)\n", rec,
         rec_fresh);
  CHECK(rec <= rec_fresh + 0.05);
  // and it integrates again once unsaturated: holding y = 0.5 takes u = 0.5 = k_c integ / T_i
  CHECK_NEAR(st.integ, 0.5 * cfg.ti / cfg.kc, 1e-6);
}

/* saturated high, the integral still moves in the unsaturated direction, for either gain sign */
static void test_freeze_direction(void)
{
  hx_pid_cfg cfg = {.kc = 2.0, .ti = 0.5, .u_min = -1.0, .u_max = 1.0};
  hx_pid_state st;
  double dt = 0.01;
  hx_pid_preload(&cfg, &st, 5.0, 0.0, 0.0);  // integral far beyond u_max
  double i0 = st.integ;
  CHECK_NEAR(hx_pid_update(&cfg, &st, 0.1, 0.0, dt), 1.0, 0);  // positive error: frozen
  CHECK(st.saturated == 1);
  CHECK_NEAR(st.integ, i0, 0);
  double u = hx_pid_update(&cfg, &st, -0.1, 0.0, dt);  // negative error: unwinds
  CHECK_NEAR(u, 1.0, 0);
  CHECK_NEAR(st.integ, i0 - 0.1 * dt, 1e-15);

  // k_c < 0 (the roll loop): a positive error lowers the output, so it is not frozen at u_max
  hx_pid_cfg neg = cfg;
  neg.kc = -2.0;
  hx_pid_preload(&neg, &st, 5.0, 0.0, 0.0);
  i0 = st.integ;
  hx_pid_update(&neg, &st, 0.1, 0.0, dt);
  CHECK(st.saturated == 1);
  CHECK_NEAR(st.integ, i0 + 0.1 * dt, 1e-15);
  hx_pid_update(&neg, &st, -0.1, 0.0, dt);  // negative error raises it: frozen
  CHECK_NEAR(st.integ, i0 + 0.1 * dt, 1e-15);

  // saturated low, the mirror image
  hx_pid_preload(&cfg, &st, -5.0, 0.0, 0.0);
  i0 = st.integ;
  hx_pid_update(&cfg, &st, -0.1, 0.0, dt);
  CHECK(st.saturated == -1);
  CHECK_NEAR(st.integ, i0, 0);
  hx_pid_update(&cfg, &st, 0.1, 0.0, dt);
  CHECK_NEAR(st.integ, i0 + 0.1 * dt, 1e-15);
}

/* the first output after a preload is the trim, with or without an integral */
static void test_preload(void)
{
  hx_pid_cfg cfg = {.kc = 24.19, .ti = 0.08299, .td = 0.01328, .n_filter = 10,
                    .u_min = 0, .u_max = 1000};  // Table 5's altitude gains
  hx_pid_state st;
  hx_pid_preload(&cfg, &st, 412.5, 0.3, 10.0);
  double u = hx_pid_update(&cfg, &st, 10.3, 10.0, 0.01);
  printf("preload: first output %.15g (trim 412.5)\n", u);
  CHECK_NEAR(u, 412.5, 1e-12);
  CHECK(st.saturated == 0);

  hx_pid_cfg pd = cfg;
  pd.ti = 0;  // no integral: the trim must go to the bias
  hx_pid_preload(&pd, &st, 412.5, -0.2, 10.0);
  CHECK_NEAR(hx_pid_update(&pd, &st, 9.8, 10.0, 0.01), 412.5, 1e-12);

  // a trim beyond the limits comes out clamped
  hx_pid_preload(&cfg, &st, 2000, 0, 10.0);
  CHECK_NEAR(hx_pid_update(&cfg, &st, 10.0, 10.0, 0.01), 1000, 0);
  CHECK(st.saturated == 1);
}

/* derivative on the measurement: a reference step changes the output by k_c only */
static void test_no_derivative_kick(void)
{
  hx_pid_cfg cfg = {.kc = 3.0, .td = 0.5, .n_filter = 10};
  hx_pid_state st;
  hx_pid_reset(&st);
  double dt = 0.01;
  double u0 = 0;
  for (int i = 0; i < 10; i++) u0 = hx_pid_update(&cfg, &st, 0.0, 0.2, dt);
  double u1 = hx_pid_update(&cfg, &st, 1.0, 0.2, dt);  // reference steps by 1
  printf("derivative: reference step of 1 moves u by %.15g (k_c = 3; on the error: %.1f)\n",
         u1 - u0, 3.0 + 3.0 * 0.5 / (0.05 + dt));
  CHECK_NEAR(u1 - u0, 3.0, 1e-12);

  // a measurement ramp of rate r: the filtered derivative settles at r exactly, and reaches
  // 1 - 1/e of it after one filter time constant T_d / N (to first order in dt)
  hx_pid_reset(&st);
  double r = 2.0, tf = cfg.td / cfg.n_filter, u = 0;
  long n_tf = lround(tf / dt);
  hx_pid_update(&cfg, &st, 0, 0, dt);
  for (long i = 1; i <= n_tf; i++) hx_pid_update(&cfg, &st, 0, r * i * dt, dt);
  double frac = st.d_filt / r;
  printf("derivative filter: %.4f of the rate after T_d/N (continuous 1 - 1/e = %.4f)\n", frac,
         1 - exp(-1));
  CHECK_NEAR(frac, 1 - exp(-1), 0.05);  // backward Euler: (1 + dt/tf)^-5 vs e^-1, dt/tf = 0.2
  CHECK_NEAR(frac, 1 - pow(1 + dt / tf, -(double)n_tf), 1e-12);
  for (long i = n_tf + 1; i <= 400; i++) u = hx_pid_update(&cfg, &st, 0, r * i * dt, dt);
  CHECK_NEAR(u, 3.0 * (0 - r * 400 * dt) - 3.0 * 0.5 * r, 1e-9);
}

/* non-finite inputs never give a non-finite output nor poison the state */
static void test_nonfinite(void)
{
  hx_pid_cfg cfg = {.kc = 2.0, .ti = 0.5, .td = 0.1, .n_filter = 8, .u_min = -10, .u_max = 10};
  const double bad[] = {NAN, INFINITY, -INFINITY, 1e308, -1e308};
  hx_pid_state st;
  hx_pid_reset(&st);
  int all_finite = 1, state_finite = 1;
  for (int i = 0; i < 5; i++) {
    for (int j = 0; j < 5; j++) {
      all_finite &= isfinite(hx_pid_update(&cfg, &st, bad[i], 0.1, 0.01)) != 0;
      all_finite &= isfinite(hx_pid_update(&cfg, &st, 0.1, bad[i], 0.01)) != 0;
      // a bad sample leaves no trace in the state, not even until the next good one
      state_finite &= isfinite(st.integ) && isfinite(st.d_filt) && isfinite(st.prev_meas);
      all_finite &= isfinite(hx_pid_update(&cfg, &st, 0.1, 0.0, bad[j])) != 0;
      all_finite &= isfinite(hx_pid_update(&cfg, &st, bad[i], bad[j], bad[j])) != 0;
      all_finite &= isfinite(hx_pid_update(&cfg, &st, 0.2, 0.1, 0.01)) != 0;
    }
  }
  CHECK(all_finite);
  CHECK(state_finite);
  CHECK(isfinite(st.integ) && isfinite(st.d_filt) && isfinite(st.prev_meas));
  // unlimited output and absurd gains: still finite
  hx_pid_cfg wild = {.kc = INFINITY, .ti = 1e-300, .td = 1e300};
  hx_pid_reset(&st);
  CHECK(isfinite(hx_pid_update(&wild, &st, 1, 0, 0.01)));
  CHECK(isfinite(hx_pid_update(&wild, &st, 1, 1e300, 0.01)));
  // a NaN measurement holds the integral output: a trimmed controller keeps its trim
  hx_pid_preload(&cfg, &st, 4.0, 0.0, 1.0);
  CHECK_NEAR(hx_pid_update(&cfg, &st, 1.0, NAN, 0.01), 4.0, 1e-12);
}

/* Table 5's gains, for the four-loop tests */
static hx_paperctl_cfg paper_cfg(void)
{
  hx_paperctl_cfg c = {.attitude_in_degrees = 1};
  c.loop[HX_LOOP_ALT] = (hx_pid_cfg){.kc = 24.19, .ti = 0.08299, .td = 0.01328};
  c.loop[HX_LOOP_PITCH] = (hx_pid_cfg){.kc = 0.001, .ti = 6.1, .td = 0.1};
  c.loop[HX_LOOP_ROLL] = (hx_pid_cfg){.kc = -0.00103, .ti = 6.3, .td = 0.04073};
  c.loop[HX_LOOP_YAW] = (hx_pid_cfg){.kc = 0.006, .ti = 20, .td = 0.4};
  return c;
}

/* a positive error in each loop drives its own output only, with Table 5's signs */
static void test_four_loop_signs(void)
{
  hx_paperctl_cfg cfg = paper_cfg();
  // expected (u_T, u_p, u_r, u_y) signs for a positive error in (altitude, roll, pitch, yaw)
  const int out[HX_NLOOPS] = {0, 2, 1, 3};
  const double sign[HX_NLOOPS] = {+1, -1, +1, +1};
  const double meas[4] = {10.0, 0.02, -0.03, 1.0};
  for (int l = 0; l < HX_NLOOPS; l++) {
    hx_paperctl_state st;
    for (int i = 0; i < HX_NLOOPS; i++) hx_pid_reset(&st.loop[i]);
    double ref[4] = {meas[0], meas[1], meas[2], meas[3]}, u[4];
    ref[l] += 0.01;
    hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
    for (int k = 0; k < 4; k++) {
      if (k == out[l]) {
        CHECK(u[k] * sign[l] > 0);
      } else {
        CHECK_NEAR(u[k], 0, 1e-15);
      }
    }
    printf("four loops: +0.01 %s error -> u[%d] = %+.6g\n", hx_loop_name(l), out[l], u[out[l]]);
  }
  CHECK_STR(hx_loop_name(HX_LOOP_PITCH), "pitch");
}

/* degrees per radian: hx_ctl does not link hx_math's functions */
#define DEG (180.0 / HX_PI)

/* a fresh (reset) four-loop state */
static void paper_reset(hx_paperctl_state *st)
{
  for (int i = 0; i < HX_NLOOPS; i++) hx_pid_reset(&st->loop[i]);
}

/* attitude errors enter in degrees when asked, altitude always in metres */
static void test_four_loop_units(void)
{
  hx_paperctl_cfg cfg = paper_cfg();
  hx_paperctl_state st;
  double u[4];
  const double meas[4] = {10, 0, 0, 0};
  const double ref[4] = {10.5, 0.01, 0.01, 0.01};
  paper_reset(&st);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  CHECK_NEAR(u[0], 24.19 * 0.5, 1e-12);
  CHECK_NEAR(u[1], 0.001 * 0.01 * DEG, 1e-15);
  CHECK_NEAR(u[2], -0.00103 * 0.01 * DEG, 1e-15);
  CHECK_NEAR(u[3], 0.006 * 0.01 * DEG, 1e-15);
  cfg.attitude_in_degrees = 0;
  paper_reset(&st);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  CHECK_NEAR(u[0], 24.19 * 0.5, 1e-12);
  CHECK_NEAR(u[1], 0.001 * 0.01, 1e-15);
  CHECK_NEAR(u[2], -0.00103 * 0.01, 1e-15);
  CHECK_NEAR(u[3], 0.006 * 0.01, 1e-15);
}

/* the yaw error is the short way round, and crossing the seam gives no derivative spike */
static void test_yaw_wrap(void)
{
  hx_paperctl_cfg cfg = paper_cfg();
  hx_paperctl_state st;
  double u[4];
  double meas[4] = {10, 0, 0, -179 / DEG}, ref[4] = {10, 0, 0, 179 / DEG};
  paper_reset(&st);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  CHECK_NEAR(u[3], 0.006 * -2.0, 1e-12);  // -2 deg, not +358
  meas[3] = 170 / DEG;
  ref[3] = -170 / DEG + 4 * HX_PI;  // two turns off: still +20 deg
  paper_reset(&st);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  CHECK_NEAR(u[3], 0.006 * 20.0, 1e-10);

  // hold yaw at 179.5 deg, then the vehicle turns 1 deg right, across +-180
  const double trim[4] = {0, 0, 0, 0};
  meas[3] = ref[3] = 179.5 / DEG;
  hx_paperctl_start(&cfg, &st, trim, ref, meas);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  meas[3] = -179.5 / DEG;
  hx_paperctl_update(&cfg, &st, ref, meas, 0.01, u);
  // P on -1 deg, D on +1 deg in 0.01 s (unfiltered): k_c (-1 - T_d 100)
  double expect = 0.006 * (-1.0 - 0.4 * 100.0);
  printf("yaw seam: u_y = %.6f (expected %.6f; a wrapped measurement would give %+.1f)\n", u[3],
         expect, 0.006 * (-1.0 + 0.4 * 35900.0));
  CHECK_NEAR(u[3], expect, 1e-9);
}

/* a trimmed start returns the trim on the first update, whatever the errors */
static void test_four_loop_start(void)
{
  hx_paperctl_cfg cfg = paper_cfg();
  for (int l = 0; l < HX_NLOOPS; l++) cfg.loop[l].n_filter = 10;
  hx_paperctl_state st;
  const double trim[4] = {412.5, 1.5, -2.5, 3.5};
  const double ref[4] = {10, 0.05, -0.04, 3.0}, meas[4] = {9.7, -0.02, 0.03, -3.0};
  double u[4];
  hx_paperctl_start(&cfg, &st, trim, ref, meas);
  hx_paperctl_update(&cfg, &st, ref, meas, 0.05, u);
  for (int k = 0; k < 4; k++) CHECK_NEAR(u[k], trim[k], 1e-9 * fabs(trim[k]));
  // and a hover at the reference stays at the trim: nothing integrates at zero error
  const double same[4] = {10, 0, 0, 0};
  hx_paperctl_start(&cfg, &st, trim, same, same);
  for (int i = 0; i < 1000; i++) hx_paperctl_update(&cfg, &st, same, same, 0.05, u);
  for (int k = 0; k < 4; k++) CHECK_NEAR(u[k], trim[k], 1e-9 * fabs(trim[k]));
}

int main(void)
{
  test_pi_closed_loop();
  test_anti_windup();
  test_freeze_direction();
  test_preload();
  test_no_derivative_kick();
  test_nonfinite();
  test_four_loop_signs();
  test_four_loop_units();
  test_yaw_wrap();
  test_four_loop_start();
  return hx_check_done();
}
