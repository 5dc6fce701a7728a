/* hx_traj: scalar time functions with analytic first and second derivatives.
 *
 * Blends use the quintic smoothstep s(x) = 10x^3 - 15x^4 + 6x^5 on [0, 1]: zero
 * rate and acceleration at both ends, so joint accelerations (and with them the
 * arm's reaction on the airframe) stay continuous.
 *
 * The random kind is a sum of HX_TRAJ_RANDOM_TERMS sinusoids whose frequencies,
 * amplitudes and phases come from splitmix64 seeded with `seed`: integer
 * arithmetic and exactly rounded double operations only, so the draw is the
 * same on every machine. The amplitudes sum to (hi - lo) / 2, so the value can
 * never leave [lo, hi] whatever the phases do.
 */
#include "hx_traj.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "hx_math.h"

/* value, rate and acceleration, gathered */
typedef struct {
  double v, vd, vdd;
} traj_val;

/* derive the random terms from seed, lo, hi and freq */
void hx_traj_prepare(hx_traj *tr)
{
  if (tr->kind != HX_TRAJ_RANDOM) {
    return;
  }
  uint64_t s = tr->seed;
  double w[HX_TRAJ_RANDOM_TERMS], wsum = 0;
  for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++) {
    // one frequency per band of width freq / terms, so the spectrum is spread up to freq
    tr->r_freq[k] = tr->freq * (k + 1 - hx_rand_unit(&s)) / HX_TRAJ_RANDOM_TERMS;
    w[k] = 0.5 + 0.5 * hx_rand_unit(&s);
    tr->r_phase[k] = 2 * HX_PI * hx_rand_unit(&s);
    wsum += w[k];
  }
  // a hair under half the range: rounding in the sum can then never step outside [lo, hi]
  double half = 0.5 * fabs(tr->hi - tr->lo) * (1 - 1e-12);
  int moving = tr->freq > 0 && isfinite(tr->freq);
  for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++) {
    tr->r_amp[k] = moving ? half * w[k] / wsum : 0;
  }
}

/* quintic smoothstep of x clamped to [0, 1], with its first and second derivatives in x */
static void smoothstep(double x, double *s, double *ds, double *dds)
{
  if (x <= 0 || x >= 1) {
    *s = x <= 0 ? 0 : 1;
    *ds = *dds = 0;
    return;
  }
  double x2 = x * x;
  *s = x2 * x * (10 + x * (-15 + 6 * x));
  *ds = 30 * x2 * (1 + x * (-2 + x));
  *dds = 60 * x * (1 + x * (-3 + 2 * x));
}

/* sine: offset + A sin(2 pi f tau + phase), tau = t - t0 >= 0; rates only once moving */
static traj_val eval_sine(const hx_traj *tr, double tau, int moving)
{
  double w = 2 * HX_PI * tr->freq;
  double arg = w * tau + tr->phase;
  traj_val r = {tr->offset + tr->amplitude * sin(arg), 0, 0};
  if (moving) {
    r.vd = tr->amplitude * w * cos(arg);
    r.vdd = -tr->amplitude * w * w * sin(arg);
  }
  return r;
}

/* steps: v[0] plus each change v[i] - v[i-1] blended in over [t[i], t[i] + rise] */
static traj_val eval_steps(const hx_traj *tr, double tau, int n)
{
  traj_val r = {tr->v[0], 0, 0};
  for (int i = 1; i < n; i++) {
    double dv = tr->v[i] - tr->v[i - 1];
    if (tr->rise > 0) {
      double s, ds, dds;
      smoothstep((tau - tr->t[i]) / tr->rise, &s, &ds, &dds);
      r.v += dv * s;
      r.vd += dv * ds / tr->rise;
      r.vdd += dv * dds / (tr->rise * tr->rise);
    } else if (tau >= tr->t[i]) {
      r.v += dv;  // ideal step: its rate is a Dirac impulse, reported as 0
    }
  }
  return r;
}

/* waypoints: a quintic from (t[i], v[i]) to (t[i+1], v[i+1]), holding the ends outside */
static traj_val eval_waypoints(const hx_traj *tr, double tau, int n)
{
  traj_val r = {tr->v[0], 0, 0};
  if (tau < tr->t[0]) {
    return r;
  }
  r.v = tr->v[n - 1];
  for (int i = 0; i + 1 < n; i++) {
    double span = tr->t[i + 1] - tr->t[i];
    if (tau >= tr->t[i + 1] || !(span > 0)) {
      continue;
    }
    double s, ds, dds, dv = tr->v[i + 1] - tr->v[i];
    smoothstep((tau - tr->t[i]) / span, &s, &ds, &dds);
    r.v = tr->v[i] + dv * s;
    r.vd = dv * ds / span;
    r.vdd = dv * dds / (span * span);
    break;
  }
  return r;
}

