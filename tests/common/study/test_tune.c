/* test_tune: Ziegler-Nichols search on plain C plants of known ultimate gain.
 *
 * Third-order lag G(s) = 1/(s+1)^3 under continuous P control (the test
 * integrates it itself, classic RK4 at 1 ms, the control law evaluated inside
 * every stage): the loop reaches -180 deg at w_u = sqrt(3) rad/s where
 * |G| = 1/8, so K_u = 8 and T_u = 2 pi / sqrt(3) = 3.6276 s. The search must
 * find both to 1 %: the bisection stops at a 0.5 % bracket, and the per-cycle
 * amplitude ratio, read after the transient over some 15 cycles, changes sign
 * exactly at K_u (the other closed-loop pole, real, has long died out), so
 * what is left is the bracket and the 1 ms sampling of the extrema (< 0.1 %).
 * A pure double integrator 1/s^2 is marginal at every gain (no -180 deg
 * crossing, no finite K_u) and must be refused, as must 1/(s^2 (0.1 s + 1)),
 * unstable at every gain (from k = 0.5 on: below that its oscillation is too slow
 * for a 60 s run, which is a refusal of its own).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hx_check.h"
#include "hx_tune.h"

#define DT 1e-3
#define DURATION 60.0
#define NSAMP ((int)(DURATION / DT))

/* the test plants */
typedef enum { LAG3, DOUBLE_INTEGRATOR, DI_LAG } plant_kind;

/* x' for the plant under u = k (1 - y), unit step reference */
static void deriv(plant_kind p, double k, const double *x, double *xd)
{
  if (p == LAG3) {
    xd[0] = -x[0] + k * (1.0 - x[2]);
    xd[1] = -x[1] + x[0];
    xd[2] = -x[2] + x[1];
  } else if (p == DOUBLE_INTEGRATOR) {
    xd[0] = k * (1.0 - x[1]);   // x0 = y', x1 = y
    xd[1] = x[0];
    xd[2] = 0;
  } else {
    xd[0] = (k * (1.0 - x[2]) - x[0]) / 0.1;   // x0 = lagged input, x1 = y', x2 = y
    xd[1] = x[0];
    xd[2] = x[1];
  }
}

/* index of y in the state */
static int y_index(plant_kind p)
{
  return p == DOUBLE_INTEGRATOR ? 1 : 2;
}

