/* test_integ: the plant's integrators behind one interface (docs/model.md §5).
 *
 * Torque-free tumbling with a non-diagonal inertia conserves kinetic energy
 * and angular momentum; RK2 and RK4 show their orders; CVODE and RK4 agree;
 * failures are caught, counted and leave the state untouched; and the cost
 * of one 1 ms macro step is measured and printed.
 */
#include <math.h>
#include <string.h>
#include <time.h>

#include "hx_check.h"
#include "hx_testcfg.h"
#include "hx_dyn.h"
#include "hx_integ.h"
#include "hx_math.h"

/* a plant with gravity g, drag on or off */
static void plant(hx_plant_cfg *pc, double g, int drag)
{
  *pc = (hx_plant_cfg){0};
  hx_test_hexa_rotors(&pc->rotor, 3000);
  pc->gravity = g;
  pc->k_t = drag ? 4.8e-3 : 0;
  pc->k_r = drag ? 6.4e-5 : 0;
  pc->coupling = HX_COUPLING_FULL;
  pc->arm_hold = HX_HOLD_ZOH;
}

/* a 34 kg vehicle with a non-diagonal inertia about its CG and the CG off O */
static void heavy(hx_massprops *mp)
{
  static const double J[9] = {2.0, 0.3, -0.2, 0.3, 3.0, 0.15, -0.2, 0.15, 4.0};
  static const double c[3] = {0.05, -0.03, 0.12};
  memset(mp, 0, sizeof(*mp));
  mp->mass = 34.0;
  hx_m3_copy(mp->J_c, J);
  hx_v3_copy(mp->c, c);
}

/* an integrator of the given kind, or NULL (message printed) */
static hx_integ *integ(const hx_plant_cfg *pc, hx_integ_kind kind, double tol, int sub)
{
  hx_integ_cfg ic = {.kind = kind, .rtol = tol, .atol = tol, .max_steps = 100000, .substeps = sub};
  char err[256];
  hx_integ *ig = hx_integ_create(&ic, pc, hx_dyn_nx(pc), err, sizeof(err));
  if (!ig)
    fprintf(stderr, "hx_integ_create: %s\n", err);
  return ig;
}

/* seconds on a monotonic clock */
static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

//---------------------------------- interface -----------------------------------------------------

/* names, and a bad configuration refused with a message */
static void test_create(void)
{
  hx_plant_cfg pc;
  char err[256];
  plant(&pc, 9.806, 1);
  CHECK_STR(hx_integ_name(HX_INTEG_CVODE), "cvode");
  CHECK_STR(hx_integ_name(HX_INTEG_RK2), "rk2");
  CHECK_STR(hx_integ_name(HX_INTEG_RK4), "rk4");

  hx_integ_cfg ic = {.kind = HX_INTEG_CVODE, .rtol = 1e-8, .atol = 1e-8, .max_steps = 500};
  err[0] = 0;
  CHECK(hx_integ_create(&ic, &pc, HX_NX_BASE + 1, err, sizeof(err)) == NULL);
  CHECK(strstr(err, "state length") != NULL);
  ic.rtol = 0;
  err[0] = 0;
  CHECK(hx_integ_create(&ic, &pc, HX_NX_BASE, err, sizeof(err)) == NULL);
  CHECK(strstr(err, "rtol") != NULL);
  ic.kind = HX_INTEG_RK4;
  ic.substeps = 0;
  err[0] = 0;
  CHECK(hx_integ_create(&ic, &pc, HX_NX_BASE, err, sizeof(err)) == NULL);
  CHECK(strstr(err, "substeps") != NULL);

  ic.substeps = 3;
  hx_integ *ig = hx_integ_create(&ic, &pc, HX_NX_BASE, err, sizeof(err));
  CHECK(ig != NULL);
  hx_integ_destroy(ig);
  hx_integ_destroy(NULL);
}

