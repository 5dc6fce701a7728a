/* cli_tune: `hexsim tune`, Ziegler-Nichols closed-loop tuning of one loop of a scenario
 * (docs/model.md §6; the search is common/study/hx_tune.c).
 */
#include "cli.h"
#include "hx_math.h"
#include "hx_tune.h"

#include <errno.h>
#include <getopt.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CMD "tune"

typedef struct {
  const char *scenario;     /* input scenario path */
  int loop;                 /* HX_LOOP_*, -1 until given */
  char rule;                /* 'p', 'i' (PI), 'd' (PID) */
  const char *out;          /* overlay path, or NULL */
  double step;              /* reference step, m or deg (0: the default) */
  double range[2];          /* gain magnitude range (0: the default) */
  cli_sets sets;            /* --set overrides */
} tune_opts;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim tune SCENARIO --loop altitude|roll|pitch|yaw [--rule p|pi|pid]\n"
          "                   [--out OVERLAY.yaml] [--step S] [--range KMIN,KMAX] [--set KEY=VALUE]...\n"
          "\n"
          "Ziegler-Nichols closed-loop tuning (docs/model.md §6), automated: run the scenario in\n"
          "process with the loop P-only (T_i = T_d = 0; the other loops keep their gains) after a\n"
          "small step of its reference, classify the error's oscillation (decaying, sustained,\n"
          "growing: the peak-to-peak amplitude ratio per cycle after the transient), bracket the\n"
          "boundary by doubling or halving the gain from the scenario's own |k_c| and bisect it in\n"
          "log k: the ultimate gain K_u, and T_u the mean peak-to-peak period there. The gain keeps\n"
          "the sign of the scenario's k_c. Then the rule's gains:\n"
          "  p: k_c = 0.5 K_u;  pi: 0.45 K_u, T_i = T_u/1.2;  pid: 0.6 K_u, T_i = T_u/2, T_d = T_u/8.\n"
          "When no gain in the range gives a sustained oscillation (no -180 deg phase) it refuses.\n"
          "It tunes the pid controller (the controller table's entry pid): a scenario naming\n"
          "another controller.name is refused.\n"
          "\n"
          "  --loop L         the loop to tune\n"
          "  --rule R         p, pi or pid (default pid)\n"
          "  --out FILE       write a scenario overlay: `base:` the input scenario, and\n"
          "                   controller.LOOP: {kc, ti, td}; `hexsim run FILE` runs it\n"
          "  --step S         reference step, m (altitude) or deg (default 0.1 m, 1 deg)\n"
          "  --range A,B      gain magnitudes searched (default |k_c| / 1e4 .. |k_c| x 1e4)\n"
          "  --set KEY=VALUE  override a scenario key (repeatable), e.g. run.duration=60; each\n"
          "                   run lasts run.duration, which must show a few cycles at K_u\n"
          "Exit status: 0 tuned, 1 refused or the scenario failed, 4 usage error.\n");
}

/* the loop named text, or -1 */
static int parse_loop(const char *text)
{
  for (int i = 0; i < HX_NLOOPS; i++)
    if (strcmp(text, hx_loop_name(i)) == 0)
      return i;
  return -1;
}

/* the rule named text ('p', 'i', 'd'), or 0 */
static char parse_rule(const char *text)
{
  return strcmp(text, "p") == 0 ? 'p' : strcmp(text, "pi") == 0 ? 'i' : strcmp(text, "pid") == 0 ? 'd' : 0;
}

/* parse a finite number > 0; 0, or -1 with a message */
static int parse_positive(const char *opt, const char *text, double *out)
{
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !isfinite(v) || v <= 0.0) {
    cli_error(CMD, "--%s takes a number > 0 (got '%s')", opt, text);
    return -1;
  }
  *out = v;
  return 0;
}

/* parse --range; 0, or -1 with a message */
static int parse_range(const char *text, tune_opts *o)
{
  if (cli_parse_list(text, o->range, 2) != 2 || !(o->range[0] > 0) || !(o->range[1] > o->range[0])) {
    cli_error(CMD, "--range takes KMIN,KMAX with 0 < KMIN < KMAX (got '%s')", text);
    return -1;
  }
  return 0;
}

