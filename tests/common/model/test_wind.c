/* test_wind: the wind model (common/model/hx_wind).
 *
 * Runs with the project root as working directory (tests/meson.build).
 *
 * - MIL-F-8785C's low-altitude scales and intensities, restated here in feet and knots;
 * - the spectra integrate to their intensities (the closed-form shares hx_wind_prepare uses
 *   against a numerical integral of the spectra);
 * - a long record of moderate turbulence (2^19 samples at 20 ms, 2.9 h): each axis's standard
 *   deviation within 3 % of its MIL-F-8785C sigma (the band [0.001, 20] Hz holds at least
 *   98 % of the variance), and its power spectrum (Welch, Hann windows of 8192 samples, half
 *   overlap) averaged over two-octave bands from 0.0125 Hz to 12.8 Hz within 12 % of the
 *   analytic Dryden form averaged over the same band; the figures are printed;
 * - the (1 - cos) gust's shape;
 * - reproducibility: the same seed gives the same wind bit for bit, another seed another
 *   wind, a scenario's wind is the one its run.seed draws; and the drag acts on the airspeed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_check.h"
#include "hx_dyn.h"
#include "hx_math.h"
#include "hx_scenario.h"
#include "hx_wind.h"

#define FT 0.3048
#define KT (1852.0 / 3600.0)
#define REC_LOG2 19                 /* samples in the long record, log2 */
#define REC_DT 0.02                 /* s, its sampling step */
#define SEG_LOG2 13                 /* samples per Welch segment, log2 */
#define STD_TOL 0.03                /* relative tolerance of the standard deviations */
#define PSD_TOL 0.12                /* relative tolerance of the band-averaged spectra */

/* moderate turbulence at 10 m, carried past at the level's W20 */
static void moderate(hx_wind_cfg *w, unsigned seed)
{
  char err[256];
  memset(w, 0, sizeof(*w));
  w->turb.level = HX_TURB_MODERATE;
  w->turb.altitude = 10;
  w->turb.f_min = 0.001;
  w->turb.f_max = 20;
  CHECK(hx_wind_prepare(w, seed, err, sizeof(err)) == 0);
}

/* the scales and intensities of MIL-F-8785C, low altitude */
static void test_params(void)
{
  double sigma[3], scale[3];
  double h = 10 / FT, d = 0.177 + 0.000823 * h, w20 = 30 * KT;
  hx_wind_dryden_params(10, w20, sigma, scale);
  CHECK_REL(sigma[2], 0.1 * w20, 1e-12, 0);
  CHECK_REL(sigma[0], 0.1 * w20 / pow(d, 0.4), 1e-12, 0);
  CHECK(sigma[1] == sigma[0]);
  CHECK_REL(scale[2], 10, 1e-12, 0);
  CHECK_REL(scale[0], h / pow(d, 1.2) * FT, 1e-12, 0);
  CHECK(scale[1] == scale[0]);
  CHECK_REL(hx_wind_w20(HX_TURB_LIGHT), 7.7167, 1e-4, 0);
  CHECK_REL(hx_wind_w20(HX_TURB_SEVERE), 23.15, 1e-3, 0);
  CHECK(hx_wind_w20(HX_TURB_OFF) == 0);
  /* below 10 ft the scales are those of 10 ft */
  double s1[3], l1[3];
  hx_wind_dryden_params(1, w20, sigma, scale);
  hx_wind_dryden_params(10 * FT, w20, s1, l1);
  CHECK(sigma[0] == s1[0] && scale[2] == l1[2]);
}

/* the integral of an axis's spectrum over [w0, w1] (rad/s), Simpson in log w */
static double psd_integral(int axis, double sigma, double scale, double v, double w0, double w1)
{
  double a = log(w0), b = log(w1), sum = 0;
  int n = 20000;
  for (int i = 0; i <= n; i++) {
    double w = exp(a + (b - a) * i / n);
    sum += hx_wind_dryden_psd(axis, sigma, scale, v, w) * w * (i == 0 || i == n ? 1 : i % 2 ? 4 : 2);
  }
  return sum * (b - a) / n / 3;
}

