/* hx_metrics: streaming step-response figures (docs/model.md §6, the paper's Table 6).
 *
 * Constant memory per loop: each sample updates running extremes, crossing
 * times and the tail sum, so a service can track a run of any length. Times
 * are sample times, so each figure is good to one sample period.
 */
#include "hx_metrics.h"

#include <math.h>
#include <string.h>

/* start tracking a step from y0 to ref at t_step, run ending at t_end */
void hx_metric_begin(hx_metric_tracker *mt, double t_step, double t_end, double y0, double ref,
                     double abs_band)
{
  memset(mt, 0, sizeof(*mt));
  mt->t_step = t_step;
  mt->t_end = t_end;
  mt->y0 = y0;
  mt->ref = ref;
  double band = 0.02 * fabs(ref - y0);
  mt->band = band > abs_band ? band : abs_band;
  mt->t_outside = t_step;
  mt->t10 = mt->t90 = NAN;
}

/* start of the last 10 % of [t_step, t_end], less a hair so a sample landing on it counts */
static double tail_start(const hx_metric_tracker *mt)
{
  double span = mt->t_end - mt->t_step;
  if (!(span > 0)) {
    return mt->t_step;
  }
  return mt->t_end - 0.1 * span - 1e-9 * span;
}

/* rise crossings and overshoot: only a nonzero step has them */
static void track_rise(hx_metric_tracker *mt, double t, double y)
{
  double step = mt->ref - mt->y0;
  if (step == 0) {
    return;
  }
  double progress = (y - mt->y0) / step;
  if (isnan(mt->t10) && progress >= 0.1) {
    mt->t10 = t;
  }
  if (isnan(mt->t90) && progress >= 0.9) {
    mt->t90 = t;
  }
  double past = step > 0 ? y - mt->ref : mt->ref - y;
  if (past > mt->peak) {
    mt->peak = past;
  }
}

/* add one sample (t >= t_step; earlier samples are ignored) */
void hx_metric_add(hx_metric_tracker *mt, double t, double y)
{
  if (!(t >= mt->t_step)) {
    return;
  }
  double err = fabs(mt->ref - y);
  if (!isfinite(y)) {
    // a diverged output: never settled, unbounded error, and a poisoned mean
    err = INFINITY;
  }
  if (err > mt->band) {
    mt->t_outside = t;
    mt->inside = 0;
  } else {
    mt->inside = 1;
  }
  if (err > mt->max_err) {
    mt->max_err = err;
  }
  if (isfinite(y)) {
    track_rise(mt, t, y);
  }
  if (t >= tail_start(mt)) {
    mt->tail_sum += y;
    mt->tail_n++;
  }
}

/* the figures so far */
void hx_metric_finish(const hx_metric_tracker *mt, hx_step_metrics *m)
{
  double step = mt->ref - mt->y0;
  m->response_time = mt->inside ? mt->t_outside - mt->t_step : NAN;
  m->overshoot = step != 0 ? mt->peak / fabs(step) : NAN;
  m->steady_state_error = mt->tail_n > 0 ? mt->ref - mt->tail_sum / (double)mt->tail_n : NAN;
  m->rise_time = (step != 0 && !isnan(mt->t10) && !isnan(mt->t90)) ? mt->t90 - mt->t10 : NAN;
  m->max_abs_error = mt->max_err;
}