/* handle one option; 0, 1 for --help, -1 on a usage error */
static int parse_option(int ch, const char *arg, void *ctx)
{
  tune_opts *o = ctx;
  switch (ch) {
  case 'l':
    if ((o->loop = parse_loop(arg)) < 0) {
      cli_error(CMD, "--loop takes altitude, roll, pitch or yaw (got '%s')", arg);
      return -1;
    }
    return 0;
  case 'r':
    if (!(o->rule = parse_rule(arg))) {
      cli_error(CMD, "--rule takes p, pi or pid (got '%s')", arg);
      return -1;
    }
    return 0;
  case 'o': o->out = arg; return 0;
  case 's': return parse_positive("step", arg, &o->step);
  case 'g': return parse_range(arg, o);
  case 'S': return cli_sets_add(&o->sets, CMD, arg);
  case 'h': return 1;
  default: return -1;
  }
}

/* parse the command line; 0, 1 for --help, -1 on a usage error */
static int parse_args(int argc, char **argv, tune_opts *o)
{
  static const struct option longopts[] = {
    {"loop", required_argument, NULL, 'l'}, {"rule", required_argument, NULL, 'r'},
    {"out", required_argument, NULL, 'o'},  {"step", required_argument, NULL, 's'},
    {"range", required_argument, NULL, 'g'}, {"set", required_argument, NULL, 'S'},
    {"help", no_argument, NULL, 'h'},       {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->loop = -1;
  o->rule = 'd';
  int rc = cli_getopt(CMD, argc, argv, longopts, parse_option, o, 1, &o->scenario);
  if (rc != 0)
    return rc;
  if (o->loop < 0) {
    cli_error(CMD, "--loop is required");
    return -1;
  }
  return 0;
}

/* print one run of the search */
static void progress(void *ctx, double k, const hx_tune_verdict *v, int bisecting)
{
  (void)ctx;
  printf("  %-8s k = %-12.6g %-15s ratio/cycle %-10.4g period %.4g s\n",
         bisecting ? "bisect" : "bracket", k, hx_tune_class_name(v->cls), v->ratio, v->period);
  fflush(stdout);
}

/* s, the controller's sample period */
static double hold_period(const hx_scenario *sc)
{
  return hx_scenario_hold(sc) * sc->dt;
}

/* say which lags gave the -180 deg phase, at w_u = 2 pi / T_u */
static void print_lags(const hx_scenario *sc, const hx_tune_result *r)
{
  double w = 2.0 * M_PI / r->tu, tau = sc->plant.rotor.tau_m, t_s = hold_period(sc);
  printf("phase lag at w_u = %.4g rad/s beyond the plant's own (double integrator with drag):\n", w);
  printf("  motor lag tau_m = %g s:            %s%.1f deg\n", tau, tau > 0 ? "" : "none, ",
         hx_rad2deg(atan(w * tau)));
  printf("  sample-and-hold at %g s (T/2):    %.1f deg\n", t_s, hx_rad2deg(0.5 * w * t_s));
  printf("  derivative filter:                 none (T_d = 0 in the P-only runs)\n");
}

/* the path of `target` relative to the directory holding `from` (both must exist); 0 or -1 */
static int relative_path(const char *target, const char *from, char *out, size_t len)
{
  char t[PATH_MAX], f[PATH_MAX], fcopy[PATH_MAX];
  snprintf(fcopy, sizeof fcopy, "%s", from);
  if (!realpath(target, t) || !realpath(dirname(fcopy), f))
    return -1;
  size_t i = 0;
  while (t[i] && t[i] == f[i])
    i++;
  if (f[i] == '\0' && t[i] == '/') {
    i++;                                  // f is a whole prefix directory of t
  } else {
    while (i > 0 && t[i - 1] != '/')
      i--;                                // back to the last common directory
  }
  size_t used = 0;
  out[0] = '\0';
  for (const char *p = f + i; *p && used < len; p++)
    if (p == f + i || *p == '/')
      used += (size_t)snprintf(out + used, len - used, "../");
  if (used < len)
    snprintf(out + used, len - used, "%s", t + i);
  return used < len ? 0 : -1;
}

/* write the overlay; 0, or -1 with a message */
static int write_overlay(const tune_opts *o, double kc, double ti, double td, const hx_tune_result *r)
{
  char rel[PATH_MAX];
  FILE *f = fopen(o->out, "w");
  if (!f || relative_path(o->scenario, o->out, rel, sizeof rel) < 0) {
    cli_error(CMD, "cannot write %s", o->out);
    if (f)
      fclose(f);
    return -1;
  }
  fprintf(f, "# Ziegler-Nichols tuning of the %s loop by `hexsim tune` (docs/model.md §6):\n"
             "# K_u = %.6g, T_u = %.6g s, rule %s.\n",
          hx_loop_name(o->loop), r->ku, r->tu, o->rule == 'p' ? "p" : o->rule == 'i' ? "pi" : "pid");
  for (int i = 0; i < o->sets.n; i++)
    fprintf(f, "# tuned with --set %s (not carried here)\n", o->sets.item[i]);
  fprintf(f, "base: %s\ncontroller:\n  %s: {kc: %.6g, ti: %.6g, td: %.6g}\n", rel,
          hx_loop_name(o->loop), kc, ti, td);
  return fclose(f) == 0 ? 0 : -1;
}

/* the search's settings from the scenario and the options */
static void tune_setup(const hx_scenario *sc, const tune_opts *o, hx_tune_cfg *cfg, hx_tune_scenario *ts)
{
  double kc = sc->pid.loop[o->loop].kc;
  double step = o->step > 0 ? o->step : (o->loop == HX_LOOP_ALT ? 0.1 : 1.0);
  hx_tune_defaults(cfg, fabs(kc));
  if (o->range[1] > 0) {
    cfg->k_min = o->range[0];
    cfg->k_max = o->range[1];
    cfg->k_start = sqrt(o->range[0] * o->range[1]);
    if (fabs(kc) >= o->range[0] && fabs(kc) <= o->range[1])
      cfg->k_start = fabs(kc);
  }
  ts->sc = sc;
  ts->loop = o->loop;
  ts->sign = kc < 0 ? -1.0 : 1.0;
  ts->step = o->loop == HX_LOOP_ALT ? step : hx_deg2rad(step);
  ts->t_step = hold_period(sc);
}

/* the result in the paper's Table 5 form */
static void print_result(const tune_opts *o, const hx_scenario *sc, const hx_tune_result *r,
                         double kc, double ti, double td)
{
  const char *unit = o->loop == HX_LOOP_ALT ? "rad/s per m" : sc->pid.attitude_in_degrees
                     ? "rad/s per deg" : "rad/s per rad";
  printf("\nK_u = %.6g (%s), T_u = %.6g s, from %d runs (bracket %.6g .. %.6g)\n",
         (sc->pid.loop[o->loop].kc < 0 ? -1 : 1) * r->ku, unit, r->tu, r->runs, r->k_lo, r->k_hi);
  print_lags(sc, r);
  printf("\nZiegler-Nichols %s gains (Table 5 form):\n", o->rule == 'p' ? "P" : o->rule == 'i' ? "PI" : "PID");
  printf("loop       k_c            T_i (s)      T_d (s)\n");
  printf("%-10s %-14.6g %-12.6g %.6g\n", hx_loop_name(o->loop), kc, ti, td);
}

/* `hexsim tune`: see usage() */
int cli_tune_main(int argc, char **argv)
{
  tune_opts o;
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  static hx_scenario sc;
  if (cli_load_scenario(o.scenario, &o.sets, &sc) != 0 || cli_controller(&sc, &o.sets) != 0)
    return CLI_EXIT_INPUT;
  if (strcmp(sc.controller, "pid") != 0) {
    char msg[160];
    snprintf(msg, sizeof msg, "'%s': hexsim tune tunes the pid controller's four loops only "
             "(try --set controller.name=pid)", sc.controller);
    cli_key_error(&sc, &o.sets, "controller.name", msg);
    return CLI_EXIT_INPUT;
  }
  hx_tune_cfg cfg;
  hx_tune_scenario ts;
  hx_tune_result res;
  tune_setup(&sc, &o, &cfg, &ts);
  hx_tune_trace tr = {0};
  tr.cap = (int)(sc.steps / hx_scenario_hold(&sc)) + 2;
  if (!(tr.e = malloc(sizeof(double) * (size_t)tr.cap))) {
    cli_error(CMD, "out of memory");
    return 1;
  }
  printf("tuning the %s loop of %s: P-only, step %g %s, gains %.6g .. %.6g\n", hx_loop_name(o.loop),
         o.scenario, o.loop == HX_LOOP_ALT ? ts.step : hx_rad2deg(ts.step),
         o.loop == HX_LOOP_ALT ? "m" : "deg", cfg.k_min, cfg.k_max);
  rc = hx_tune_search(&cfg, hx_tune_scenario_plant, &ts, &tr, progress, NULL, &res);
  free(tr.e);
  if (rc != 0) {
    cli_error(CMD, "cannot tune the %s loop: %s", hx_loop_name(o.loop), res.reason);
    return 1;
  }
  double kc, ti, td;
  hx_tune_rule(o.rule, res.ku, res.tu, &kc, &ti, &td);
  kc *= ts.sign;
  print_result(&o, &sc, &res, kc, ti, td);
  if (o.out && write_overlay(&o, kc, ti, td, &res) < 0)
    return 1;
  if (o.out)
    printf("overlay written to %s (hexsim run %s)\n", o.out, o.out);
  return 0;
}