/* one RK4 step */
static void rk4(plant_kind p, double k, double *x)
{
  double k1[3], k2[3], k3[3], k4[3], t[3];
  deriv(p, k, x, k1);
  for (int i = 0; i < 3; i++) t[i] = x[i] + 0.5 * DT * k1[i];
  deriv(p, k, t, k2);
  for (int i = 0; i < 3; i++) t[i] = x[i] + 0.5 * DT * k2[i];
  deriv(p, k, t, k3);
  for (int i = 0; i < 3; i++) t[i] = x[i] + DT * k3[i];
  deriv(p, k, t, k4);
  for (int i = 0; i < 3; i++) x[i] += DT / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* the callback plant: e = 1 - y from the step on */
static int plant(void *ctx, double k, hx_tune_trace *tr, char *err, size_t errlen)
{
  plant_kind p = *(const plant_kind *)ctx;
  double x[3] = {0, 0, 0};
  (void)err;
  (void)errlen;
  tr->dt = DT;
  tr->step = 1.0;
  for (tr->n = 0; tr->n < tr->cap; tr->n++) {
    tr->e[tr->n] = 1.0 - x[y_index(p)];
    if (!isfinite(tr->e[tr->n]) || fabs(tr->e[tr->n]) > 1e6)
      break;
    rk4(p, k, x);
  }
  return 0;
}

/* run the search on a plant from a start gain */
static int search(plant_kind p, double k0, double k_min, hx_tune_result *res)
{
  hx_tune_cfg cfg;
  hx_tune_trace tr = {0};
  tr.cap = NSAMP;
  tr.e = malloc(sizeof(double) * (size_t)NSAMP);
  hx_tune_defaults(&cfg, k0);
  if (k_min > 0)
    cfg.k_min = k_min;
  int r = hx_tune_search(&cfg, plant, &p, &tr, NULL, NULL, res);
  free(tr.e);
  return r;
}

/* K_u and T_u of the third-order lag, from below and from above */
static void test_lag3(void)
{
  hx_tune_result res;
  double k0[] = {1.0, 50.0};
  for (int i = 0; i < 2; i++) {
    CHECK(search(LAG3, k0[i], 0, &res) == 0);
    CHECK(res.found);
    CHECK_REL(res.ku, 8.0, 0.01, 0);
    CHECK_REL(res.tu, 2.0 * M_PI / sqrt(3.0), 0.01, 0);
    printf("lag3 from k0 = %g: K_u = %.5f (8), T_u = %.5f s (%.5f), %d runs\n", k0[i], res.ku,
           res.tu, 2.0 * M_PI / sqrt(3.0), res.runs);
  }
}

/* no finite K_u: refused with a reason */
static void test_refusals(void)
{
  hx_tune_result res;
  int r = search(DOUBLE_INTEGRATOR, 1.0, 0, &res);
  CHECK(r == 1);
  CHECK(!res.found);
  CHECK(strstr(res.reason, "no finite K_u") != NULL);
  printf("double integrator: %s\n", res.reason);
  CHECK(search(DI_LAG, 1.0, 0.5, &res) == 1);
  CHECK(strstr(res.reason, "unstable at every gain") != NULL);
  printf("double integrator + lag: %s\n", res.reason);
}

/* the classifier on hand-made traces */
static void test_classify(void)
{
  double e[4000];
  hx_tune_trace tr = {e, 4000, 4000, 0.01, 1.0, 0};
  hx_tune_cfg cfg;
  hx_tune_verdict v;
  double growth[] = {-0.05, 0.0, 0.05};
  hx_tune_class want[] = {HX_TUNE_DECAYING, HX_TUNE_SUSTAINED, HX_TUNE_GROWING};
  hx_tune_defaults(&cfg, 1.0);
  for (int j = 0; j < 3; j++) {
    for (int i = 0; i < 4000; i++)
      e[i] = exp(growth[j] * i * 0.01) * cos(2.0 * M_PI * i * 0.01 / 2.5);
    hx_tune_classify(&tr, &cfg, &v);
    CHECK(v.cls == want[j]);
    CHECK_REL(v.ratio, exp(growth[j] * 2.5), 1e-3, 0);
    CHECK_REL(v.period, 2.5, 0.01, 0);
  }
  for (int i = 0; i < 4000; i++)
    e[i] = exp(-i * 0.01);
  hx_tune_classify(&tr, &cfg, &v);
  CHECK(v.cls == HX_TUNE_DECAYING);
  tr.n = 50;
  for (int i = 0; i < 50; i++)
    e[i] = cos(i * 0.01);
  hx_tune_classify(&tr, &cfg, &v);
  CHECK(v.cls == HX_TUNE_SHORT);
}

/* the rules of docs/model.md §6 */
static void test_rules(void)
{
  double kc, ti, td;
  CHECK(hx_tune_rule('p', 10, 2, &kc, &ti, &td) == 0);
  CHECK_NEAR(kc, 5.0, 1e-12);
  CHECK(ti == 0 && td == 0);
  CHECK(hx_tune_rule('i', 10, 2.4, &kc, &ti, &td) == 0);
  CHECK_NEAR(kc, 4.5, 1e-12);
  CHECK_NEAR(ti, 2.0, 1e-12);
  CHECK(hx_tune_rule('d', 10, 2, &kc, &ti, &td) == 0);
  CHECK_NEAR(kc, 6.0, 1e-12);
  CHECK_NEAR(ti, 1.0, 1e-12);
  CHECK_NEAR(td, 0.25, 1e-12);
  CHECK(hx_tune_rule('x', 10, 2, &kc, &ti, &td) == -1);
}

int main(void)
{
  test_classify();
  test_rules();
  test_lag3();
  test_refusals();
  return hx_check_done();
}
