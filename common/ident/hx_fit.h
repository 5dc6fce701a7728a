/* hx_fit: fitting unknown dimensions of the vehicle to tables of its mass-property extremes.
 *
 * Two pure parts:
 * - the nine figures of one arm pose (composite CG x, y, z in B, m; the six elements
 *   Jxx, Jyy, Jzz, Jxy, Jxz, Jyz of the inertia tensor about the composite CG or about O, in
 *   kg m^2, products as tensor elements, J_xy = -sum m x y) and their extremes over a grid of
 *   poses: the layout of
 *   the paper's Tables 2 and 3, on the grid of `hexsim massprops --sweep` (steps points per joint,
 *   both limits included);
 * - a bounded Levenberg-Marquardt least-squares solver with a forward-difference Jacobian, for
 *   any residual function: it minimises sum r_i(p)^2 with lo <= p <= hi.
 * A residual function maps parameters to residuals; how parameters become a vehicle is the
 * caller's business (the command line sets scenario keys).
 */
#ifndef HX_FIT_H
#define HX_FIT_H

#include "hx_arm.h"

#define HX_FIT_NFIG 9        /* cx, cy, cz, Jxx, Jyy, Jzz, Jxy, Jxz, Jyz */
#define HX_FIT_NRES (2 * HX_FIT_NFIG) /* a table's entries: max and min of each figure */
#define HX_FIT_MAX_PAR 16    /* parameters of a fit, at most */
#define HX_FIT_MAX_RES 64    /* residuals of a fit, at most */

/* the point the inertia elements are taken about */
typedef enum {
  HX_FIT_ABOUT_CG = 0,         /* the composite CG (as hexsim massprops prints them) */
  HX_FIT_ABOUT_O               /* O, the airframe's own CG, the origin of B */
} hx_fit_about;

/* extremes of the nine figures over a grid, with the pose of each */
typedef struct {
  double min[HX_FIT_NFIG];                   /* m or kg m^2 */
  double max[HX_FIT_NFIG];                   /* m or kg m^2 */
  double q_min[HX_FIT_NFIG][HX_MAX_JOINTS];  /* rad, pose of each minimum (first found) */
  double q_max[HX_FIT_NFIG][HX_MAX_JOINTS];  /* rad, pose of each maximum (first found) */
  long poses;                                /* poses visited */
} hx_fit_extremes;

/* the tables to fit: the extremes of each figure, a weight and a scale for its residuals */
typedef struct {
  double min[HX_FIT_NFIG];     /* m or kg m^2 */
  double max[HX_FIT_NFIG];     /* m or kg m^2 */
  double weight[HX_FIT_NFIG];  /* >= 0; 0 leaves a figure out of the fit */
  double scale[HX_FIT_NFIG];   /* > 0, figure units: residual = weight (ours - table) / scale */
} hx_fit_tables;

/* the solver's settings */
typedef struct {
  int n_par;                   /* parameters, 1..HX_FIT_MAX_PAR */
  int n_res;                   /* residuals, n_par..HX_FIT_MAX_RES */
  double lo[HX_FIT_MAX_PAR];   /* lower bounds */
  double hi[HX_FIT_MAX_PAR];   /* upper bounds, > lo */
  double fd_step[HX_FIT_MAX_PAR]; /* forward-difference step of each parameter, > 0 */
  int max_iter;                /* Jacobian evaluations, at most */
  double tol;                  /* stop when an accepted step lowers the cost by less than tol * cost */
} hx_fit_lm_cfg;

/* how a fit ended */
typedef struct {
  int iterations;              /* Jacobians evaluated */
  int evaluations;             /* residual evaluations */
  double cost;                 /* sum of squared residuals at the result */
  int converged;               /* 1: the cost stopped falling; 0: max_iter reached */
} hx_fit_lm_result;

/* residuals r (n_res of them) at parameters p; returns 0, or nonzero if p cannot be evaluated */
typedef int (*hx_fit_residual_fn)(void *ctx, const double *p, double *r);

/* called after each iteration (may be NULL): iteration, cost, damping */
typedef void (*hx_fit_progress_fn)(void *ctx, int iter, double cost, double lambda);

/* name of figure i: "X_B", "Y_B", "Z_B", "Jxx", "Jyy", "Jzz", "Jxy", "Jxz", "Jyz" */
const char *hx_fit_figure_name(int i);

/* index of the figure called name, or -1 */
int hx_fit_figure_index(const char *name);

/* the nine figures of one pose's mass properties, the inertia about `about` */
void hx_fit_figures(const hx_massprops *mp, hx_fit_about about, double f[HX_FIT_NFIG]);

/* called at every pose of a sweep: the pose q (rad, one per joint), its mass properties and
 * its nine figures */
typedef void (*hx_fit_pose_fn)(void *ctx, const double *q, const hx_massprops *mp,
                               const double f[HX_FIT_NFIG]);

/* extremes of the figures over the grid of steps (>= 2) points per joint */
void hx_fit_sweep(const hx_arm_cfg *arm, int steps, hx_fit_about about, hx_fit_extremes *ex);

/* the same, handing every pose to pose(ctx, ...) (pose may be NULL), in grid order */
void hx_fit_sweep_poses(const hx_arm_cfg *arm, int steps, hx_fit_about about, hx_fit_pose_fn pose,
                        void *ctx, hx_fit_extremes *ex);

/* the HX_FIT_NRES residuals of extremes against tables: r[2i] the max of figure i, r[2i+1] its min */
void hx_fit_table_residuals(const hx_fit_tables *t, const hx_fit_extremes *ex, double r[HX_FIT_NRES]);

/* default settings for n_par parameters and n_res residuals: unbounded, fd_step 1e-6,
 * 100 iterations, tol 1e-10 */
void hx_fit_lm_defaults(hx_fit_lm_cfg *cfg, int n_par, int n_res);

/* minimise the sum of squared residuals from p (in: start, clamped to the bounds; out: result);
 * returns 0, or -1 if the settings are invalid or the start cannot be evaluated */
int hx_fit_lm_solve(const hx_fit_lm_cfg *cfg, hx_fit_residual_fn f, hx_fit_progress_fn progress,
                    void *ctx, double *p, hx_fit_lm_result *res);

#endif
