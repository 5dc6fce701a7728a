/* cli_pendulum: `hexsim pendulum`, a moment of inertia identified from the period of a
 * compound-pendulum swing (docs/model.md §6; the formula is common/ident/hx_pendulum.c).
 */
#include "cli.h"
#include "hx_math.h"
#include "hx_pendulum.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CMD "pendulum"
#define MAX_PERIODS 64
#define G_DEFAULT 9.806   /* m/s^2, the paper's Table 7 */

typedef struct {
  double mass;                 /* kg */
  double distance;             /* m, pivot axis to CG */
  double period[MAX_PERIODS];  /* s, measured periods */
  int n_period;                /* how many (0: none given) */
  double gravity;              /* m/s^2 */
  double amplitude;            /* deg, swing amplitude of the measurement (0: small) */
  char axis;                   /* 'x', 'y', 'z', or 0 for none */
} pendulum_opts;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim pendulum --mass M --distance D --period T[,T,...] [--axis x|y|z]\n"
          "                       [--amplitude DEG] [--gravity G]\n"
          "\n"
          "Identify a moment of inertia by the compound-pendulum method (docs/model.md §6):\n"
          "hang the body from a horizontal pivot axis at distance D from its centre of gravity,\n"
          "let it swing freely, and time the period T. Then\n"
          "  J_pivot = M g D T^2 / (4 pi^2)   about the pivot axis,\n"
          "  J_cg    = J_pivot - M D^2        about the parallel axis through the CG.\n"
          "\n"
          "  --mass M         mass of the swinging body, kg\n"
          "  --distance D     distance from the pivot axis to the CG, m\n"
          "  --period T       measured period, s; several comma-separated measurements are\n"
          "                   averaged and their standard error is carried to the result\n"
          "  --axis x|y|z     the body axis the pivot axis is parallel to: J_cg is then J_xx,\n"
          "                   J_yy or J_zz of the body (default: not named)\n"
          "  --amplitude DEG  amplitude of the timed swings, deg (default 0: small swings); the\n"
          "                   period is corrected to its small-angle value (exact for the\n"
          "                   nonlinear pendulum: T0 = T agm(1, cos(amplitude / 2)))\n"
          "  --gravity G      m/s^2 (default 9.806, the paper's Table 7)\n");
}

/* parse a finite number > 0 (>= 0 when zero_ok); 0, or -1 with a message naming the option */
static int parse_positive(const char *opt, const char *text, int zero_ok, double *out)
{
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !isfinite(v) || v < 0.0 || (v == 0.0 && !zero_ok)) {
    cli_error(CMD, "--%s takes a number %s (got '%s')", opt, zero_ok ? ">= 0" : "> 0", text);
    return -1;
  }
  *out = v;
  return 0;
}

/* parse the list of periods; 0, or -1 with a message */
static int parse_periods(const char *text, pendulum_opts *o)
{
  o->n_period = cli_parse_list(text, o->period, MAX_PERIODS);
  int ok = o->n_period > 0;
  for (int i = 0; ok && i < o->n_period; i++)
    ok = isfinite(o->period[i]) && o->period[i] > 0.0;
  if (!ok)
    cli_error(CMD, "--period takes periods in s, > 0, comma-separated, at most %d (got '%s')",
              MAX_PERIODS, text);
  return ok ? 0 : -1;
}

/* handle one option; 0, 1 for --help, -1 on a usage error */
static int parse_option(int ch, const char *arg, void *ctx)
{
  pendulum_opts *o = ctx;
  switch (ch) {
  case 'm': return parse_positive("mass", arg, 0, &o->mass);
  case 'd': return parse_positive("distance", arg, 0, &o->distance);
  case 't': return parse_periods(arg, o);
  case 'g': return parse_positive("gravity", arg, 0, &o->gravity);
  case 'a':
    if (parse_positive("amplitude", arg, 1, &o->amplitude) != 0)
      return -1;
    if (o->amplitude >= 180.0) {
      cli_error(CMD, "--amplitude must be below 180 deg (got '%s')", arg);
      return -1;
    }
    return 0;
  case 'x':
    if (strlen(arg) != 1 || !strchr("xyz", arg[0])) {
      cli_error(CMD, "--axis takes x, y or z (got '%s')", arg);
      return -1;
    }
    o->axis = arg[0];
    return 0;
  case 'h': return 1;
  default: return -1;
  }
}

