/* hx_alloc: least-norm control allocation with prioritised desaturation.
 *
 * P = E^T (E E^T)^-1 is the minimum-norm solution of E T = w: it does not
 * depend on how the rows of E are scaled, so the mixed units (N, N m) need
 * no weighting. Every feasibility test below is linear in the unknowns, so
 * the set of feasible scales is an interval that contains 0 whenever the
 * collective alone fits, and a bisection on it is exact to its tolerance.
 */
#include "hx_alloc.h"
#include "hx_math.h"

#include <math.h>
#include <string.h>

/* bisection steps for the roll/pitch scale: 2^-40 of the moment */
#define ALLOC_BISECT 40

/* the effectiveness rows of rotor i about point p */
static void alloc_column(const hx_rotor_cfg *rc, int i, const double p[3], double kq_kt, double col[4])
{
  double pos[3];
  hx_rotor_pos(rc, i, pos);
  col[HX_AX_THRUST] = 1.0;
  col[HX_AX_MX] = -(pos[1] - p[1]);
  col[HX_AX_MY] = pos[0] - p[0];
  col[HX_AX_MZ] = rc->spin[i] * kq_kt;
}

/* build the effectiveness and its inverse for moments about point */
int hx_alloc_build(hx_alloc *al, const hx_rotor_cfg *rc, const double point[3])
{
  static const double origin[3] = {0, 0, 0};
  const double *p = point ? point : origin;
  double kt = hx_rotor_kt(rc), kq = hx_rotor_kq(rc);

  memset(al, 0, sizeof(*al));
  if (!(kt > 0) || rc->n < 4 || rc->n > HX_MAX_ROTORS)
    return -1;
  al->n = rc->n;
  al->kt = kt;
  al->w_min = rc->omega_min;
  al->w_max = rc->omega_max;
  al->t_min = kt * rc->omega_min * rc->omega_min;
  al->t_max = kt * rc->omega_max * rc->omega_max;
  for (int k = 0; k < 3; k++)
    al->point[k] = p[k];
  for (int i = 0; i < rc->n; i++) {
    double col[4];
    alloc_column(rc, i, p, kq / kt, col);
    for (int j = 0; j < HX_NAX; j++)
      al->eff[j][i] = col[j];
  }

  /* G = E E^T; column j of G^-1 solves G x = e_j; P = E^T G^-1 */
  double g[16] = {0}, ginv[16];
  for (int r = 0; r < 4; r++)
    for (int c = 0; c < 4; c++)
      for (int i = 0; i < al->n; i++)
        g[4 * r + c] += al->eff[r][i] * al->eff[c][i];
  for (int j = 0; j < 4; j++) {
    double e[4] = {0}, x[4];
    e[j] = 1;
    if (hx_m4_solve(x, g, e) != 0)
      return -1;
    for (int r = 0; r < 4; r++)
      ginv[4 * r + j] = x[r];
  }
  for (int i = 0; i < al->n; i++)
    for (int j = 0; j < 4; j++) {
      double s = 0;
      for (int r = 0; r < 4; r++)
        s += al->eff[r][i] * ginv[4 * r + j];
      al->pinv[i][j] = s;
    }
  return 0;
}

/* thrust vector P w for a wrench w */
static void alloc_apply(const hx_alloc *al, const double w[4], double *t)
{
  for (int i = 0; i < al->n; i++) {
    double s = 0;
    for (int j = 0; j < 4; j++)
      s += al->pinv[i][j] * w[j];
    t[i] = s;
  }
}

/* tolerance on the thrust bounds (N) */
static double alloc_tol(const hx_alloc *al)
{
  return 1e-12 * fmax(al->t_max, 1.0);
}

/* interval [lo, hi] of shifts s with base + s dir within the bounds (exact, so that a shift at an end
 * of it lands within rounding of a bound, well inside the clamp's tolerance); returns 1 if not empty */
