/* hx_fit: mass-property extremes over a joint grid and a bounded Levenberg-Marquardt solver
 * (see hx_fit.h). */
#include "hx_fit.h"

#include <math.h>
#include <string.h>

#include "hx_math.h"

static const char *const figure_names[HX_FIT_NFIG] = {"X_B", "Y_B", "Z_B", "Jxx", "Jyy",
                                                      "Jzz", "Jxy", "Jxz", "Jyz"};

/* name of figure i */
const char *hx_fit_figure_name(int i)
{
  return i >= 0 && i < HX_FIT_NFIG ? figure_names[i] : "?";
}

/* index of the figure called name, or -1 */
int hx_fit_figure_index(const char *name)
{
  for (int i = 0; i < HX_FIT_NFIG; i++)
    if (strcmp(figure_names[i], name) == 0)
      return i;
  return -1;
}

/* CG (m) and the six inertia elements (kg m^2) about the composite CG or about O */
void hx_fit_figures(const hx_massprops *mp, hx_fit_about about, double f[HX_FIT_NFIG])
{
  const double *J = about == HX_FIT_ABOUT_O ? mp->J_o : mp->J_c;
  f[0] = mp->c[0];
  f[1] = mp->c[1];
  f[2] = mp->c[2];
  f[3] = J[0];
  f[4] = J[4];
  f[5] = J[8];
  f[6] = J[1];
  f[7] = J[2];
  f[8] = J[5];
}

/* fold one pose's figures into the extremes */
static void fold(hx_fit_extremes *ex, const double f[HX_FIT_NFIG], const double *q, int nj)
{
  for (int i = 0; i < HX_FIT_NFIG; i++) {
    if (ex->poses == 0 || f[i] < ex->min[i]) {
      ex->min[i] = f[i];
      memcpy(ex->q_min[i], q, sizeof(double) * (size_t)nj);
    }
    if (ex->poses == 0 || f[i] > ex->max[i]) {
      ex->max[i] = f[i];
      memcpy(ex->q_max[i], q, sizeof(double) * (size_t)nj);
    }
  }
  ex->poses++;
}

/* extremes of the figures over the grid, each pose also handed to `pose` */
void hx_fit_sweep_poses(const hx_arm_cfg *arm, int steps, hx_fit_about about, hx_fit_pose_fn pose,
                        void *ctx, hx_fit_extremes *ex)
{
  memset(ex, 0, sizeof *ex);
  int idx[HX_MAX_JOINTS] = {0};
  double q[HX_MAX_JOINTS] = {0};
  do {
    hx_arm_grid_pose(arm, idx, steps, q);
    hx_massprops mp;
    double f[HX_FIT_NFIG];
    hx_arm_massprops(arm, q, NULL, NULL, &mp);
    hx_fit_figures(&mp, about, f);
    fold(ex, f, q, arm->n_joints);
    if (pose)
      pose(ctx, q, &mp, f);
  } while (hx_arm_grid_next(idx, arm->n_joints, steps));
}

/* extremes of the figures over the grid (the grid of hexsim massprops --sweep) */
void hx_fit_sweep(const hx_arm_cfg *arm, int steps, hx_fit_about about, hx_fit_extremes *ex)
{
  hx_fit_sweep_poses(arm, steps, about, NULL, NULL, ex);
}

/* weighted, scaled differences: r[2i] the max of figure i, r[2i+1] its min */
void hx_fit_table_residuals(const hx_fit_tables *t, const hx_fit_extremes *ex, double r[HX_FIT_NRES])
{
  for (int i = 0; i < HX_FIT_NFIG; i++) {
    double w = t->weight[i] / t->scale[i];
    r[2 * i] = w * (ex->max[i] - t->max[i]);
    r[2 * i + 1] = w * (ex->min[i] - t->min[i]);
  }
}

