/* hx_tune: Ziegler-Nichols closed-loop tuning, automated (docs/model.md §6).
 *
 * A "plant" is a callback that runs the closed loop with P-only control at a
 * gain magnitude k after a small reference step and returns the error e(t)
 * sampled uniformly. The classifier reads the peak-to-peak amplitudes of e
 * after the transient (its first two extrema) and their ratio per cycle:
 * decaying (< 1 - band), sustained, or growing (> 1 + band; also a response
 * that blows past cap x the step, or a run that failed). The search brackets
 * the boundary by doubling / halving k from a start gain within [k_min, k_max]
 * and bisects it in log k: K_u; T_u is the mean peak-to-peak period there.
 * No growing gain within the range (e.g. a pure double integrator, which is
 * marginal at every gain and has no -180 deg crossing), or no decaying one,
 * is a refusal. hx_tune_scenario_plant runs a scenario in process over the
 * same step functions as hx_cosim, writing no files.
 */
#ifndef HX_TUNE_H
#define HX_TUNE_H

#include <stddef.h>
#include "hx_scenario.h"

/* the classes of a P-only response */
typedef enum { HX_TUNE_DECAYING = 0, HX_TUNE_SUSTAINED, HX_TUNE_GROWING, HX_TUNE_SHORT } hx_tune_class;

/* an error trace: the plant fills e[0..n-1] (n <= cap) at sample period dt */
typedef struct {
  double *e;         /* error samples, loop units */
  int cap;           /* room in e */
  int n;             /* samples filled */
  double dt;         /* s, sample period */
  double step;       /* size of the reference step, loop units (> 0) */
  int failed;        /* 1: the run diverged or the simulation failed (counts as growing) */
} hx_tune_trace;

/* run the loop P-only at gain magnitude k; 0, or -1 (a setup error) with a message in err */
typedef int (*hx_tune_plant)(void *ctx, double k, hx_tune_trace *tr, char *err, size_t errlen);

/* what the classifier saw */
typedef struct {
  hx_tune_class cls;   /* the verdict */
  double ratio;        /* peak-to-peak amplitude ratio per cycle (1: sustained) */
  double period;       /* s, mean peak-to-peak period (0: fewer than two cycles) */
  int n_extrema;       /* extrema after the transient */
} hx_tune_verdict;

/* settings of the search */
typedef struct {
  double k_start;      /* first gain magnitude tried */
  double k_min, k_max; /* gain magnitude range */
  double rel_tol;      /* stop when k_hi / k_lo <= 1 + rel_tol */
  double band;         /* |ratio - 1| <= band is "sustained" */
  double cap;          /* |e| beyond cap x step is growing */
  int max_iter;        /* bisection steps at most */
} hx_tune_cfg;

/* the result of a search */
typedef struct {
  int found;           /* 1: K_u and T_u are valid */
  double ku;           /* ultimate gain magnitude */
  double tu;           /* s, ultimate period */
  double k_lo, k_hi;   /* the final bracket: decaying at k_lo, growing at k_hi */
  int runs;            /* closed-loop runs made */
  char reason[256];    /* why not found */
} hx_tune_result;

/* called after each run: the gain, what it gave, and whether it was part of the bisection */
typedef void (*hx_tune_progress)(void *ctx, double k, const hx_tune_verdict *v, int bisecting);

/* sensible defaults around a start gain: range k0 / 1e4 .. k0 x 1e4, 0.5 % tolerance */
void hx_tune_defaults(hx_tune_cfg *cfg, double k_start);

/* name of a class ("decaying", ...) */
const char *hx_tune_class_name(hx_tune_class c);

/* classify a trace */
void hx_tune_classify(const hx_tune_trace *tr, const hx_tune_cfg *cfg, hx_tune_verdict *v);

/* the search for K_u, T_u; 0 when found, 1 when refused (res->reason), -1 on a plant error */
int hx_tune_search(const hx_tune_cfg *cfg, hx_tune_plant plant, void *plant_ctx, hx_tune_trace *tr,
                   hx_tune_progress progress, void *progress_ctx, hx_tune_result *res);

/* Ziegler-Nichols gains from K_u, T_u; rule 'p', 'i' (PI) or 'd' (PID): kc, ti, td (0 = off) */
int hx_tune_rule(char rule, double ku, double tu, double *kc, double *ti, double *td);

/* context of the scenario plant: the scenario (copied and changed per run) and the loop */
typedef struct {
  const hx_scenario *sc;  /* the scenario as loaded */
  int loop;               /* HX_LOOP_ALT .. HX_LOOP_YAW */
  double sign;            /* +1 or -1: the sign of the scenario's gain on that loop */
  double step;            /* reference step, loop units (m, or rad) */
  double t_step;          /* s, time of the step */
} hx_tune_scenario;

/* the scenario as a plant: the loop P-only at sign x k (T_i = T_d = 0, the other loops as they
 * are), its reference stepped by `step` at t_step; e sampled at every controller update */
int hx_tune_scenario_plant(void *ctx, double k, hx_tune_trace *tr, char *err, size_t errlen);

#endif