static int alloc_shift_range(const hx_alloc *al, const double *base, const double *dir,
                             double *lo, double *hi)
{
  double tol = alloc_tol(al);
  *lo = -INFINITY;
  *hi = INFINITY;
  for (int i = 0; i < al->n; i++) {
    double a = al->t_min - base[i], b = al->t_max - base[i];
    if (fabs(dir[i]) < 1e-12) {
      if (a > tol || b < -tol)
        return 0;
    } else if (dir[i] > 0) {
      *lo = fmax(*lo, a / dir[i]);
      *hi = fmin(*hi, b / dir[i]);
    } else {
      *lo = fmax(*lo, b / dir[i]);
      *hi = fmin(*hi, a / dir[i]);
    }
  }
  return *lo <= *hi;
}

/* base + s v, n entries */
static void alloc_axpy(int n, const double *base, const double *v, double s, double *out)
{
  for (int i = 0; i < n; i++)
    out[i] = base[i] + s * v[i];
}

/* largest s in [0, 1] with base + s v within the bounds (no shift); 0 if base itself does not fit */
static double alloc_max_scale(const hx_alloc *al, const double *base, const double *v)
{
  double lo, hi;
  if (!alloc_shift_range(al, base, v, &lo, &hi) || lo > 0)
    return 0;
  return fmin(1.0, fmax(0.0, hi));
}

/* keep as much of the roll/pitch thrusts t_rp on top of t0 as fits with a collective shift along
 * dcol; returns the scale kept and sets *shift (the shift closest to zero at that scale) */
static double alloc_fit_rp(const hx_alloc *al, const double *t0, const double *t_rp,
                           const double *dcol, double *shift)
{
  double tmp[HX_MAX_ROTORS], lo, hi;
  *shift = 0;
  alloc_axpy(al->n, t0, t_rp, 1.0, tmp);
  if (alloc_shift_range(al, tmp, dcol, &lo, &hi)) {
    *shift = fmin(fmax(0.0, lo), hi);
    return 1.0;
  }
  if (!alloc_shift_range(al, t0, dcol, &lo, &hi))
    return 0.0;  // the collective alone does not fit: the last clamp decides
  double s_ok = 0, s_bad = 1;
  *shift = fmin(fmax(0.0, lo), hi);
  for (int it = 0; it < ALLOC_BISECT; it++) {
    double s = 0.5 * (s_ok + s_bad);
    alloc_axpy(al->n, t0, t_rp, s, tmp);
    if (alloc_shift_range(al, tmp, dcol, &lo, &hi)) {
      s_ok = s;
      *shift = fmin(fmax(0.0, lo), hi);
    } else {
      s_bad = s;
    }
  }
  return s_ok;
}

/* clamp the thrusts into the bounds; count and flag the axes each rotor clamped by more than the
 * tolerance leaves short (a rotor a rounding error past its bound is clamped silently) */
static void alloc_clamp(const hx_alloc *al, hx_alloc_result *res)
{
  double tol = alloc_tol(al);
  for (int i = 0; i < al->n; i++) {
    double t = res->thrust[i];
    int side = !isfinite(t) ? -1 : t > al->t_max + tol ? 1 : t < al->t_min - tol ? -1 : 0;
    res->thrust[i] = isfinite(t) ? fmin(fmax(t, al->t_min), al->t_max) : al->t_min;
    if (side == 0)
      continue;
    res->clamped++;
    for (int j = 0; j < HX_NAX; j++) {
      double eff = side * al->pinv[i][j];
      if (eff > 1e-12)
        res->sat_pos[j] = 1;
      else if (eff < -1e-12)
        res->sat_neg[j] = 1;
    }
  }
}

/* flag axis j as short in the direction of its demand d */
static void alloc_flag(hx_alloc_result *res, int j, double d)
{
  if (d > 0)
    res->sat_pos[j] = 1;
  else if (d < 0)
    res->sat_neg[j] = 1;
}

/* rotor speed commands sqrt(T_i / k_T), kept within the speed limits */
static void alloc_speeds(const hx_alloc *al, hx_alloc_result *res)
{
  for (int i = 0; i < al->n; i++) {
    double w = sqrt(fmax(res->thrust[i], 0.0) / al->kt);
    res->omega[i] = fmin(fmax(w, al->w_min), al->w_max);
  }
}