/* each spectrum's numerical integral (Simpson in log w) matches its closed-form share */
static void test_spectra_integrate(void)
{
  double sigma = 1.7, scale[3] = {60, 60, 10}, v = 12;
  for (int axis = 0; axis < 3; axis++) {
    double sum = psd_integral(axis, sigma, scale[axis], v, 1e-5, 1e4);
    double share = hx_wind_dryden_cdf(axis, scale[axis], v, 1e4) - hx_wind_dryden_cdf(axis, scale[axis], v, 1e-5);
    CHECK_REL(sum, sigma * sigma * share, 1e-8, 0);
    CHECK_REL(hx_wind_dryden_cdf(axis, scale[axis], v, 1e12), 1, 1e-9, 0);
  }
}

/* in-place radix-2 FFT of n = 2^k points (re, im) */
static void fft(double *re, double *im, int n)
{
  for (int i = 1, j = 0; i < n; i++) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j], re[j] = t;
      t = im[i];
      im[i] = im[j], im[j] = t;
    }
  }
  for (int len = 2; len <= n; len <<= 1) {
    for (int k = 0; k < len / 2; k++) {
      double wr = cos(-2 * HX_PI * k / len), wi = sin(-2 * HX_PI * k / len);
      for (int i = k; i < n; i += len) {
        int j = i + len / 2;
        double tr = wr * re[j] - wi * im[j], ti = wr * im[j] + wi * re[j];
        re[j] = re[i] - tr, im[j] = im[i] - ti;
        re[i] += tr, im[i] += ti;
      }
    }
  }
}

/* one-sided Welch estimate of rec (n samples at dt) in (m/s)^2 per rad/s, m = 2^SEG_LOG2 bins */
static void welch(const double *rec, int n, double dt, double *psd)
{
  int m = 1 << SEG_LOG2, segs = 0;
  double *re = malloc(sizeof(double) * (size_t)m), *im = malloc(sizeof(double) * (size_t)m);
  double wsum = 0;
  for (int i = 0; i < m; i++) {
    double h = 0.5 - 0.5 * cos(2 * HX_PI * i / m);
    wsum += h * h;
  }
  memset(psd, 0, sizeof(double) * (size_t)(m / 2 + 1));
  for (int s0 = 0; s0 + m <= n; s0 += m / 2, segs++) {
    for (int i = 0; i < m; i++) {
      re[i] = rec[s0 + i] * (0.5 - 0.5 * cos(2 * HX_PI * i / m));
      im[i] = 0;
    }
    fft(re, im, m);
    for (int k = 0; k <= m / 2; k++)
      psd[k] += re[k] * re[k] + im[k] * im[k];
  }
  /* |X|^2 dt / (sum h^2) is the two-sided density per Hz; one-sided per rad/s: x 2 / (2 pi) */
  for (int k = 0; k <= m / 2; k++)
    psd[k] *= dt / wsum / segs * (k == 0 || k == m / 2 ? 1 : 2) / (2 * HX_PI);
  free(re);
  free(im);
}