/* parse the command line; 0, 1 for --help, -1 on a usage error */
static int parse_args(int argc, char **argv, pendulum_opts *o)
{
  static const struct option longopts[] = {
    {"mass", required_argument, NULL, 'm'},      {"distance", required_argument, NULL, 'd'},
    {"period", required_argument, NULL, 't'},    {"gravity", required_argument, NULL, 'g'},
    {"amplitude", required_argument, NULL, 'a'}, {"axis", required_argument, NULL, 'x'},
    {"help", no_argument, NULL, 'h'},            {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->gravity = G_DEFAULT;
  int rc = cli_getopt(CMD, argc, argv, longopts, parse_option, o, 0, NULL);
  if (rc != 0)
    return rc;
  const char *missing = o->mass == 0.0 ? "--mass" : o->distance == 0.0 ? "--distance"
                        : o->n_period == 0 ? "--period" : NULL;
  if (missing) {
    cli_error(CMD, "%s is required", missing);
    return -1;
  }
  return 0;
}

/* mean and standard error of the mean of x[0..n) (standard error 0 for one value) */
static void mean_stderr(const double *x, int n, double *mean, double *se)
{
  double s = 0.0, ss = 0.0;
  for (int i = 0; i < n; i++)
    s += x[i];
  *mean = s / n;
  for (int i = 0; i < n; i++)
    ss += (x[i] - *mean) * (x[i] - *mean);
  *se = n > 1 ? sqrt(ss / (n - 1) / n) : 0.0;
}

/* print the measured inputs */
static void print_measured(const pendulum_opts *o, double t, double se, double t0)
{
  printf("Compound-pendulum identification (docs/model.md §6)\n");
  printf("  measured\n");
  printf("    mass                   M  = %.6g kg\n", o->mass);
  printf("    pivot axis to CG       D  = %.6g m\n", o->distance);
  if (o->n_period == 1)
    printf("    period                 T  = %.6g s%s\n", t,
           o->amplitude > 0.0 ? "" : " (small swings: T0 = T)");
  else
    printf("    period                 T  = %.6g s (mean of %d, standard error %.3g s)\n", t,
           o->n_period, se);
  if (o->amplitude > 0.0)
    printf("    amplitude                 = %.6g deg: small-angle period T0 = %.6g s (%+.3f %%)\n",
           o->amplitude, t0, 100.0 * (t0 - t) / t);
  printf("    gravity                g  = %.6g m/s^2\n", o->gravity);
}

/* print the identified inertia; the standard error se of T0 (s) is carried to it */
static void print_result(const pendulum_opts *o, const hx_pendulum_id *id, double t0, double se)
{
  double dj = 2.0 * id->j_pivot * se / t0;   /* dJ/dT = 2 J / T; the same for J_cg */
  char pm[64] = "";
  if (se > 0.0)
    snprintf(pm, sizeof pm, " +- %.3g", dj);
  printf("  result\n");
  printf("    J_pivot = M g D T0^2 / (4 pi^2) = %.6g%s kg m^2, about the pivot axis\n", id->j_pivot, pm);
  if (o->axis)
    printf("    J_cg    = J_pivot - M D^2       = %.6g%s kg m^2: J_%c%c, about the body's %c axis "
           "through its CG\n", id->j_cg, pm, o->axis, o->axis, o->axis);
  else
    printf("    J_cg    = J_pivot - M D^2       = %.6g%s kg m^2, about the parallel axis through "
           "the CG\n", id->j_cg, pm);
  printf("    (a point mass at D would swing with T = %.6g s; the body's J_cg is %.1f %% of "
         "J_pivot)\n", id->t_point, 100.0 * id->j_cg / id->j_pivot);
}

/* `hexsim pendulum`: see usage() */
int cli_pendulum_main(int argc, char **argv)
{
  pendulum_opts o;
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  double t, se;
  mean_stderr(o.period, o.n_period, &t, &se);
  double theta0 = hx_deg2rad(o.amplitude);
  double t0 = hx_pendulum_small_angle_period(t, theta0);
  double se0 = hx_pendulum_small_angle_period(se, theta0);
  hx_pendulum_id id;
  rc = hx_pendulum_identify(o.mass, o.distance, t0, o.gravity, &id);
  if (rc == -2) {
    cli_error(CMD, "a small-angle period of %.6g s is shorter than %.6g s, the period of a point "
              "mass at D = %.6g m: no body swings that fast (J_cg would be %.6g kg m^2 < 0); "
              "check --distance and --period", t0, id.t_point, o.distance, id.j_cg);
    return 1;
  }
  print_measured(&o, t, se, t0);
  print_result(&o, &id, t0, se0);
  return 0;
}
