/* test_traj: trajectories, their analytic derivatives, the random kind and the bounds.
 *
 * Derivatives are checked against central differences with h = 1e-5 s: the
 * truncation error is h^2/6 |f'''| (at most about 1e-7 for these functions)
 * and the rounding error about eps |f| / h (1e-11), so 1e-6 relative to each
 * function's own scale separates a right derivative from any wrong one.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_check.h"
#include "hx_traj.h"

/* one trajectory of each kind, as the tests use them */
static hx_traj make_sine(void)
{
  return (hx_traj){.kind = HX_TRAJ_SINE, .t0 = 0.5, .offset = 2.0, .amplitude = 0.7,
                   .freq = 1.3, .phase = 0.4};
}

/* steps 0 -> 1 -> -0.5 -> 2, blended over 0.4 s, the first change 1 s after t0 */
static hx_traj make_steps(double rise)
{
  hx_traj tr = {.kind = HX_TRAJ_STEPS, .t0 = 0.25, .n = 4, .rise = rise};
  const double t[4] = {0, 1, 2, 3.5}, v[4] = {0, 1, -0.5, 2};
  memcpy(tr.t, t, sizeof(t));
  memcpy(tr.v, v, sizeof(v));
  return tr;
}

/* waypoints through five points */
static hx_traj make_waypoints(void)
{
  hx_traj tr = {.kind = HX_TRAJ_WAYPOINTS, .t0 = 0.1, .n = 5};
  const double t[5] = {0.5, 1.0, 2.5, 3.0, 4.0}, v[5] = {-0.2, 1.2, 0.3, 0.3, -1.0};
  memcpy(tr.t, t, sizeof(t));
  memcpy(tr.v, v, sizeof(v));
  return tr;
}

/* bounded random in [-1, 3] up to 2 Hz */
static hx_traj make_random(unsigned seed)
{
  hx_traj tr = {.kind = HX_TRAJ_RANDOM, .t0 = 0.3, .freq = 2.0, .lo = -1.0, .hi = 3.0,
                .seed = seed};
  hx_traj_prepare(&tr);
  return tr;
}

/* largest central-difference mismatch of v' and v'' over [t_a, t_b], relative to scale */
static double fd_mismatch(const hx_traj *tr, double t_a, double t_b, double scale_d,
                          double scale_dd)
{
  const double h = 1e-5;
  double worst = 0;
  for (double t = t_a; t < t_b; t += 0.0131) {
    double vp, vm, dp, dm, v, vd, vdd;
    hx_traj_eval(tr, t, &v, &vd, &vdd);
    hx_traj_eval(tr, t + h, &vp, &dp, NULL);
    hx_traj_eval(tr, t - h, &vm, &dm, NULL);
    double e1 = fabs((vp - vm) / (2 * h) - vd) / scale_d;
    double e2 = fabs((dp - dm) / (2 * h) - vdd) / scale_dd;
    if (e1 > worst) worst = e1;
    if (e2 > worst) worst = e2;
  }
  return worst;
}

/* analytic rates match central differences for every kind */
static void test_derivatives(void)
{
  hx_traj c = {.kind = HX_TRAJ_CONST, .offset = 1.5};
  hx_traj s = make_sine(), st = make_steps(0.4), stov = make_steps(1.3), w = make_waypoints();
  hx_traj r = make_random(7);
  double ws = 2 * M_PI * 1.3, wr = 2 * M_PI * 2.0;
  // each range starts past t0, where sine and random begin with a kink
  double e_c = fd_mismatch(&c, 0.0, 5.0, 1, 1);
  double e_s = fd_mismatch(&s, 0.51, 5.0, 0.7 * ws, 0.7 * ws * ws);
  double e_st = fd_mismatch(&st, 0.0, 5.0, 1.875 * 2.5 / 0.4, 5.77 * 2.5 / 0.16);
  double e_ov = fd_mismatch(&stov, 0.0, 6.0, 1.875 * 2.5 / 1.3, 5.77 * 2.5 / 1.69);
  double e_w = fd_mismatch(&w, 0.0, 5.0, 1.875 * 1.4 / 0.5, 5.77 * 1.4 / 0.25);
  double e_r = fd_mismatch(&r, 0.31, 20.0, 2 * wr, 2 * wr * wr);
  printf("derivatives vs central differences (relative): const %.1e sine %.1e steps %.1e "
         "overlapping steps %.1e waypoints %.1e random %.1e\n", e_c, e_s, e_st, e_ov, e_w, e_r);
  CHECK(e_c == 0);
  CHECK(e_s < 1e-6);
  CHECK(e_st < 1e-6);
  CHECK(e_ov < 1e-6);
  CHECK(e_w < 1e-6);
  CHECK(e_r < 1e-6);
}

