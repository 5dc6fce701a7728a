/* hx_tune: Ziegler-Nichols closed-loop tuning (see the header). */
#include "hx_tune.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_ctl.h"
#include "hx_plantsim.h"

#define TUNE_SKIP 2          /* extrema of the transient, not classified */
#define TUNE_MIN_EXTREMA 4   /* extrema after them needed for a ratio: 1.5 cycles */
#define TUNE_FLOOR 1e-9      /* amplitudes below this x step are numerical noise */
#define TUNE_SETTLED 0.05    /* without enough extrema, |e| at the end below this x step is decaying */
#define TUNE_ABORT 1e3       /* the scenario plant stops a run whose |e| passes this x step */

void hx_tune_defaults(hx_tune_cfg *cfg, double k_start)
{
  cfg->k_start = k_start > 0 ? k_start : 1.0;
  cfg->k_min = cfg->k_start * 1e-4;
  cfg->k_max = cfg->k_start * 1e4;
  cfg->rel_tol = 0.005;
  cfg->band = 0.02;
  cfg->cap = 50.0;
  cfg->max_iter = 40;
}

const char *hx_tune_class_name(hx_tune_class c)
{
  static const char *const names[] = {"decaying", "sustained", "growing", "too few cycles"};
  return (c >= HX_TUNE_DECAYING && c <= HX_TUNE_SHORT) ? names[c] : "?";
}

/* 1 if the trace holds a non-finite sample or one beyond cap x step */
static int trace_blew_up(const hx_tune_trace *tr, double cap)
{
  for (int i = 0; i < tr->n; i++)
    if (!isfinite(tr->e[i]) || fabs(tr->e[i]) > cap * tr->step)
      return 1;
  return 0;
}

/* the indices of the extrema of e (sign changes of its difference) into idx; returns the count */
static int trace_extrema(const hx_tune_trace *tr, int *idx, int max)
{
  int n = 0, last = 0;
  for (int i = 0; i + 1 < tr->n && n < max; i++) {
    double d = tr->e[i + 1] - tr->e[i];
    int s = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (s != 0 && last != 0 && s != last)
      idx[n++] = i;
    if (s != 0)
      last = s;
  }
  return n;
}

/* how many extrema from `first` on keep their peak-to-peak amplitude above the noise floor */
static int extrema_above_floor(const hx_tune_trace *tr, const int *idx, int first, int n)
{
  int m = 1;
  while (first + m < n &&
         fabs(tr->e[idx[first + m]] - tr->e[idx[first + m - 1]]) > TUNE_FLOOR * tr->step)
    m++;
  return m;
}

/* ratio per cycle and period from m extrema starting at idx[first] */
static void extrema_fit(const hx_tune_trace *tr, const int *idx, int first, int m, hx_tune_verdict *v)
{
  const int *x = idx + first;
  double a0 = fabs(tr->e[x[1]] - tr->e[x[0]]);
  double a1 = fabs(tr->e[x[m - 1]] - tr->e[x[m - 2]]);
  v->ratio = pow(a1 / a0, 2.0 / (double)(m - 2));
  v->period = 2.0 * (double)(x[m - 1] - x[0]) * tr->dt / (double)(m - 1);
}

void hx_tune_classify(const hx_tune_trace *tr, const hx_tune_cfg *cfg, hx_tune_verdict *v)
{
  int *idx = malloc(sizeof(int) * (size_t)(tr->n > 1 ? tr->n : 1));
  int n = idx ? trace_extrema(tr, idx, tr->n) : 0;
  memset(v, 0, sizeof(*v));
  v->ratio = 1.0;
  if (tr->failed || trace_blew_up(tr, cfg->cap)) {
    v->cls = HX_TUNE_GROWING;
    v->ratio = INFINITY;
  } else {
    int m = n > TUNE_SKIP ? extrema_above_floor(tr, idx, TUNE_SKIP, n) : 0;
    v->n_extrema = m;
    if (m >= TUNE_MIN_EXTREMA) {
      extrema_fit(tr, idx, TUNE_SKIP, m, v);
      v->cls = v->ratio > 1.0 + cfg->band ? HX_TUNE_GROWING
               : v->ratio < 1.0 - cfg->band ? HX_TUNE_DECAYING : HX_TUNE_SUSTAINED;
      if (m < n - TUNE_SKIP)
        v->cls = HX_TUNE_DECAYING; // it decayed into the noise floor
    } else {
      int settled = tr->n > 0 && fabs(tr->e[tr->n - 1]) < TUNE_SETTLED * tr->step;
      v->cls = settled ? HX_TUNE_DECAYING : HX_TUNE_SHORT;
      v->ratio = settled ? 0.0 : NAN;
    }
  }
  free(idx);
}

