/* hx_wind: the wind the plant flies in, a deterministic function of time and the run's seed.
 *
 * v_wind(t) = steady + sum_g a_g s_g(t) + R_t (u(t), v(t), w(t)), all in W (NED), m/s:
 *   steady      a constant wind;
 *   gusts       discrete gusts of MIL-F-8785C's (1 - cos) shape: s rises as
 *               (1 - cos(pi tau / length)) / 2 over `length` seconds from `start`, holds 1 for
 *               `hold` seconds, and falls back over `length` (hold 0: one full 1 - cos pulse);
 *   turbulence  Dryden turbulence, the continuous forms of MIL-F-8785C (low altitude, below
 *               1000 ft), in axes u along the steady wind's horizontal direction (north when
 *               there is none), v to its right, w down (R_t).
 *
 * Dryden spectra (one-sided, in temporal frequency w = V Omega, frozen turbulence carried past
 * the vehicle at airspeed V; MIL-F-8785C section 3.7.2.3, MIL-HDBK-1797 for the same forms):
 *   Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
 *   Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2,  w alike
 * low-altitude scales and intensities, h the altitude in feet (10 <= h <= 1000 ft):
 *   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
 *   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
 * W20 the wind speed at 20 ft: 15 kt light, 30 kt moderate, 45 kt severe.
 *
 * Realisation: a sum of sinusoids, not shaping filters on white noise. Each axis has
 * HX_WIND_LINES cosines whose frequencies lie one in each of as many log-spaced bands over
 * [f_min, f_max] (jittered inside its band), with a random phase; a line's power a^2 / 2 is the
 * analytic integral of the spectrum over its band, so the variance in the band is exact and the
 * spectrum is the Dryden form at the resolution of the bands. Why: the wind is then a pure
 * function of t (no state), defined between the base steps too (the integrator sees a smooth
 * forcing at its own internal times), so the plant, the logger and the controllers of an
 * in-process or a distributed run evaluate the very same numbers; the draw (splitmix64 from
 * the seed, exact arithmetic) is the same on every machine. Shaping filters would need state
 * carried from step to step and a piecewise-constant noise that depends on the base step.
 */
#ifndef HX_WIND_H
#define HX_WIND_H

#include <stddef.h>

#define HX_WIND_MAX_GUSTS 8
#define HX_WIND_LINES 128         /* cosines per turbulence axis */

typedef enum { HX_TURB_OFF = 0, HX_TURB_LIGHT, HX_TURB_MODERATE, HX_TURB_SEVERE } hx_turb_level;

/* One discrete (1 - cos) gust. */
typedef struct {
  double start;              /* s, when it begins to rise */
  double length;             /* s, rise time (d_m / V of MIL-F-8785C), > 0 */
  double hold;               /* s, time held at full amplitude before it falls back, >= 0 */
  double amp[3];             /* m/s, full gust velocity in W */
} hx_gust;

/* Dryden turbulence: what the scenario says, then what hx_wind_prepare derives. */
typedef struct {
  hx_turb_level level;       /* off, light, moderate or severe */
  double altitude;           /* m, height above ground of the scales and intensities; NaN: the
                              * initial altitude (set by the scenario loader) */
  double airspeed;           /* m/s, V carrying the frozen field past the vehicle; 0: W20 */
  double w20;                /* m/s, wind speed at 20 ft; 0: from the level */
  double f_min, f_max;       /* Hz, band the sinusoids cover */
  /* derived (hx_wind_prepare) */
  double sigma[3];           /* m/s, intensities of u, v, w */
  double scale[3];           /* m, scale lengths L_u, L_v, L_w */
  double v;                  /* m/s, the airspeed used */
  double axes[9];            /* turbulence axes (u, v, w) as the columns of a matrix in W */
  double freq[3][HX_WIND_LINES];  /* rad/s, line frequencies per axis */
  double amp[3][HX_WIND_LINES];   /* m/s, line amplitudes per axis */
  double phase[3][HX_WIND_LINES]; /* rad, line phases per axis */
} hx_turb_cfg;

typedef struct {
  double steady[3];          /* m/s, constant wind in W */
  int n_gusts;               /* gusts in use, 0..HX_WIND_MAX_GUSTS */
  hx_gust gust[HX_WIND_MAX_GUSTS];
  hx_turb_cfg turb;          /* turbulence (level off: none) */
} hx_wind_cfg;

/* W20 (m/s) of a turbulence level: 15, 30, 45 kt; 0 for off */
double hx_wind_w20(hx_turb_level level);

/* low-altitude Dryden intensities sigma (m/s) and scale lengths L (m) of u, v, w at altitude h_m
 * (m, clamped to 10..1000 ft) for wind speed w20 (m/s) at 20 ft */
void hx_wind_dryden_params(double h_m, double w20, double sigma[3], double scale[3]);

/* one-sided Dryden spectrum of axis (0 u, 1 v, 2 w) at w (rad/s): (m/s)^2 per rad/s */
double hx_wind_dryden_psd(int axis, double sigma, double scale, double airspeed, double w);

/* share of the axis's variance below w (rad/s): the integral of its spectrum from 0 to w / sigma^2 */
double hx_wind_dryden_cdf(int axis, double scale, double airspeed, double w);

/* derive the turbulence's parameters and lines from the seed; 0, or -1 with a message
 * (turbulence on with a non-positive airspeed, an empty band) */
int hx_wind_prepare(hx_wind_cfg *w, unsigned seed, char *err, size_t errlen);

/* the gust's shape at t: 0 before, rises to 1, holds, falls back to 0 */
double hx_wind_gust_shape(const hx_gust *g, double t);

/* the wind velocity at t (s), in W, m/s */
void hx_wind_at(const hx_wind_cfg *w, double t, double v[3]);

/* name of a turbulence level ("off", "light", "moderate", "severe") */
const char *hx_wind_level_name(hx_turb_level level);

#endif