/* unbounded, fd_step 1e-6, 100 iterations, tol 1e-10 */
void hx_fit_lm_defaults(hx_fit_lm_cfg *cfg, int n_par, int n_res)
{
  memset(cfg, 0, sizeof *cfg);
  cfg->n_par = n_par;
  cfg->n_res = n_res;
  for (int j = 0; j < HX_FIT_MAX_PAR; j++) {
    cfg->lo[j] = -INFINITY;
    cfg->hi[j] = INFINITY;
    cfg->fd_step[j] = 1e-6;
  }
  cfg->max_iter = 100;
  cfg->tol = 1e-10;
}

/* 1 if the settings can be used */
static int cfg_valid(const hx_fit_lm_cfg *cfg)
{
  if (cfg->n_par < 1 || cfg->n_par > HX_FIT_MAX_PAR || cfg->n_res < 1 || cfg->n_res > HX_FIT_MAX_RES ||
      cfg->max_iter < 1 || !(cfg->tol >= 0.0))
    return 0;
  for (int j = 0; j < cfg->n_par; j++)
    if (!(cfg->lo[j] < cfg->hi[j]) || !(cfg->fd_step[j] > 0.0))
      return 0;
  return 1;
}

/* sum of squares of r[0..n) */
static double sum_sq(const double *r, int n)
{
  double s = 0.0;
  for (int i = 0; i < n; i++)
    s += r[i] * r[i];
  return s;
}

/* clamp p into the bounds */
static void clamp(const hx_fit_lm_cfg *cfg, double *p)
{
  for (int j = 0; j < cfg->n_par; j++)
    p[j] = p[j] < cfg->lo[j] ? cfg->lo[j] : (p[j] > cfg->hi[j] ? cfg->hi[j] : p[j]);
}

/* evaluate the residuals and their cost; +inf if f fails or gives a non-finite value */
static double evaluate(const hx_fit_lm_cfg *cfg, hx_fit_residual_fn f, void *ctx, const double *p,
                       double *r, hx_fit_lm_result *res)
{
  res->evaluations++;
  if (f(ctx, p, r) != 0)
    return INFINITY;
  double c = sum_sq(r, cfg->n_res);
  return isfinite(c) ? c : INFINITY;
}

/* forward-difference Jacobian J[i * n_par + j] = dr_i/dp_j (steps backwards at an upper bound);
 * returns 0, or -1 if a perturbed point cannot be evaluated */
static int jacobian(const hx_fit_lm_cfg *cfg, hx_fit_residual_fn f, void *ctx, const double *p,
                    const double *r, double *J, hx_fit_lm_result *res)
{
  double pp[HX_FIT_MAX_PAR], rp[HX_FIT_MAX_RES];
  memcpy(pp, p, sizeof(double) * (size_t)cfg->n_par);
  for (int j = 0; j < cfg->n_par; j++) {
    double h = p[j] + cfg->fd_step[j] > cfg->hi[j] ? -cfg->fd_step[j] : cfg->fd_step[j];
    pp[j] = p[j] + h;
    if (!isfinite(evaluate(cfg, f, ctx, pp, rp, res)))
      return -1;
    for (int i = 0; i < cfg->n_res; i++)
      J[i * cfg->n_par + j] = (rp[i] - r[i]) / h;
    pp[j] = p[j];
  }
  return 0;
}

/* normal equations: A = J^T J, g = J^T r */
static void normal_equations(int m, int n, const double *J, const double *r, double *A, double *g)
{
  for (int a = 0; a < n; a++) {
    g[a] = 0.0;
    for (int i = 0; i < m; i++)
      g[a] += J[i * n + a] * r[i];
    for (int b = 0; b <= a; b++) {
      double s = 0.0;
      for (int i = 0; i < m; i++)
        s += J[i * n + a] * J[i * n + b];
      A[a * n + b] = A[b * n + a] = s;
    }
  }
}

/* 1 if parameter j sits on a bound that the descent direction -g pushes it against */
static int pinned(const hx_fit_lm_cfg *cfg, const double *p, const double *g, int j)
{
  return (p[j] <= cfg->lo[j] && g[j] > 0.0) || (p[j] >= cfg->hi[j] && g[j] < 0.0);
}