/* intensities and spectra of a long record against the analytic forms */
static void test_record(void)
{
  static hx_wind_cfg w;
  int n = 1 << REC_LOG2, m = 1 << SEG_LOG2;
  double *rec[3], *psd = malloc(sizeof(double) * (size_t)(m / 2 + 1));
  moderate(&w, 7);
  for (int a = 0; a < 3; a++)
    rec[a] = malloc(sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) {
    double v[3];
    hx_wind_at(&w, i * REC_DT, v);
    for (int a = 0; a < 3; a++)
      rec[a][i] = v[a];  /* no steady wind: the axes are north, east, down = u, v, w */
  }
  const hx_turb_cfg *tc = &w.turb;
  for (int a = 0; a < 3; a++) {
    double mean = 0, var = 0;
    for (int i = 0; i < n; i++)
      mean += rec[a][i];
    mean /= n;
    for (int i = 0; i < n; i++)
      var += (rec[a][i] - mean) * (rec[a][i] - mean);
    double sd = sqrt(var / n);
    printf("axis %c: sigma %.4f m/s, record's std %.4f m/s (%+.2f %%), L %.2f m\n", "uvw"[a],
           tc->sigma[a], sd, 100 * (sd / tc->sigma[a] - 1), tc->scale[a]);
    CHECK_REL(sd, tc->sigma[a], STD_TOL, 0);

    welch(rec[a], n, REC_DT, psd);
    double dw = 2 * HX_PI / (m * REC_DT), worst = 0;
    for (double f0 = 0.0125; f0 < 12.8; f0 *= 4) {
      double w0 = 2 * HX_PI * f0, w1 = 4 * w0, est = 0;
      int cnt = 0;
      for (int k = (int)ceil(w0 / dw); k * dw < w1; k++, cnt++)
        est += psd[k];
      est /= cnt;
      double ana = psd_integral(a, tc->sigma[a], tc->scale[a], tc->v, w0, w1) / (w1 - w0);
      double rel = est / ana - 1;
      worst = fmax(worst, fabs(rel));
      CHECK_REL(est, ana, PSD_TOL, 0);
    }
    printf("axis %c: worst two-octave band of the spectrum %.2f %% off the Dryden form\n", "uvw"[a],
           100 * worst);
  }
  for (int a = 0; a < 3; a++)
    free(rec[a]);
  free(psd);
}

/* the (1 - cos) gust */
static void test_gust(void)
{
  hx_gust g = {.start = 2, .length = 1.5, .hold = 0.5, .amp = {3, 0, -1}};
  CHECK(hx_wind_gust_shape(&g, 1.9) == 0);
  CHECK(hx_wind_gust_shape(&g, 2) == 0);
  CHECK_NEAR(hx_wind_gust_shape(&g, 2.75), 0.5, 1e-15);
  CHECK_NEAR(hx_wind_gust_shape(&g, 2 + 1.5 * 0.25), 0.5 * (1 - cos(HX_PI * 0.25)), 1e-15);
  CHECK_NEAR(hx_wind_gust_shape(&g, 3.5), 1, 1e-15);
  CHECK(hx_wind_gust_shape(&g, 3.8) == 1);
  CHECK_NEAR(hx_wind_gust_shape(&g, 4.75), 0.5, 1e-15);
  CHECK(hx_wind_gust_shape(&g, 5.5) == 0 && hx_wind_gust_shape(&g, 100) == 0);
  /* continuous with zero slope at the joins */
  double joins[] = {2, 3.5, 4, 5.5}, e = 1e-6;
  for (int i = 0; i < 4; i++) {
    double a = hx_wind_gust_shape(&g, joins[i] - e), b = hx_wind_gust_shape(&g, joins[i] + e);
    CHECK_NEAR(a, b, 1e-10);
  }
  /* hold 0: one full 1 - cos pulse of twice the length */
  hx_gust p = {.start = 0, .length = 2, .amp = {0, 1, 0}};
  for (double t = 0; t <= 4; t += 0.1)
    CHECK_NEAR(hx_wind_gust_shape(&p, t), 0.5 * (1 - cos(2 * HX_PI * t / 4)), 1e-15);
  /* the wind adds the gust's amplitude on the steady wind */
  hx_wind_cfg w;
  memset(&w, 0, sizeof(w));
  w.steady[0] = 1;
  w.n_gusts = 1;
  w.gust[0] = g;
  double v[3];
  hx_wind_at(&w, 3.8, v);
  CHECK(v[0] == 4 && v[1] == 0 && v[2] == -1);
}