/* the values the kinds are defined by: levels, blend midpoints, waypoints, the start hold */
static void test_values(void)
{
  double v, vd, vdd;
  hx_traj s = make_sine();
  hx_traj_eval(&s, 0.0, &v, &vd, &vdd);  // before t0: the t0 value, at rest
  CHECK_NEAR(v, 2.0 + 0.7 * sin(0.4), 1e-15);
  CHECK(vd == 0 && vdd == 0);
  hx_traj_eval(&s, 0.5 + 1 / 1.3, &v, NULL, NULL);  // one period on
  CHECK_NEAR(v, 2.0 + 0.7 * sin(0.4), 1e-12);

  hx_traj st = make_steps(0.4);
  hx_traj_eval(&st, 0.0, &v, NULL, NULL);
  CHECK_NEAR(v, 0, 0);
  hx_traj_eval(&st, 0.25 + 1 + 0.2, &v, &vd, NULL);  // half way through the first blend
  CHECK_NEAR(v, 0.5, 1e-15);
  CHECK_NEAR(vd, 1.875 / 0.4, 1e-12);  // the quintic's peak rate 15/8 per rise
  hx_traj_eval(&st, 0.25 + 2 + 0.41, &v, &vd, &vdd);  // past the second blend
  CHECK_NEAR(v, -0.5, 1e-15);
  CHECK(vd == 0 && vdd == 0);
  hx_traj_eval(&st, 100, &v, NULL, NULL);
  CHECK_NEAR(v, 2, 0);

  hx_traj ideal = make_steps(0);
  hx_traj_eval(&ideal, 0.25 + 1 - 1e-12, &v, NULL, NULL);
  CHECK_NEAR(v, 0, 0);
  hx_traj_eval(&ideal, 0.25 + 1, &v, &vd, NULL);  // the new value from its time on
  CHECK_NEAR(v, 1, 0);
  CHECK(vd == 0);

  hx_traj w = make_waypoints();
  for (int i = 0; i < w.n; i++) {
    hx_traj_eval(&w, w.t0 + w.t[i], &v, &vd, &vdd);
    CHECK_NEAR(v, w.v[i], 1e-14);
    CHECK_NEAR(vd, 0, 1e-12);
    CHECK_NEAR(vdd, 0, 1e-9);
  }
  hx_traj_eval(&w, 0.0, &v, NULL, NULL);
  CHECK_NEAR(v, -0.2, 0);
  hx_traj_eval(&w, 50.0, &v, &vd, &vdd);
  CHECK_NEAR(v, -1.0, 0);
  CHECK(vd == 0 && vdd == 0);

  hx_traj c = {.kind = HX_TRAJ_CONST, .offset = -3.25};
  hx_traj_eval(&c, 12.0, &v, &vd, &vdd);
  CHECK(v == -3.25 && vd == 0 && vdd == 0);
  hx_traj_eval(&c, 1.0, NULL, NULL, NULL);  // every output may be NULL
}

/* random: inside [lo, hi] over a long run, using the range, and fixed by its seed */
static void test_random(void)
{
  hx_traj r = make_random(12345), again = make_random(12345), other = make_random(12346);
  double lo = INFINITY, hi = -INFINITY;
  int same = 1, differs = 0;
  for (long i = 0; i <= 2000000; i++) {
    double t = i * 5e-4, v, v2, v3;  // 1000 s, 2000 periods of the top frequency
    hx_traj_eval(&r, t, &v, NULL, NULL);
    hx_traj_eval(&again, t, &v2, NULL, NULL);
    hx_traj_eval(&other, t, &v3, NULL, NULL);
    if (v < lo) lo = v;
    if (v > hi) hi = v;
    same &= v == v2;
    differs |= v != v3;
  }
  printf("random over 1000 s: [%.4f, %.4f] within [-1, 3]\n", lo, hi);
  CHECK(lo >= -1.0 && hi <= 3.0);
  CHECK(hi - lo > 0.5 * 4.0);  // it moves over a good part of the range
  CHECK(same);
  CHECK(differs);
  for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++) {
    CHECK(r.r_freq[k] > 0 && r.r_freq[k] <= 2.0);
    CHECK(r.r_amp[k] > 0);
  }
  // the draw is integer arithmetic and exactly rounded operations: pinned bit for bit, so a
  // different machine (or a different generator) shows here
  printf("random seed 12345: r_freq[0] = %a, r_amp[7] = %a, r_phase[3] = %a\n", r.r_freq[0],
         r.r_amp[7], r.r_phase[3]);
  CHECK(r.r_freq[0] == 0x1.bbdcfb4eac5dep-3);
  CHECK(r.r_amp[7] == 0x1.a1334ebfe096ap-3);
  CHECK(r.r_phase[3] == 0x1.31cdae3c6a587p+1);

  // no frequency: it stays at the middle
  hx_traj flat = {.kind = HX_TRAJ_RANDOM, .lo = 1, .hi = 2, .seed = 3};
  hx_traj_prepare(&flat);
  double v;
  hx_traj_eval(&flat, 7.0, &v, NULL, NULL);
  CHECK_NEAR(v, 1.5, 0);
}