//---------------------------------- invariants ----------------------------------------------------

typedef struct {
  double e_err;   /* largest relative change of the kinetic energy */
  double h_err;   /* largest relative change of |J w| */
  double hw_err;  /* largest relative change of the world vector R J w */
  double q_err;   /* largest |1 - |q|| after a step */
  double qdrift;  /* the integrator's own max_qnorm_err */
} tumble_result;

/* torque-free tumbling (no gravity, rotors off, no drag) for T s in macro steps of dt */
static void tumble(hx_integ_kind kind, double tol, int sub, double dt, double T, tumble_result *res)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double x[HX_NX_MAX] = {0}, R[9], Jw[3], Hw0[3], Hw[3];
  plant(&pc, 0, 0);
  heavy(&mp);
  memset(&in, 0, sizeof(in));
  in.mp = mp;
  hx_q_from_euler(x + 6, 0.3, -0.4, 1.0);
  /* mostly about the intermediate axis, the unstable one: the tumble is violent */
  x[10] = 0.1;
  x[11] = 2.0;
  x[12] = -0.1;
  hx_m3_mulv(Jw, mp.J_c, x + 10);
  double e0 = 0.5 * hx_v3_dot(x + 10, Jw), h0 = hx_v3_norm(Jw);
  hx_q_to_m3(R, x + 6);
  hx_m3_mulv(Hw0, R, Jw);

  memset(res, 0, sizeof(*res));
  hx_integ *ig = integ(&pc, kind, tol, sub);
  int n = (int)lround(T / dt);
  for (int k = 0; k < n; k++) {
    in.t0 = k * dt;
    if (hx_integ_step(ig, &in, k * dt, dt, x) != 0) {
      CHECK(0);
      break;
    }
    hx_m3_mulv(Jw, mp.J_c, x + 10);
    hx_q_to_m3(R, x + 6);
    hx_m3_mulv(Hw, R, Jw);
    double d[3];
    hx_v3_sub(d, Hw, Hw0);
    res->e_err = fmax(res->e_err, fabs(0.5 * hx_v3_dot(x + 10, Jw) / e0 - 1));
    res->h_err = fmax(res->h_err, fabs(hx_v3_norm(Jw) / h0 - 1));
    res->hw_err = fmax(res->hw_err, hx_v3_norm(d) / h0);
    res->q_err = fmax(res->q_err, fabs(sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]) - 1));
  }
  res->qdrift = hx_integ_get_stats(ig)->max_qnorm_err;
  hx_integ_destroy(ig);
}

/* kinetic energy and |H| conserved to 1e-8 over 100 s by CVODE at a tight tolerance, in the
 * co-simulation's own 1 ms macro steps (each one a re-initialisation, so CVODE's local error,
 * about the tolerance per step, adds up 1e5 times: hence rtol = atol = 1e-14); the world
 * vector R J w as well; the quaternion stays unit */
static void test_tumble(void)
{
  tumble_result r;
  tumble(HX_INTEG_CVODE, 1e-14, 1, 1e-3, 100.0, &r);
  printf("tumble 100 s cvode 1e-14: dE/E %.2e, d|H|/|H| %.2e, |dH_W|/|H| %.2e, |q|-1 %.1e, "
         "drift before renormalising %.1e\n", r.e_err, r.h_err, r.hw_err, r.q_err, r.qdrift);
  CHECK(r.e_err <= 1e-8);
  CHECK(r.h_err <= 1e-8);
  CHECK(r.hw_err <= 1e-8);
  CHECK(r.q_err <= 1e-15);
  CHECK(r.qdrift <= 1e-12);

  tumble(HX_INTEG_RK4, 0, 1, 1e-3, 100.0, &r);
  printf("tumble 100 s rk4 (1 ms): dE/E %.2e, d|H|/|H| %.2e, |dH_W|/|H| %.2e\n", r.e_err, r.h_err,
         r.hw_err);
  CHECK(r.e_err <= 1e-8);
  CHECK(r.h_err <= 1e-8);
}

