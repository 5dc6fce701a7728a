/* hx_wind: steady wind, (1 - cos) gusts and Dryden turbulence as a sum of sinusoids (see the header). */
#include "hx_wind.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hx_math.h"

#define FT 0.3048                 /* m per foot */
#define KT (1852.0 / 3600.0)      /* m/s per knot */
#define SEED_SALT 0x77696e64ULL   /* keeps the wind's draw apart from the other draws of the seed */

static const char *const level_names[] = {"off", "light", "moderate", "severe"};

const char *hx_wind_level_name(hx_turb_level level)
{
  return level >= HX_TURB_OFF && level <= HX_TURB_SEVERE ? level_names[level] : "?";
}

double hx_wind_w20(hx_turb_level level)
{
  static const double kt[] = {0, 15, 30, 45};
  return level >= HX_TURB_OFF && level <= HX_TURB_SEVERE ? kt[level] * KT : 0;
}

void hx_wind_dryden_params(double h_m, double w20, double sigma[3], double scale[3])
{
  double h = fmin(fmax(h_m / FT, 10.0), 1000.0);
  double d = 0.177 + 0.000823 * h;
  double sw = 0.1 * w20;
  sigma[2] = sw;
  sigma[0] = sigma[1] = sw / pow(d, 0.4);
  scale[2] = h * FT;
  scale[0] = scale[1] = h / pow(d, 1.2) * FT;
}

double hx_wind_dryden_psd(int axis, double sigma, double scale, double airspeed, double w)
{
  double x = scale * w / airspeed, x2 = x * x;
  if (axis == 0)
    return sigma * sigma * 2 * scale / (HX_PI * airspeed) / (1 + x2);
  return sigma * sigma * scale / (HX_PI * airspeed) * (1 + 3 * x2) / ((1 + x2) * (1 + x2));
}

/* antiderivatives in x = L w / V: u (2/pi) atan x; v, w (2 atan x - x / (1 + x^2)) / pi */
double hx_wind_dryden_cdf(int axis, double scale, double airspeed, double w)
{
  double x = scale * w / airspeed;
  if (axis == 0)
    return 2 / HX_PI * atan(x);
  return (2 * atan(x) - x / (1 + x * x)) / HX_PI;
}

/* the lines of one axis: band k spans [f_min r^k, f_min r^(k+1)], r = (f_max / f_min)^(1/N) */
static void prepare_axis(hx_turb_cfg *tc, int axis, uint64_t *s)
{
  double w0 = 2 * HX_PI * tc->f_min, ratio = pow(tc->f_max / tc->f_min, 1.0 / HX_WIND_LINES);
  for (int k = 0; k < HX_WIND_LINES; k++) {
    double lo = w0 * pow(ratio, k), hi = lo * ratio;
    double share = hx_wind_dryden_cdf(axis, tc->scale[axis], tc->v, hi) -
                   hx_wind_dryden_cdf(axis, tc->scale[axis], tc->v, lo);
    tc->freq[axis][k] = lo * pow(ratio, hx_rand_unit(s));
    tc->amp[axis][k] = tc->sigma[axis] * sqrt(2 * share);
    tc->phase[axis][k] = 2 * HX_PI * hx_rand_unit(s);
  }
}

/* turbulence axes: u along the steady wind's horizontal direction (north if none), v to the
 * right of it, w down */
static void turb_axes(const double steady[3], double axes[9])
{
  double n = hypot(steady[0], steady[1]);
  double c = n > 0 ? steady[0] / n : 1, s = n > 0 ? steady[1] / n : 0;
  double m[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  memcpy(axes, m, sizeof(m));
}

int hx_wind_prepare(hx_wind_cfg *w, unsigned seed, char *err, size_t errlen)
{
  hx_turb_cfg *tc = &w->turb;
  memset(tc->freq, 0, sizeof(tc->freq));
  memset(tc->amp, 0, sizeof(tc->amp));
  memset(tc->phase, 0, sizeof(tc->phase));
  turb_axes(w->steady, tc->axes);
  if (tc->level == HX_TURB_OFF)
    return 0;
  double w20 = tc->w20 > 0 ? tc->w20 : hx_wind_w20(tc->level);
  tc->v = tc->airspeed > 0 ? tc->airspeed : w20;
  if (!(tc->v > 0) || !(tc->f_max > tc->f_min) || !(tc->f_min > 0) || !isfinite(tc->altitude)) {
    snprintf(err, errlen, "turbulence needs airspeed > 0 (got %g m/s), 0 < f_min < f_max (got %g, %g Hz) "
             "and a finite altitude (got %g m)", tc->v, tc->f_min, tc->f_max, tc->altitude);
    return -1;
  }
  hx_wind_dryden_params(tc->altitude, w20, tc->sigma, tc->scale);
  uint64_t s = (uint64_t)seed ^ SEED_SALT;
  for (int axis = 0; axis < 3; axis++)
    prepare_axis(tc, axis, &s);
  return 0;
}

double hx_wind_gust_shape(const hx_gust *g, double t)
{
  double tau = t - g->start;
  if (tau <= 0 || !(g->length > 0))
    return 0;
  if (tau < g->length)
    return 0.5 * (1 - cos(HX_PI * tau / g->length));
  tau -= g->length + g->hold;
  if (tau <= 0)
    return 1;
  if (tau < g->length)
    return 0.5 * (1 + cos(HX_PI * tau / g->length));
  return 0;
}

/* the turbulence in its own axes (u, v, w) at t */
static void turb_at(const hx_turb_cfg *tc, double t, double uvw[3])
{
  for (int axis = 0; axis < 3; axis++) {
    double sum = 0;
    for (int k = 0; k < HX_WIND_LINES; k++)
      sum += tc->amp[axis][k] * cos(tc->freq[axis][k] * t + tc->phase[axis][k]);
    uvw[axis] = sum;
  }
}

void hx_wind_at(const hx_wind_cfg *w, double t, double v[3])
{
  hx_v3_copy(v, w->steady);
  for (int g = 0; g < w->n_gusts; g++)
    hx_v3_addscl(v, v, w->gust[g].amp, hx_wind_gust_shape(&w->gust[g], t));
  if (w->turb.level != HX_TURB_OFF) {
    double uvw[3], tw[3];
    turb_at(&w->turb, t, uvw);
    hx_m3_mulv(tw, w->turb.axes, uvw);
    hx_v3_add(v, v, tw);
  }
}