/* random: the mid-range plus the prepared sinusoids; rates only once moving */
static traj_val eval_random(const hx_traj *tr, double tau, int moving)
{
  traj_val r = {0.5 * (tr->lo + tr->hi), 0, 0};
  for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++) {
    double w = 2 * HX_PI * tr->r_freq[k];
    double arg = w * tau + tr->r_phase[k];
    double a = tr->r_amp[k];
    r.v += a * sin(arg);
    if (moving) {
      r.vd += a * w * cos(arg);
      r.vdd -= a * w * w * sin(arg);
    }
  }
  return r;
}

/* number of points to use, within 1..HX_TRAJ_MAX_POINTS (0 if none) */
static int traj_points(const hx_traj *tr)
{
  return tr->n < 1 ? 0 : (tr->n > HX_TRAJ_MAX_POINTS ? HX_TRAJ_MAX_POINTS : tr->n);
}

/* 1 if the motion runs at t as seen from after t (from_before 0) or from before it: the one
 * thing the side changes, and only at t0 itself */
static int traj_moving(const hx_traj *tr, double t, int from_before)
{
  return from_before ? t > tr->t0 : t >= tr->t0;
}

/* value, rate and acceleration at t, the rates from after t (from_before 0) or from before it.
 * Before t0 the function holds its t0 value with zero rates; at t0 itself the motion runs after
 * it, so a sine that starts at rest with a non-zero acceleration has that acceleration there */
static void traj_eval_side(const hx_traj *tr, double t, int from_before, double *v, double *vd,
                           double *vdd)
{
  double tau = t > tr->t0 ? t - tr->t0 : 0;
  int moving = traj_moving(tr, t, from_before);
  int n = traj_points(tr);
  traj_val r = {tr->offset, 0, 0};
  switch (tr->kind) {
  case HX_TRAJ_SINE:      r = eval_sine(tr, tau, moving); break;
  case HX_TRAJ_STEPS:     if (n) r = eval_steps(tr, tau, n); break;
  case HX_TRAJ_WAYPOINTS: if (n) r = eval_waypoints(tr, tau, n); break;
  case HX_TRAJ_RANDOM:    r = eval_random(tr, tau, moving); break;
  default: break;
  }
  if (v) *v = r.v;
  if (vd) *vd = r.vd;
  if (vdd) *vdd = r.vdd;
}

/* value, rate and acceleration at time t, rates from after t (any of the outputs may be NULL) */
void hx_traj_eval(const hx_traj *tr, double t, double *v, double *vd, double *vdd)
{
  traj_eval_side(tr, t, 0, v, vd, vdd);
}

/* the same with the rates from before t */
void hx_traj_eval_before(const hx_traj *tr, double t, double *v, double *vd, double *vdd)
{
  traj_eval_side(tr, t, 1, v, vd, vdd);
}

/* 1 if both sides give the same at t: the side enters traj_eval_side only through traj_moving */
int hx_traj_sides_agree(const hx_traj *tr, double t)
{
  return traj_moving(tr, t, 0) == traj_moving(tr, t, 1);
}

/* widen [*lo, *hi] to hold x */
static void widen(double x, double *lo, double *hi)
{
  if (x < *lo) *lo = x;
  if (x > *hi) *hi = x;
}

/* sine: the values at the ends, plus a crest or trough if the phase passes one */
static void bounds_sine(const hx_traj *tr, double a, double b, double *lo, double *hi)
{
  double w = 2 * HX_PI * tr->freq;
  double pa = w * a + tr->phase, pb = w * b + tr->phase;
  if (pa > pb) {
    double x = pa; pa = pb; pb = x;
  }
  // a crest of sin at pi/2 + 2 pi k, a trough at -pi/2 + 2 pi k, inside [pa, pb]
  if (HX_PI / 2 + 2 * HX_PI * ceil((pa - HX_PI / 2) / (2 * HX_PI)) <= pb) {
    widen(tr->offset + tr->amplitude, lo, hi);
  }
  if (-HX_PI / 2 + 2 * HX_PI * ceil((pa + HX_PI / 2) / (2 * HX_PI)) <= pb) {
    widen(tr->offset - tr->amplitude, lo, hi);
  }
}

