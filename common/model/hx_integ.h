/* hx_integ: one interface over the plant's integrators.
 *
 * docs/model.md §5. Each call advances the state over one macro step
 * [t0, t0 + dt] with the rotor commands held: CVODE (Adams-Moulton with
 * fixed-point iteration, since the plant is not stiff; its history carried on
 * across steps whose input goes on smoothly, re-initialised where it jumps),
 * or fixed-step Heun RK2 or classic RK4 with `substeps` sub-steps.
 * The quaternion is renormalised at the end of each macro step; how far it
 * had drifted is kept in the stats.
 */
#ifndef HX_INTEG_H
#define HX_INTEG_H

#include <stddef.h>
#include "hx_dyn.h"

typedef enum { HX_INTEG_CVODE = 0, HX_INTEG_RK2, HX_INTEG_RK4 } hx_integ_kind;

typedef struct {
  hx_integ_kind kind;   /* which integrator */
  double rtol;          /* CVODE relative tolerance */
  double atol;          /* CVODE absolute tolerance (state units) */
  int max_steps;        /* CVODE: internal steps allowed per macro step */
  int substeps;         /* RK2/RK4: fixed sub-steps per macro step, >= 1 */
} hx_integ_cfg;

/* Counters of what happened, for the run summary. */
typedef struct {
  long macro_steps;     /* macro steps taken */
  long rhs_evals;       /* right-hand-side evaluations */
  long internal_steps;  /* CVODE: its own steps (RK: sub-steps) */
  long reinits;         /* CVODE: re-initialisations (restarts at order 1) */
  long arm_evals;       /* mass properties evaluated from the arm's motion (exact hold; the
                         * right-hand sides at joints evaluated before read them from a cache) */
  long failures;        /* macro steps that failed (non-finite state, CVODE error) */
  double max_qnorm_err; /* largest |1 - |q|| seen before renormalising */
} hx_integ_stats;

typedef struct hx_integ hx_integ;

/* create an integrator for states of length nx (both configurations are copied); on failure
 * returns NULL with a message in err */
hx_integ *hx_integ_create(const hx_integ_cfg *icfg, const hx_plant_cfg *pcfg, int nx, char *err,
                          size_t errlen);

/* advance x (nx) from t0 to t0 + dt under the held input; returns 0, or < 0 on failure (x untouched) */
int hx_integ_step(hx_integ *ig, const hx_plant_input *in, double t0, double dt, double *x);

/* the mass properties at t (s) under input in, through the integrator's cache: at a step's end
 * those of its last stage, not evaluated again */
const hx_massprops *hx_integ_massprops(hx_integ *ig, const hx_plant_input *in, double t);

/* evaluate ahead what the stages of the step [t0, t0 + dt] (s) under input in will need of the
 * arm (its mass properties), so that the step itself, on the controller's critical path, does
 * less; results are the same bits. RK4 and RK2 at one sub-step; nothing for the others (CVODE
 * chooses its times as it goes) */
void hx_integ_prefetch(hx_integ *ig, const hx_plant_input *in, double t0, double dt);

/* the counters so far */
const hx_integ_stats *hx_integ_get_stats(const hx_integ *ig);

/* what the last failed step reported, CVODE's own message included ("" after a successful step) */
const char *hx_integ_last_error(const hx_integ *ig);

/* name of an integrator kind ("cvode", "rk2", "rk4") */
const char *hx_integ_name(hx_integ_kind kind);

/* free everything the integrator holds */
void hx_integ_destroy(hx_integ *ig);

#endif
