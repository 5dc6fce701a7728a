/* hx_sweep: a scenario run over a grid of settings, one row of figures per point.
 *
 * A sweep is a list of axes, each a scenario key and its values ("KEY=V1,V2,..." as written, or
 * "KEY=LO:HI:N", N values evenly spaced from LO to HI), and a list of controller variants, each
 * a label and the settings that choose it ("pid", or "LABEL=NAME+KEY=VALUE+..."). The points are
 * the full grid, controller slowest and the last axis fastest, or, for Monte Carlo, N draws
 * from a seed (a LO:HI:N axis drawn uniformly in [LO, HI], a list axis one of its values) each
 * run with every controller. A point's id is its place in that order, so the same sweep always
 * numbers its points alike (a rerun resumes, cluster tasks share out the ids).
 *
 * Each point is one scenario load with the point's settings laid over the caller's, and one run
 * in process (hx_cosim); its row holds the settings' values, the controller, how the run ended
 * (completed, aborted with the reason, refused with the loader's message) and the figures of
 * hx_compare over the whole run, with the stability envelope's margin: the largest ratio of a
 * figure to its limit in the scenario's `envelope:` (at most 1: inside). No DDS, no globals.
 */
#ifndef HX_SWEEP_H
#define HX_SWEEP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hx_compare.h"
#include "hx_scenario.h"

#define HX_SWEEP_MAX_AXES 8        /* grid axes */
#define HX_SWEEP_MAX_VALUES 256    /* values of one axis */
#define HX_SWEEP_MAX_CTL 16        /* controller variants */
#define HX_SWEEP_MAX_CTL_SETS 8    /* settings of one variant */
#define HX_SWEEP_TEXT 160          /* a key, a value or a setting, with its terminator */
#define HX_SWEEP_ROW_MAX 2048      /* one CSV row, with its newline */
#define HX_SWEEP_REASON_MAX 512    /* a row's reason */

/* the setting that names the controller a run uses */
#define HX_SWEEP_CTL_KEY "controller.name"

/* one axis of the grid */
typedef struct {
  char key[HX_SWEEP_TEXT];                       /* dotted scenario key */
  int n;                                         /* values, 1..HX_SWEEP_MAX_VALUES */
  char value[HX_SWEEP_MAX_VALUES][HX_SWEEP_TEXT]; /* each as YAML text */
  int range;                                     /* 1: from LO:HI:N (random draws in [lo, hi]) */
  double lo, hi;                                 /* the range's ends, in the key's file unit */
} hx_sweep_axis;

/* one controller variant */
typedef struct {
  char label[HX_SWEEP_TEXT];                     /* its name in the rows */
  int n_sets;                                    /* settings, 1..HX_SWEEP_MAX_CTL_SETS */
  char set[HX_SWEEP_MAX_CTL_SETS][HX_SWEEP_TEXT]; /* "KEY=VALUE", the first names the controller */
} hx_sweep_ctl;

/* the whole sweep */
typedef struct {
  int n_axes;                                    /* 0..HX_SWEEP_MAX_AXES */
  hx_sweep_axis axis[HX_SWEEP_MAX_AXES];         /* in the order given */
  int n_ctl;                                     /* 0: the scenario's own controller */
  hx_sweep_ctl ctl[HX_SWEEP_MAX_CTL];            /* in the order given */
  long random;                                   /* 0: the full grid; else draws per controller */
  uint64_t seed;                                 /* seed of the draws */
} hx_sweep_spec;

/* one point */
typedef struct {
  long id;                                       /* place in the sweep's order, from 0 */
  int ctl;                                       /* controller variant (-1: the scenario's) */
  char value[HX_SWEEP_MAX_AXES][HX_SWEEP_TEXT];  /* the value of each axis */
  int n_sets;                                    /* settings of the point */
  char set[HX_SWEEP_MAX_AXES + HX_SWEEP_MAX_CTL_SETS][HX_SWEEP_TEXT]; /* "KEY=VALUE" each */
} hx_sweep_point;

/* how a point ended */
typedef enum { HX_SWEEP_COMPLETED = 0, HX_SWEEP_ABORTED, HX_SWEEP_REFUSED, HX_SWEEP_CRASHED } hx_sweep_status;

/* a point's outcome */
typedef struct {
  hx_sweep_status status;                        /* how it ended */
  char reason[HX_SWEEP_REASON_MAX];              /* why it did not complete ("" when it did) */
  long steps;                                    /* base steps run */
  hx_compare_metrics m;                          /* figures over the steps run (not for refused) */
  int has_envelope;                              /* 1 if the scenario has an envelope */
  double margin;                                 /* 1, largest figure / limit of the envelope */
  int pass;                                      /* 1: completed and margin <= 1 */
} hx_sweep_result;

/* add an axis from "KEY=V1,V2,..." or "KEY=LO:HI:N" (N >= 2, or 1 giving LO); 0, or -1 with a
 * message in err */
int hx_sweep_add_axis(hx_sweep_spec *sp, const char *text, char *err, size_t errlen);

/* add the controller variants of "V1,V2,..." (each "NAME" or "LABEL=NAME+KEY=VALUE+..."); 0, or
 * -1 with a message in err */
int hx_sweep_add_controllers(hx_sweep_spec *sp, const char *list, char *err, size_t errlen);

/* the number of points */
long hx_sweep_count(const hx_sweep_spec *sp);

/* point id (0 <= id < hx_sweep_count) */
void hx_sweep_point_of(const hx_sweep_spec *sp, long id, hx_sweep_point *pt);

/* the controller label of a point: the variant's, or "scenario" for the scenario's own */
const char *hx_sweep_ctl_label(const hx_sweep_spec *sp, const hx_sweep_point *pt);

/* the figures of the run in dir over [0, sc's duration]; 0, or -1 with a message in err */
int hx_sweep_figures(const hx_scenario *sc, const char *dir, hx_compare_metrics *m, char *err,
                     size_t errlen);

/* the envelope's margin of the figures: the largest figure / limit (0 with no limit) */
double hx_sweep_margin(const hx_envelope *env, const hx_compare_metrics *m);

/* run one point in process: load path with sets[0..nsets) then the point's settings, run into
 * dir; a refused load or an aborted run is an outcome in res, not an error */
void hx_sweep_run(const char *path, const char *const *sets, int nsets, const hx_sweep_point *pt,
                  const char *dir, hx_sweep_result *res);

/* the CSV header of a sweep's rows, with its newline, into buf; its length, or -1 if too long */
int hx_sweep_header(const hx_sweep_spec *sp, char *buf, size_t len);

/* the point's part of a row, "id,values...,controller," (what identifies it); its length or -1 */
int hx_sweep_row_key(const hx_sweep_spec *sp, const hx_sweep_point *pt, char *buf, size_t len);

/* the outcome's part of a row, "status,reason,steps,figures...,margin,pass\n"; its length or -1 */
int hx_sweep_row_result(const hx_sweep_result *res, char *buf, size_t len);

/* a whole row: key then result; its length or -1 */
int hx_sweep_row(const hx_sweep_spec *sp, const hx_sweep_point *pt, const hx_sweep_result *res,
                 char *buf, size_t len);

/* the point id at the start of a row, or -1 if the row does not start with one */
long hx_sweep_row_id(const char *row);

/* one CSV field of text, quoted where it needs it, appended to buf at *n; -1 when full */
int hx_sweep_csv_field(char *buf, size_t len, size_t *n, const char *text);

/* split a CSV line in place into at most max fields (quotes undone); the field count */
int hx_sweep_csv_split(char *line, char **field, int max);

#endif