/* 1 if a verdict lies on the unstable side of the boundary */
static int verdict_grows(const hx_tune_verdict *v)
{
  return v->cls == HX_TUNE_GROWING || (v->cls == HX_TUNE_SUSTAINED && v->ratio > 1.0);
}

/* the search's state shared by its steps */
typedef struct {
  const hx_tune_cfg *cfg;
  hx_tune_plant plant;
  void *plant_ctx;
  hx_tune_trace *tr;
  hx_tune_progress progress;
  void *progress_ctx;
  hx_tune_result *res;
} tune_search;

/* one closed-loop run at k, classified; 0, or -1 on a plant error (reason set) */
static int search_run(tune_search *s, double k, int bisecting, hx_tune_verdict *v)
{
  s->tr->n = 0;
  s->tr->failed = 0;
  if (s->plant(s->plant_ctx, k, s->tr, s->res->reason, sizeof(s->res->reason)) < 0)
    return -1;
  s->res->runs++;
  hx_tune_classify(s->tr, s->cfg, v);
  if (s->progress)
    s->progress(s->progress_ctx, k, v, bisecting);
  return 0;
}

/* refuse: a too-short run at k */
static int search_short(tune_search *s, double k)
{
  snprintf(s->res->reason, sizeof(s->res->reason),
           "at k = %.6g the run shows too few cycles to classify: lengthen the run (run.duration)", k);
  return 1;
}

/* one bracketing run's verdict into the bracket; 1 when the scan stops. Upward the scan stops
 * only past the band (so a marginal loop brackets nothing), downward at the first non-growing k */
static int bracket_take(hx_tune_result *r, int up, double k, const hx_tune_verdict *v)
{
  int grows = verdict_grows(v);
  if (!up) {
    if (grows)
      r->k_hi = k;
    else
      r->k_lo = k;
    return !grows;
  }
  if (!grows) {
    r->k_lo = k;
    r->k_hi = 0;  // growing gains below a non-growing one do not bound it
  } else if (r->k_hi == 0) {
    r->k_hi = k;
  }
  return v->cls == HX_TUNE_GROWING;
}

/* find k_lo (not growing) < k_hi (growing) from the start gain; 0, 1 refused, -1 plant error */
static int search_bracket(tune_search *s)
{
  const hx_tune_cfg *c = s->cfg;
  hx_tune_verdict v;
  double k = c->k_start;
  if (search_run(s, k, 0, &v) < 0)
    return -1;
  if (v.cls == HX_TUNE_SHORT)
    return search_short(s, k);
  int up = v.cls != HX_TUNE_GROWING;
  while (!bracket_take(s->res, up, k, &v)) {
    k = up ? 2.0 * k : 0.5 * k;
    if (k > c->k_max || k < c->k_min) {
      snprintf(s->res->reason, sizeof(s->res->reason), up
               ? "no gain up to %.6g makes the loop's oscillation grow (every run decayed or stayed "
                 "marginal): no -180 deg phase crossing, so no finite K_u"
               : "the loop is unstable at every gain down to %.6g: no decaying side to bracket K_u",
               up ? c->k_max : c->k_min);
      return 1;
    }
    if (search_run(s, k, 0, &v) < 0)
      return -1;
    if (v.cls == HX_TUNE_SHORT)
      return search_short(s, k);
  }
  return 0;
}

/* bisect the bracket in log k; 0, 1 refused, -1 plant error */
static int search_bisect(tune_search *s)
{
  hx_tune_result *r = s->res;
  hx_tune_verdict v;
  for (int i = 0; i < s->cfg->max_iter && r->k_hi / r->k_lo > 1.0 + s->cfg->rel_tol; i++) {
    double k = sqrt(r->k_lo * r->k_hi);
    if (search_run(s, k, 1, &v) < 0)
      return -1;
    if (v.cls == HX_TUNE_SHORT)
      return search_short(s, k);
    if (verdict_grows(&v))
      r->k_hi = k;
    else
      r->k_lo = k;
  }
  return 0;
}

int hx_tune_search(const hx_tune_cfg *cfg, hx_tune_plant plant, void *plant_ctx, hx_tune_trace *tr,
                   hx_tune_progress progress, void *progress_ctx, hx_tune_result *res)
{
  tune_search s = {cfg, plant, plant_ctx, tr, progress, progress_ctx, res};
  hx_tune_verdict v;
  int r;
  memset(res, 0, sizeof(*res));
  if ((r = search_bracket(&s)) != 0 || (r = search_bisect(&s)) != 0)
    return r;
  res->ku = sqrt(res->k_lo * res->k_hi);
  if (search_run(&s, res->ku, 1, &v) < 0)
    return -1;
  if (!(v.period > 0))
    return search_short(&s, res->ku);
  res->tu = v.period;
  res->found = 1;
  return 0;
}