//---------------------------------- convergence order ---------------------------------------------

/* a busy 1 s run in the paper's 0.05 s macro steps: rotors off trim, motor lag, drag and wind,
 * and a foh mass-property input with every rate set (so the right-hand side depends on t) */
static void busy_run(hx_integ_kind kind, int sub, double *x)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  plant(&pc, 9.806, 1);
  pc.rotor.tau_m = 0.04;
  pc.arm_hold = HX_HOLD_FOH;
  pc.wind.steady[0] = 2;
  pc.wind.steady[1] = -1;
  heavy(&mp);
  const double cd[3] = {0.01, 0.02, -0.01}, h[3] = {0.5, -0.3, 0.2}, hd[3] = {-1, 2, 0.7};
  const double Jd[9] = {0.3, -0.1, 0.0, -0.1, -0.2, 0.4, 0.0, 0.4, 0.1};
  hx_v3_copy(mp.cd, cd);
  hx_v3_copy(mp.h_rel, h);
  hx_v3_copy(mp.h_rel_dot, hd);
  hx_m3_copy(mp.J_c_dot, Jd);

  double u[4], w[6], p0[3] = {0, 0, -10}, e0[3] = {0.1, -0.05, 0.3};
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == 0);
  hx_dyn_init_state(&pc, &mp, p0, e0, w, x);
  x[10] = 0.3;
  x[11] = -0.4;
  x[12] = 0.5;
  u[1] += 8;
  u[2] -= 5;
  u[3] += 20;
  memset(&in, 0, sizeof(in));
  hx_mix(&pc.rotor, u, in.omega_cmd);
  in.mp = mp;
  hx_integ *ig = integ(&pc, kind, 1e-13, sub);
  for (int k = 0; k < 20; k++) {
    in.t0 = 0.05 * k;
    CHECK(hx_integ_step(ig, &in, 0.05 * k, 0.05, x) == 0);
  }
  hx_integ_destroy(ig);
}

/* largest difference of two states, the rotor speeds scaled to rad/s of order 1 */
static double state_err(const double *a, const double *b, int nx)
{
  double e = 0;
  for (int i = 0; i < nx; i++)
    e = fmax(e, fabs(a[i] - b[i]) / (i >= HX_NX_BASE ? 1000.0 : 1.0));
  return e;
}

/* halving the step divides the error by 4 (Heun RK2) and by 16 (RK4), once the step is in the
 * asymptotic range: the last two halvings (0.05 s / 8 -> / 16 -> / 32) are checked to 10 % */
static void test_orders(void)
{
  double ref[HX_NX_MAX], xc[HX_NX_MAX], x[HX_NX_MAX];
  int nx = HX_NX_BASE + 6;
  busy_run(HX_INTEG_RK4, 512, ref);
  busy_run(HX_INTEG_CVODE, 1, xc);
  printf("busy run: |rk4(512) - cvode(1e-13)| = %.2e\n", state_err(ref, xc, nx));
  CHECK(state_err(ref, xc, nx) < 1e-9);

  const hx_integ_kind kinds[2] = {HX_INTEG_RK2, HX_INTEG_RK4};
  for (int k = 0; k < 2; k++) {
    double e[6];
    for (int j = 0; j < 6; j++) {
      busy_run(kinds[k], 1 << j, x);
      e[j] = state_err(x, ref, nx);
    }
    printf("%s errors, substeps 1..32: %.2e %.2e %.2e %.2e %.2e %.2e; ratios %.2f %.2f %.2f %.2f %.2f\n",
           hx_integ_name(kinds[k]), e[0], e[1], e[2], e[3], e[4], e[5], e[0] / e[1], e[1] / e[2],
           e[2] / e[3], e[3] / e[4], e[4] / e[5]);
    double want = k == 0 ? 4.0 : 16.0;
    for (int j = 3; j < 5; j++)
      CHECK(fabs(e[j] / e[j + 1] / want - 1) < 0.1);
  }
}