/* range of tr over [a, b] by dense sampling */
static void sampled_range(const hx_traj *tr, double a, double b, double *lo, double *hi)
{
  *lo = INFINITY;
  *hi = -INFINITY;
  long n = 200000;
  for (long i = 0; i <= n; i++) {
    double v;
    hx_traj_eval(tr, a + (b - a) * i / n, &v, NULL, NULL);
    if (v < *lo) *lo = v;
    if (v > *hi) *hi = v;
  }
}

/* bounds hold the sampled range, and equal it where the header says exact */
static int bounds_ok(const hx_traj *tr, double a, double b, int exact, double *gap)
{
  double lo, hi, slo, shi;
  hx_traj_bounds(tr, a, b, &lo, &hi);
  sampled_range(tr, a, b, &slo, &shi);
  // sampling every (b - a) / 2e5 misses an extreme by at most |v''| dt^2 / 8 < 1e-7 here
  const double tol = 1e-7;
  double g = fmax(slo - lo, hi - shi);
  if (g > *gap && exact) *gap = g;
  int encloses = lo <= slo + 1e-12 && hi >= shi - 1e-12;
  return encloses && (!exact || g <= tol);
}

/* bounds over whole runs and over windows that cut blends, plateaus and the start */
static void test_bounds(void)
{
  const double win[][2] = {{0, 10}, {0, 0.3}, {0.6, 0.9}, {1.3, 1.4}, {1.4, 3.2},
                           {2.0, 2.0}, {3.0, 2.2}, {4.1, 4.3}, {-5, 0.2}};
  const int nwin = sizeof(win) / sizeof(win[0]);
  hx_traj c = {.kind = HX_TRAJ_CONST, .offset = 0.5};
  hx_traj s = make_sine(), st = make_steps(0.4), ideal = make_steps(0);
  hx_traj stov = make_steps(1.3), w = make_waypoints(), r = make_random(99);
  double gap = 0;
  for (int i = 0; i < nwin; i++) {
    double a = win[i][0], b = win[i][1];
    CHECK(bounds_ok(&c, a, b, 1, &gap));
    CHECK(bounds_ok(&s, a, b, 1, &gap));
    CHECK(bounds_ok(&st, a, b, 1, &gap));
    CHECK(bounds_ok(&ideal, a, b, 1, &gap));
    CHECK(bounds_ok(&w, a, b, 1, &gap));
    CHECK(bounds_ok(&stov, a, b, 0, &gap));
    CHECK(bounds_ok(&r, a, b, 0, &gap));
  }
  printf("bounds: exact kinds within %.1e of the sampled range\n", gap);
  double lo, hi;
  hx_traj_bounds(&r, 0, 100, &lo, &hi);
  CHECK(lo >= -1 && hi <= 3 && lo < -1 + 1e-9 && hi > 3 - 1e-9);
  hx_traj_bounds(&st, 0, 10, &lo, &hi);
  CHECK(lo == -0.5 && hi == 2);
  hx_traj_bounds(&ideal, 1.25, 1.25, &lo, &hi);  // the instant of a step: the new level only
  CHECK(lo == 1 && hi == 1);
}

/* names of the kinds */
static void test_names(void)
{
  CHECK_STR(hx_traj_kind_name(HX_TRAJ_CONST), "const");
  CHECK_STR(hx_traj_kind_name(HX_TRAJ_SINE), "sine");
  CHECK_STR(hx_traj_kind_name(HX_TRAJ_STEPS), "steps");
  CHECK_STR(hx_traj_kind_name(HX_TRAJ_WAYPOINTS), "waypoints");
  CHECK_STR(hx_traj_kind_name(HX_TRAJ_RANDOM), "random");
}

/* at a motion's start time its rates are the motion's own (hx_traj_eval: from after t0), and
 * the rest's before it (hx_traj_eval_before): a sine that starts at rest at its crest has its
 * acceleration -A w^2 from t0 on, the random kind likewise */