int hx_tune_rule(char rule, double ku, double tu, double *kc, double *ti, double *td)
{
  *ti = 0;
  *td = 0;
  if (rule == 'p') {
    *kc = 0.5 * ku;
  } else if (rule == 'i') {
    *kc = 0.45 * ku;
    *ti = tu / 1.2;
  } else if (rule == 'd') {
    *kc = 0.6 * ku;
    *ti = tu / 2.0;
    *td = tu / 8.0;
  } else {
    return -1;
  }
  return 0;
}

/* the measurement of a loop in a state: altitude m, or an Euler angle in rad */
static double tune_meas(int loop, const hx_vehicle_msg *s)
{
  return loop == HX_LOOP_ALT ? s->altitude : s->euler[loop - 1];
}

/* the scenario of one run: the loop P-only at sign k, its reference stepped */
static void tune_prepare(const hx_tune_scenario *ts, double k, hx_scenario *sc)
{
  double r0;
  hx_traj *ref = &sc->ref[ts->loop];
  hx_pid_cfg *pid = &sc->pid.loop[ts->loop];
  *sc = *ts->sc;
  pid->kc = ts->sign * k;
  pid->ti = 0;
  pid->td = 0;
  hx_traj_eval(&ts->sc->ref[ts->loop], 0.0, &r0, NULL, NULL);
  memset(ref, 0, sizeof(*ref));
  ref->kind = HX_TRAJ_STEPS;
  ref->n = 2;
  ref->t[1] = ts->t_step;
  ref->v[0] = r0;
  ref->v[1] = r0 + ts->step;
}

/* record the error of the state the controller is about to answer (from the step on) */
static void tune_sample(const hx_tune_scenario *ts, const hx_scenario *sc, const hx_vehicle_msg *s,
                        hx_tune_trace *tr)
{
  double r;
  if (s->t + 0.5 * sc->dt < ts->t_step || tr->n >= tr->cap)
    return;
  hx_traj_eval(&sc->ref[ts->loop], s->t, &r, NULL, NULL);
  tr->e[tr->n++] = r - tune_meas(ts->loop, s);
  if (!isfinite(tr->e[tr->n - 1]) || fabs(tr->e[tr->n - 1]) > TUNE_ABORT * ts->step)
    tr->failed = 1;
}

/* run the prepared scenario's steps as hx_cosim does, without files; 0, or -1 on a setup error */
static int tune_steps(const hx_tune_scenario *ts, const hx_scenario *sc, hx_plantsim *p,
                      hx_tune_trace *tr, char *err, size_t errlen)
{
  hx_ctl c;
  hx_arm_motion m;
  hx_massprops mp;
  hx_plantsim_out out;
  hx_vehicle_msg to_ctl;
  hx_cmd_msg cmd;
  char msg[256];
  hx_armsim_motion(sc, 0, &m);
  if (hx_plantsim_start(sc, p, &m, &out, err, errlen) < 0 ||
      hx_ctl_open(&c, "pid", sc, err, errlen) < 0)
    return -1;
  to_ctl = out.state;
  for (int64_t k = 0; k < sc->steps && !tr->failed; k++) {
    if (hx_plantsim_needs_command(p)) {
      hx_armsim_massprops(sc, k, &mp);
      tune_sample(ts, sc, &to_ctl, tr);
      if (hx_ctl_step(&c, sc, &to_ctl, &mp, &cmd, msg, sizeof(msg)) < 0)
        tr->failed = 1;
    }
    hx_armsim_motion(sc, k, &m);
    if (!tr->failed && hx_plantsim_step(sc, p, &cmd, &m, &out, msg, sizeof(msg)) < 0)
      tr->failed = 1;
    if (out.send_state)
      to_ctl = out.state;
  }
  hx_ctl_close(&c);
  return 0;
}

int hx_tune_scenario_plant(void *ctx, double k, hx_tune_trace *tr, char *err, size_t errlen)
{
  const hx_tune_scenario *ts = ctx;
  hx_scenario *sc = malloc(sizeof(*sc));
  hx_plantsim *p = calloc(1, sizeof(*p));
  int r = -1;
  if (!sc || !p) {
    snprintf(err, errlen, "out of memory");
  } else {
    tune_prepare(ts, k, sc);
    tr->dt = hx_scenario_hold(sc) * sc->dt;
    tr->step = ts->step;
    if (hx_plantsim_init(sc, p, err, errlen) == 0)
      r = tune_steps(ts, sc, p, tr, err, errlen);
    hx_plantsim_free(p);
  }
  free(p);
  free(sc);
  return r;
}