//---------------------------------- failures ------------------------------------------------------

/* a failed step returns < 0, is counted, leaves x untouched, and the next good step works */
static void test_failures(void)
{
  const hx_integ_kind kinds[3] = {HX_INTEG_CVODE, HX_INTEG_RK2, HX_INTEG_RK4};
  for (int k = 0; k < 3; k++) {
    hx_plant_cfg pc;
    hx_massprops mp;
    hx_plant_input in;
    double x[HX_NX_MAX] = {0}, keep[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
    plant(&pc, 9.806, 1);
    heavy(&mp);
    memset(&in, 0, sizeof(in));
    in.mp = mp;
    hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
    hx_integ *ig = integ(&pc, kinds[k], 1e-8, 2);

    /* a non-finite state */
    x[4] = NAN;
    memcpy(keep, x, sizeof(keep));
    CHECK(hx_integ_step(ig, &in, 0, 1e-3, x) < 0);
    CHECK(memcmp(keep, x, sizeof(keep)) == 0);
    CHECK(hx_integ_get_stats(ig)->failures == 1);
    CHECK(hx_integ_last_error(ig)[0] != '\0');
    x[4] = 0;

    /* a singular inertia: the rotation cannot be solved */
    hx_m3_zero(in.mp.J_c);
    memcpy(keep, x, sizeof(keep));
    CHECK(hx_integ_step(ig, &in, 0, 1e-3, x) < 0);
    CHECK(memcmp(keep, x, sizeof(keep)) == 0);
    CHECK(hx_integ_get_stats(ig)->failures == 2);

    /* a bad macro step */
    in.mp = mp;
    CHECK(hx_integ_step(ig, &in, 0, 0, x) < 0);
    CHECK(hx_integ_step(ig, &in, 0, -1e-3, x) < 0);
    CHECK(hx_integ_get_stats(ig)->failures == 4);

    /* an overflow on the way (a huge rotor speed): non-finite derivative or state */
    in.omega_cmd[0] = 1e200;
    memcpy(keep, x, sizeof(keep));
    CHECK(hx_integ_step(ig, &in, 0, 1e-3, x) < 0);
    CHECK(memcmp(keep, x, sizeof(keep)) == 0);
    CHECK(hx_integ_get_stats(ig)->failures == 5);
    in.omega_cmd[0] = 0;

    /* and it recovers */
    CHECK(hx_integ_step(ig, &in, 0, 1e-3, x) == 0);
    CHECK(hx_integ_last_error(ig)[0] == '\0');
    CHECK_NEAR(x[5], 9.806 * 1e-3, 1e-9);
    CHECK(hx_integ_get_stats(ig)->macro_steps == 6);
    CHECK(hx_integ_get_stats(ig)->failures == 5);
    printf("%s failures caught: %ld of %ld\n", hx_integ_name(kinds[k]),
           hx_integ_get_stats(ig)->failures, hx_integ_get_stats(ig)->macro_steps);
    hx_integ_destroy(ig);
  }

  /* CVODE running out of steps is a failure too, with CVODE's own message */
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double x[HX_NX_MAX] = {0}, keep[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
  char err[256];
  plant(&pc, 9.806, 1);
  heavy(&mp);
  memset(&in, 0, sizeof(in));
  in.mp = mp;
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  x[11] = 3;
  hx_integ_cfg ic = {.kind = HX_INTEG_CVODE, .rtol = 1e-12, .atol = 1e-12, .max_steps = 2};
  hx_integ *ig = hx_integ_create(&ic, &pc, HX_NX_BASE, err, sizeof(err));
  memcpy(keep, x, sizeof(keep));
  CHECK(hx_integ_step(ig, &in, 0, 1e-3, x) < 0);
  CHECK(memcmp(keep, x, sizeof(keep)) == 0);
  CHECK(hx_integ_get_stats(ig)->failures == 1);
  printf("cvode out of steps: \"%s\"\n", hx_integ_last_error(ig));
  CHECK(strstr(hx_integ_last_error(ig), "CVode") != NULL);
  hx_integ_destroy(ig);
}

/* CVODE carries its history on across macro steps only while the right-hand side goes on
 * smoothly: a run whose commands change every 10 steps matches RK4 in fine sub-steps, and so
 * does one whose caller changes the state between steps (the change is not lost to the
 * history) */
static void test_cvode_carry_on(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double xc[HX_NX_MAX], xr[HX_NX_MAX], u[4], w[6], p0[3] = {0, 0, -10}, e0[3] = {0.1, 0, 0};
  int nx = HX_NX_BASE + 6;
  plant(&pc, 9.806, 1);
  pc.rotor.tau_m = 0.04;
  heavy(&mp);
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == 0);
  hx_dyn_init_state(&pc, &mp, p0, e0, w, xc);
  memcpy(xr, xc, sizeof(xr));
  memset(&in, 0, sizeof(in));
  in.mp = mp;
  hx_integ *cv = integ(&pc, HX_INTEG_CVODE, 1e-12, 1), *rk = integ(&pc, HX_INTEG_RK4, 0, 64);
  for (int k = 0; k < 100; k++) {
    double uk[4] = {u[0] + (k / 10 % 2 ? 5 : -5), u[1], u[2] + 2, u[3]};
    hx_mix(&pc.rotor, uk, in.omega_cmd);
    if (k == 55) {
      xc[10] += 0.2;
      xr[10] += 0.2;
    }
    CHECK(hx_integ_step(cv, &in, k * 1e-3, 1e-3, xc) == 0);
    CHECK(hx_integ_step(rk, &in, k * 1e-3, 1e-3, xr) == 0);
  }
  printf("cvode carried on over 100 steps, commands changed every 10, state changed once: "
         "|cvode - rk4(64)| %.2e\n", state_err(xc, xr, nx));
  CHECK(state_err(xc, xr, nx) < 1e-9);
  CHECK(xc[10] > 0.15);
  hx_integ_destroy(cv);
  hx_integ_destroy(rk);
}

/* the counters: macro steps and right-hand sides (RK2 2 per sub-step, RK4 4) */
static void test_stats(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
  plant(&pc, 9.806, 1);
  heavy(&mp);
  memset(&in, 0, sizeof(in));
  in.mp = mp;
  for (int kind = HX_INTEG_RK2; kind <= HX_INTEG_RK4; kind++) {
    hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
    hx_integ *ig = integ(&pc, kind, 0, 3);
    for (int k = 0; k < 10; k++)
      CHECK(hx_integ_step(ig, &in, k * 1e-3, 1e-3, x) == 0);
    const hx_integ_stats *st = hx_integ_get_stats(ig);
    CHECK(st->macro_steps == 10);
    CHECK(st->rhs_evals == 10 * 3 * (kind == HX_INTEG_RK2 ? 2 : 4));
    CHECK(st->failures == 0);
    hx_integ_destroy(ig);
  }
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  hx_integ *ig = integ(&pc, HX_INTEG_CVODE, 1e-8, 1);
  for (int k = 0; k < 10; k++)
    CHECK(hx_integ_step(ig, &in, k * 1e-3, 1e-3, x) == 0);
  CHECK(hx_integ_get_stats(ig)->macro_steps == 10);
  /* at least one per macro step: the input is the same throughout, so after the first step
   * CVODE carries on with its history instead of restarting (a restart costs two or more) */
  CHECK(hx_integ_get_stats(ig)->rhs_evals >= 10);
  CHECK(hx_integ_get_stats(ig)->internal_steps >= 10);
  hx_integ_destroy(ig);

  /* the caller's t0 = k dt is the last step's t0 + dt only to round-off (at about a third of
   * the steps): CVODE carries on all the same, re-initialised once, at the start */
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  ig = integ(&pc, HX_INTEG_CVODE, 1e-8, 1);
  for (int k = 0; k < 1000; k++)
    CHECK(hx_integ_step(ig, &in, k * 1e-3, 1e-3, x) == 0);
  printf("cvode, 1000 steps of the same input: %ld re-initialisations, %.2f internal steps and "
         "%.2f right-hand sides a step\n", hx_integ_get_stats(ig)->reinits,
         hx_integ_get_stats(ig)->internal_steps / 1000.0, hx_integ_get_stats(ig)->rhs_evals / 1000.0);
  CHECK(hx_integ_get_stats(ig)->reinits == 1);
  hx_integ_destroy(ig);
}

//---------------------------------- cost ----------------------------------------------------------

/* the co-simulation's case: hover with a moving arm (foh samples every step), rotor commands
 * changing every step; cost per 1 ms macro step, best of 3 runs of 2000 steps */
static double cost_us(hx_integ_kind kind, double tol, int sub, double *rhs_per_step)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double best = INFINITY;
  plant(&pc, 9.806, 1);
  pc.arm_hold = HX_HOLD_FOH;
  for (int rep = 0; rep < 3; rep++) {
    double x[HX_NX_MAX], u[4], w[6], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
    heavy(&mp);
    CHECK(hx_dyn_trim(&pc, &mp, u, w) == 0);
    hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
    hx_integ *ig = integ(&pc, kind, tol, sub);
    memset(&in, 0, sizeof(in));
    double t_start = now();
    for (int k = 0; k < 2000; k++) {
      double t = k * 1e-3, s = sin(2 * HX_PI * 0.5 * t), cs = cos(2 * HX_PI * 0.5 * t);
      double uk[4] = {u[0], u[1] + 2 * s, u[2] - 2 * s, u[3] + cs};
      in.t0 = t;
      hx_mix(&pc.rotor, uk, in.omega_cmd);
      in.mp = mp;
      in.mp.c[0] = mp.c[0] + 0.02 * s;
      in.mp.cd[0] = 0.02 * 2 * HX_PI * 0.5 * cs;
      in.mp.h_rel[1] = 0.5 * s;
      in.mp.h_rel_dot[1] = 0.5 * 2 * HX_PI * 0.5 * cs;
      if (hx_integ_step(ig, &in, t, 1e-3, x) != 0) {
        CHECK(0);
        break;
      }
    }
    best = fmin(best, (now() - t_start) / 2000 * 1e6);
    *rhs_per_step = (double)hx_integ_get_stats(ig)->rhs_evals / 2000;
    hx_integ_destroy(ig);
  }
  return best;
}

/* print the cost of a macro step (no pass/fail: the machine's speed is not the code's) */
static void test_cost(void)
{
  double rhs, us;
  const double tols[4] = {1e-6, 1e-8, 1e-10, 1e-12};
  for (int i = 0; i < 4; i++) {
    us = cost_us(HX_INTEG_CVODE, tols[i], 1, &rhs);
    printf("cost per 1 ms macro step: cvode %.0e: %.2f us, %.1f rhs\n", tols[i], us, rhs);
  }
  us = cost_us(HX_INTEG_RK2, 0, 1, &rhs);
  printf("cost per 1 ms macro step: rk2 x1: %.2f us, %.1f rhs\n", us, rhs);
  us = cost_us(HX_INTEG_RK4, 0, 1, &rhs);
  printf("cost per 1 ms macro step: rk4 x1: %.2f us, %.1f rhs\n", us, rhs);
}

int main(void)
{
  test_create();
  test_tumble();
  test_orders();
  test_failures();
  test_stats();
  test_cvode_carry_on();
  test_cost();
  return hx_check_done();
}