/* the damped step (A + lambda diag(A)) delta = -g over the parameters not pinned to a bound
 * (pinned ones do not move); 0, or -1 if the system is singular */
static int damped_step(const hx_fit_lm_cfg *cfg, const double *p, const double *A, const double *g,
                       double lambda, double *delta)
{
  int n = cfg->n_par;
  double B[HX_FIT_MAX_PAR * HX_FIT_MAX_PAR], rhs[HX_FIT_MAX_PAR], dmax = 0.0;
  for (int j = 0; j < n; j++)
    dmax = fmax(dmax, A[j * n + j]);
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++)
      B[a * n + b] = (pinned(cfg, p, g, a) || pinned(cfg, p, g, b)) ? (a == b) : A[a * n + b];
  for (int j = 0; j < n; j++) {
    int pin = pinned(cfg, p, g, j);
    if (!pin)
      B[j * n + j] += lambda * fmax(A[j * n + j], 1e-12 * dmax + 1e-300);
    rhs[j] = pin ? 0.0 : -g[j];
  }
  return hx_mn_solve_spd(B, n, rhs, delta);
}

/* try damped steps, raising the damping until one lowers the cost; returns 1 if one did
 * (p, r, *cost updated), 0 if the damping ran out */
static int improve(const hx_fit_lm_cfg *cfg, hx_fit_residual_fn f, void *ctx, const double *A,
                   const double *g, double *lambda, double *p, double *r, double *cost,
                   hx_fit_lm_result *res)
{
  int n = cfg->n_par;
  while (*lambda < 1e12) {
    double delta[HX_FIT_MAX_PAR], pn[HX_FIT_MAX_PAR], rn[HX_FIT_MAX_RES];
    if (damped_step(cfg, p, A, g, *lambda, delta) == 0) {
      for (int j = 0; j < n; j++)
        pn[j] = p[j] + delta[j];
      clamp(cfg, pn);
      double cn = evaluate(cfg, f, ctx, pn, rn, res);
      if (cn < *cost) {
        memcpy(p, pn, sizeof(double) * (size_t)n);
        memcpy(r, rn, sizeof(double) * (size_t)cfg->n_res);
        *cost = cn;
        *lambda = fmax(*lambda / 10.0, 1e-12);
        return 1;
      }
    }
    *lambda *= 10.0;
  }
  return 0;
}

/* Levenberg-Marquardt with Marquardt's diagonal scaling, steps clamped to the bounds */
int hx_fit_lm_solve(const hx_fit_lm_cfg *cfg, hx_fit_residual_fn f, hx_fit_progress_fn progress,
                    void *ctx, double *p, hx_fit_lm_result *res)
{
  memset(res, 0, sizeof *res);
  if (!cfg_valid(cfg))
    return -1;
  int n = cfg->n_par, m = cfg->n_res;
  double r[HX_FIT_MAX_RES], J[HX_FIT_MAX_RES * HX_FIT_MAX_PAR];
  double A[HX_FIT_MAX_PAR * HX_FIT_MAX_PAR], g[HX_FIT_MAX_PAR], lambda = 1e-3;
  clamp(cfg, p);
  double cost = evaluate(cfg, f, ctx, p, r, res);
  if (!isfinite(cost))
    return -1;
  while (res->iterations < cfg->max_iter && cost > 0.0) {
    res->iterations++;
    if (jacobian(cfg, f, ctx, p, r, J, res) != 0)
      break;
    normal_equations(m, n, J, r, A, g);
    double before = cost;
    int moved = improve(cfg, f, ctx, A, g, &lambda, p, r, &cost, res);
    if (progress)
      progress(ctx, res->iterations, cost, lambda);
    if (!moved || before - cost <= cfg->tol * before) {
      res->converged = 1;
      break;
    }
  }
  if (cost == 0.0)
    res->converged = 1;
  res->cost = cost;
  return 0;
}