/* 1 if some change of a steps function starts before the previous blend has ended */
static int steps_overlap(const hx_traj *tr, int n)
{
  for (int i = 2; i < n; i++) {
    if (tr->t[i] - tr->t[i - 1] < tr->rise) {
      return 1;
    }
  }
  return 0;
}

/* steps: the value is a convex combination of the levels (weights s_i - s_i+1 of the blends).
 * Without overlapping blends each blend is monotone, so the range over [a, b] is the ends plus
 * every level whose plateau [t_i + rise, t_i+1] meets [a, b]: exact. With overlaps, every level
 * with weight somewhere in [a, b] (support [t_i, t_i+1 + rise]): an enclosure */
static void bounds_steps(const hx_traj *tr, double a, double b, int n, double *lo, double *hi)
{
  double rise = tr->rise > 0 ? tr->rise : 0;
  int overlap = steps_overlap(tr, n);
  for (int i = 0; i < n; i++) {
    double from = i == 0 ? -INFINITY : tr->t[i] + (overlap ? 0 : rise);
    double to = i + 1 < n ? tr->t[i + 1] + (overlap ? rise : 0) : INFINITY;
    // an ideal step has left level i at t_i+1 itself
    int meets = from <= b && (rise > 0 ? to >= a : to > a);
    if (meets) {
      widen(tr->v[i], lo, hi);
    }
  }
}

/* waypoints: monotone between points, so the ends and the points inside [a, b] */
static void bounds_waypoints(const hx_traj *tr, double a, double b, int n, double *lo, double *hi)
{
  for (int i = 0; i < n; i++) {
    if (tr->t[i] >= a && tr->t[i] <= b) {
      widen(tr->v[i], lo, hi);
    }
  }
}

/* bounds of the value over [t_begin, t_end] */
void hx_traj_bounds(const hx_traj *tr, double t_begin, double t_end, double *lo, double *hi)
{
  if (t_begin > t_end) {
    double x = t_begin; t_begin = t_end; t_end = x;
  }
  double va, vb;
  hx_traj_eval(tr, t_begin, &va, NULL, NULL);
  hx_traj_eval(tr, t_end, &vb, NULL, NULL);
  *lo = *hi = va;
  widen(vb, lo, hi);
  // in the functions' own time tau = t - t0, clipped at 0 where they hold their start value
  double a = t_begin > tr->t0 ? t_begin - tr->t0 : 0;
  double b = t_end > tr->t0 ? t_end - tr->t0 : 0;
  int n = traj_points(tr);
  switch (tr->kind) {
  case HX_TRAJ_SINE:      bounds_sine(tr, a, b, lo, hi); break;
  case HX_TRAJ_STEPS:     if (n) bounds_steps(tr, a, b, n, lo, hi); break;
  case HX_TRAJ_WAYPOINTS: if (n) bounds_waypoints(tr, a, b, n, lo, hi); break;
  case HX_TRAJ_RANDOM: {
    double mid = 0.5 * (tr->lo + tr->hi), half = 0;
    for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++) {
      half += fabs(tr->r_amp[k]);
    }
    if (half > 0 && b > a) {
      *lo = mid - half;
      *hi = mid + half;
    }
    break;
  }
  default: break;
  }
}

/* name of a kind ("const", "sine", "steps", "waypoints", "random") */
const char *hx_traj_kind_name(hx_traj_kind kind)
{
  switch (kind) {
  case HX_TRAJ_CONST:     return "const";
  case HX_TRAJ_SINE:      return "sine";
  case HX_TRAJ_STEPS:     return "steps";
  case HX_TRAJ_WAYPOINTS: return "waypoints";
  case HX_TRAJ_RANDOM:    return "random";
  }
  return "unknown";
}

void hx_traj_time_scale(hx_traj *tr, double speed)
{
  // f(speed t) of a function of tau = t - t0: its start at t0 / speed, every time in it divided
  // by speed and every frequency multiplied by it
  tr->t0 /= speed;
  tr->freq *= speed;
  tr->rise /= speed;
  for (int i = 0; i < tr->n; i++)
    tr->t[i] /= speed;
  for (int k = 0; k < HX_TRAJ_RANDOM_TERMS; k++)
    tr->r_freq[k] *= speed;
}
