/* hx_metrics: step-response figures of one loop, computed as samples stream in.
 *
 * docs/model.md §6 / the paper's Table 6: response time is 2 % settling
 * (the last time the output was outside a band of 2 % of the step, or of an
 * absolute band where the step is zero, measured from the step); steady-state
 * error is the reference minus the mean of the output over the last 10 % of
 * the run; rise time is 10 % to 90 % of the step; overshoot is the largest
 * excursion past the reference as a fraction of the step.
 */
#ifndef HX_METRICS_H
#define HX_METRICS_H

typedef struct {
  double response_time;       /* s, from the step to settling in the band; NaN if it never settled */
  double overshoot;           /* fraction of the step (0.1 = 10 %); NaN for a zero step */
  double steady_state_error;  /* reference minus the mean of the last 10 % (output units) */
  double rise_time;           /* s, 10 % to 90 % of the step; NaN for a zero step or if never reached */
  double max_abs_error;       /* largest |reference - output| after the step (output units) */
} hx_step_metrics;

typedef struct {
  double t_step;      /* s, time of the reference change */
  double t_end;       /* s, end of the run */
  double y0;          /* output before the step */
  double ref;         /* reference after the step */
  double band;        /* settling half-band, output units */
  double t_outside;   /* s, last time outside the band */
  double t10, t90;    /* s, first times past 10 % and 90 % of the step (NaN until then) */
  double peak;        /* largest excursion past ref in the step's direction */
  double max_err;     /* largest |ref - y| */
  double tail_sum;    /* sum of y over the last 10 % */
  long tail_n;        /* samples in that sum */
  int inside;         /* 1 if the last sample was inside the band (0 before any sample) */
} hx_metric_tracker;

/* start tracking a step from y0 to ref at t_step, run ending at t_end; abs_band is used where
 * 2 % of the step is smaller (so a zero step still has a band). "The last 10 % of the run" is
 * taken over [t_step, t_end]: samples at t >= t_end - 0.1 (t_end - t_step). Times are those of
 * the samples (resolution: one sample period); overshoot is 0 if the output never passes ref */
void hx_metric_begin(hx_metric_tracker *mt, double t_step, double t_end, double y0, double ref,
                     double abs_band);

/* add one sample (t >= t_step; earlier samples are ignored) */
void hx_metric_add(hx_metric_tracker *mt, double t, double y);

/* the figures so far */
void hx_metric_finish(const hx_metric_tracker *mt, hx_step_metrics *m);

#endif