/* same seed, same wind; another seed, another; the scenario's wind is its seed's draw */
static void test_seed(void)
{
  static hx_wind_cfg a, b, c;
  moderate(&a, 11);
  moderate(&b, 11);
  moderate(&c, 12);
  int same = 1, differs = 0;
  for (double t = 0; t < 60; t += 0.37) {
    double va[3], vb[3], vc[3];
    hx_wind_at(&a, t, va);
    hx_wind_at(&b, t, vb);
    hx_wind_at(&c, t, vc);
    same &= memcmp(va, vb, sizeof(va)) == 0;
    differs |= fabs(va[0] - vc[0]) > 0.1;
  }
  CHECK(same);
  CHECK(differs);

  static hx_scenario sc;
  char err[1024];
  const char *sets[] = {"plant.wind={steady: [0, 0, 0], turbulence: {level: moderate, altitude: 10}}",
                        "run.seed=11"};
  int rc = hx_scenario_load("scenarios/hover-arm.yaml", sets, 2, &sc, err, sizeof(err));
  if (rc)
    fprintf(stderr, "%s\n", err);
  CHECK(rc == 0);
  same = 1;
  for (double t = 0; t < 60; t += 0.37) {
    double va[3], vs[3];
    hx_wind_at(&a, t, va);
    hx_wind_at(&sc.plant.wind, t, vs);
    same &= memcmp(va, vs, sizeof(va)) == 0;
  }
  CHECK(same);
  /* the altitude defaults to the initial one */
  const char *sets3[] = {"plant.wind={turbulence: {level: light}, steady: [2, 2, 0]}"};
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", sets3, 1, &sc, err, sizeof(err)) == 0);
  CHECK_NEAR(sc.plant.wind.turb.altitude, -sc.init_pos[2], 1e-12);
  /* u along the steady wind, north-east */
  CHECK_NEAR(sc.plant.wind.turb.axes[0], sqrt(0.5), 1e-15);
  CHECK_NEAR(sc.plant.wind.turb.axes[3], sqrt(0.5), 1e-15);
}

/* bad wind sections name the file, the line and the key */
static void test_errors(void)
{
  static hx_scenario sc;
  char err[1024];
  struct {
    const char *set, *want;
  } bad[] = {
      {"plant.wind={turbulence: {level: stormy}}", "plant.wind.turbulence.level"},
      {"plant.wind={turbulence: {level: light, f_min: 2, f_max: 1}}", "plant.wind.turbulence.f_max: must be > f_min"},
      {"plant.wind={gusts: [{start: 1, length: 0, amplitude: [1, 0, 0]}]}", "plant.wind.gusts[0].length: must be > 0"},
      {"plant.wind={gusts: [{start: 1, length: 1}]}", "plant.wind.gusts[0].amplitude: missing key"},
      {"plant.wind={steady: [1, 0, 0], typo: 1}", "plant.wind.typo: unknown key"},
      {"plant.wind=[1, 0]", "plant.wind"},
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    const char *sets[] = {bad[i].set};
    int rc = hx_scenario_load("scenarios/hover-arm.yaml", sets, 1, &sc, err, sizeof(err));
    CHECK(rc < 0);
    CHECK(strstr(err, bad[i].want) != NULL);
    CHECK(strncmp(err, "--set:1: ", 9) == 0);
    if (rc == 0 || !strstr(err, bad[i].want))
      fprintf(stderr, "  got: %s\n", rc ? err : "(loaded)");
  }
}

/* the drag acts on the airspeed: still in a wind, the vehicle is pushed along it by k_t v */
static void test_drag(void)
{
  static hx_scenario sc;
  char err[1024];
  const char *sets[] = {"plant.wind={steady: [2, -1, 0], gusts: [{start: 0, length: 1, hold: 10, amplitude: [1, 0, 0]}]}"};
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", sets, 1, &sc, err, sizeof(err)) == 0);
  hx_plant_input in;
  hx_massprops mp;
  double x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0}, xd[HX_NX_MAX];
  memset(&in, 0, sizeof(in));
  memset(&mp, 0, sizeof(mp));
  mp.mass = 30;
  hx_m3_eye(mp.J_c);
  hx_m3_eye(mp.J_o);
  in.mp = mp;
  hx_dyn_init_state(&sc.plant, &mp, p0, e0, NULL, x);
  sc.plant.gravity = 0;
  CHECK(hx_dyn_deriv(&sc.plant, &in, 5, x, xd) == 0);
  CHECK_NEAR(xd[3], sc.plant.k_t * 3 / 30, 1e-15);
  CHECK_NEAR(xd[4], -sc.plant.k_t * 1 / 30, 1e-15);
  CHECK_NEAR(xd[5], 0, 1e-15);
}

int main(void)
{
  test_params();
  test_spectra_integrate();
  test_gust();
  test_seed();
  test_errors();
  test_drag();
  test_record();
  return hx_check_done();
}