/* allocate the wrench w with prioritised desaturation */
void hx_alloc_solve(const hx_alloc *al, const double w_in[HX_NAX], hx_alloc_result *res)
{
  double w[4], t0[HX_MAX_ROTORS] = {0}, t_rp[HX_MAX_ROTORS] = {0}, t_y[HX_MAX_ROTORS] = {0};
  double dcol[HX_MAX_ROTORS] = {0};
  double base[HX_MAX_ROTORS] = {0};

  memset(res, 0, sizeof(*res));
  for (int j = 0; j < 4; j++)
    w[j] = isfinite(w_in[j]) ? w_in[j] : 0.0;
  alloc_apply(al, (const double[4]){w[0], 0, 0, 0}, t0);
  alloc_apply(al, (const double[4]){0, w[1], w[2], 0}, t_rp);
  alloc_apply(al, (const double[4]){0, 0, 0, w[3]}, t_y);
  alloc_apply(al, (const double[4]){1, 0, 0, 0}, dcol);

  res->scale_rp = alloc_fit_rp(al, t0, t_rp, dcol, &res->shift);
  for (int i = 0; i < al->n; i++)
    base[i] = t0[i] + res->scale_rp * t_rp[i] + res->shift * dcol[i];
  res->scale_yaw = alloc_max_scale(al, base, t_y);
  alloc_axpy(al->n, base, t_y, res->scale_yaw, res->thrust);

  if (res->scale_rp < 1) {
    alloc_flag(res, HX_AX_MX, w[1]);
    alloc_flag(res, HX_AX_MY, w[2]);
  }
  if (res->scale_yaw < 1)
    alloc_flag(res, HX_AX_MZ, w[3]);
  if (res->shift != 0)
    alloc_flag(res, HX_AX_THRUST, -res->shift);
  alloc_clamp(al, res);
  alloc_speeds(al, res);
  hx_alloc_wrench(al, res->thrust, res->achieved);
}

/* wrench that rotor thrusts produce */
void hx_alloc_wrench(const hx_alloc *al, const double *thrust, double w[HX_NAX])
{
  for (int j = 0; j < HX_NAX; j++) {
    double s = 0;
    for (int i = 0; i < al->n; i++)
      s += al->eff[j][i] * thrust[i];
    w[j] = s;
  }
}

/* largest moment about axis in direction sign on top of a collective, no desaturation */
double hx_alloc_max_moment(const hx_alloc *al, double collective, int axis, int sign)
{
  double t0[HX_MAX_ROTORS], v[HX_MAX_ROTORS], lo, hi;
  double w0[4] = {collective, 0, 0, 0}, w1[4] = {0, 0, 0, 0};
  if (axis < HX_AX_MX || axis > HX_AX_MZ)
    return 0;
  w1[axis] = sign >= 0 ? 1.0 : -1.0;
  alloc_apply(al, w0, t0);
  alloc_apply(al, w1, v);
  if (!alloc_shift_range(al, t0, v, &lo, &hi) || lo > 0 || hi < 0)
    return 0;
  return isfinite(hi) ? hi : 0;
}

/* least-squares virtual inputs of the paper's mixer: (B^T B) u = B^T omega, B_i = (1, cos, sin, s) */
void hx_alloc_virtual(const hx_rotor_cfg *rc, const double *omega, double u[4])
{
  double a[16] = {0}, b[4] = {0};
  for (int i = 0; i < rc->n; i++) {
    double row[4] = {1, cos(rc->angle[i]), sin(rc->angle[i]), (double)rc->spin[i]};
    for (int r = 0; r < 4; r++) {
      b[r] += row[r] * omega[i];
      for (int c = 0; c < 4; c++)
        a[4 * r + c] += row[r] * row[c];
    }
  }
  if (hx_m4_solve(u, a, b) != 0)
    u[0] = u[1] = u[2] = u[3] = 0;
}