static void test_start_side(void)
{
  hx_traj tr;
  double v, vd, vdd, w = 2 * 3.141592653589793 * 0.15;
  memset(&tr, 0, sizeof(tr));
  tr.kind = HX_TRAJ_SINE;
  tr.t0 = 0.2;
  tr.amplitude = 1.5;
  tr.freq = 0.15;
  tr.phase = 3.141592653589793 / 2;
  hx_traj_eval(&tr, 0.2, &v, &vd, &vdd);
  CHECK_NEAR(v, 1.5, 1e-15);
  CHECK_NEAR(vd, 0, 1e-15);
  CHECK_NEAR(vdd, -1.5 * w * w, 1e-15);
  hx_traj_eval_before(&tr, 0.2, &v, &vd, &vdd);
  CHECK_NEAR(v, 1.5, 1e-15);
  CHECK(vd == 0 && vdd == 0);
  hx_traj_eval(&tr, 0.1, &v, &vd, &vdd);
  CHECK(vd == 0 && vdd == 0);
  /* a moment later both sides agree */
  double a[3], b[3];
  hx_traj_eval(&tr, 0.3, &a[0], &a[1], &a[2]);
  hx_traj_eval_before(&tr, 0.3, &b[0], &b[1], &b[2]);
  CHECK(memcmp(a, b, sizeof(a)) == 0);

  tr.kind = HX_TRAJ_RANDOM;
  tr.lo = -1;
  tr.hi = 1;
  tr.freq = 2;
  tr.seed = 7;
  hx_traj_prepare(&tr);
  hx_traj_eval(&tr, 0.2, &v, &vd, &vdd);
  CHECK(vd != 0 && vdd != 0);
  hx_traj_eval_before(&tr, 0.2, &v, &vd, &vdd);
  CHECK(vd == 0 && vdd == 0);
}

/* hx_traj_sides_agree says exactly where the two sides give the same bits: every kind, on a
 * grid through its start time t0 (where a moving sine or random kind differs) and its points */
static void test_sides_agree(void)
{
  hx_traj kinds[] = {make_sine(), make_steps(0.5), make_steps(0), make_waypoints(), make_random(7)};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
    hx_traj *tr = &kinds[i];
    int differ = 0;
    for (int k = -20; k <= 400; k++) {
      double t = k == 0 ? tr->t0 : tr->t0 + 0.01 * k, a[3], b[3];
      hx_traj_eval(tr, t, &a[0], &a[1], &a[2]);
      hx_traj_eval_before(tr, t, &b[0], &b[1], &b[2]);
      int same = memcmp(a, b, sizeof(a)) == 0;
      CHECK(!same || hx_traj_sides_agree(tr, t) || k == 0);
      CHECK(same || !hx_traj_sides_agree(tr, t));
      differ += !same;
    }
    CHECK(hx_traj_sides_agree(tr, tr->t0) == 0);
    CHECK(differ <= 1);
  }
  hx_traj sine = make_sine();
  double v, vd, vdd, vb, vdb, vddb;
  hx_traj_eval(&sine, sine.t0, &v, &vd, &vdd);
  hx_traj_eval_before(&sine, sine.t0, &vb, &vdb, &vddb);
  CHECK(vd != vdb || vdd != vddb);
}

/* a motion run at speed s gives at t what the original gave at s t, rate times s, acceleration
 * times s^2: every kind, with a start time t0 */
static void test_time_scale(void)
{
  hx_traj kinds[] = {make_sine(), make_steps(0.5), make_waypoints(), make_random(7)};
  const double speeds[] = {0.25, 1.0, 4.0};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
    for (size_t j = 0; j < sizeof speeds / sizeof speeds[0]; j++) {
      double s = speeds[j];
      hx_traj a = kinds[i], b = kinds[i];
      a.t0 = b.t0 = 0.3;
      hx_traj_time_scale(&b, s);
      for (double t = 0; t < 12; t += 0.037) {
        double v, vd, vdd, w, wd, wdd;
        hx_traj_eval(&a, s * t, &v, &vd, &vdd);
        hx_traj_eval(&b, t, &w, &wd, &wdd);
        CHECK_REL(w, v, 1e-9, 1e-9);
        CHECK_REL(wd, s * vd, 1e-8, 1e-8);
        CHECK_REL(wdd, s * s * vdd, 1e-7, 1e-7);
      }
    }
}

int main(void)
{
  test_start_side();
  test_sides_agree();
  test_time_scale();
  test_derivatives();
  test_values();
  test_random();
  test_bounds();
  test_names();
  return hx_check_done();
}
