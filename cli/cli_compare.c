/* cli_compare: `hexsim compare`, one scenario run once per controller, and a table of figures.
 *
 * Each run is a whole `hexsim run` (this very executable, as a child process, so the runs go
 * through the launcher, the real service processes and Cyclone DDS on the same configuration
 * as `hexsim run`: --dds-config, else $CYCLONEDDS_URI, else the shipped loopback config). The
 * figures come from each run's CSV files (common/study/hx_compare) over the arm's motion window; the
 * table goes to DIR/comparison.md, DIR/comparison.csv and DIR/comparison.html (with the plot),
 * the error plot (gnuplot) to DIR/comparison.png and .svg.
 */
#include "cli.h"
#include "hx_ctl.h"
#include "cli_proc.h"
#include "hx_compare.h"
#include "hx_math.h"
#include "hx_scenario.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define CMD "compare"
#define CMP_MAX 8                 /* controllers in one comparison */
#define CMP_NAME_MAX 48           /* bytes of a controller's name */
#define SAT_TOL 1e-6              /* rad/s, a command this close to a rotor limit is at it */
#define MASSPROPS_SUFFIX "-massprops"
#define COND_MAX 4                /* wind conditions in one comparison */
#define REFERENCE_NAME "cascade-massprops" /* the column the new controllers' ratios are taken to */

/* the stop flag, set by SIGINT / SIGTERM */
static volatile sig_atomic_t compare_stop_flag;

typedef struct {
  const char *scenario;                     /* scenario file */
  cli_sets sets;                            /* --set overrides, for every run */
  char names[CMP_MAX][CMP_NAME_MAX];        /* controllers, in table order */
  int n;                                    /* how many */
  char out[1024];                           /* output folder */
  const char *dds_config;                   /* --dds-config, or NULL */
  const char *domain;                       /* --domain, or NULL */
  char run_id[40];                          /* prefix of the runs' ids */
  int window_given;                         /* 1: --window */
  double window[2];                         /* s, --window T0,T1 */
  int quiet;                                /* --quiet: no progress */
  int inprocess;                            /* --inprocess: each run in one process, no DDS */
  char command[2048];                       /* the command line, for the table's heading */
  int n_cond;                               /* wind conditions, 1..COND_MAX */
  int cond[COND_MAX];                       /* each an index in wind_conds */
} cmp_opts;

/* a wind condition: its name (--wind), the setting that makes it and its heading */
typedef struct {
  const char *name;
  const char *set;
  const char *title;
} cmp_wind;

static const cmp_wind wind_conds[] = {
  {"still", "plant.wind=[0, 0, 0]", "Still air"},
  {"light", "plant.wind={turbulence: {level: light}}", "Light turbulence (Dryden, MIL-F-8785C)"},
  {"moderate", "plant.wind={turbulence: {level: moderate}}", "Moderate turbulence (Dryden, MIL-F-8785C)"},
  {"severe", "plant.wind={turbulence: {level: severe}}", "Severe turbulence (Dryden, MIL-F-8785C)"},
};
#define N_WIND ((int)(sizeof(wind_conds) / sizeof(wind_conds[0])))

/* one controller's run and figures */
typedef struct {
  hx_compare_metrics m;                     /* its figures */
  double wall;                              /* s, wall time of its run */
} cmp_result;

/* signal handler: only sets the flag */
static void compare_on_signal(int sig)
{
  (void)sig;
  compare_stop_flag = 1;
}

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim compare SCENARIO [--controllers LIST] [--wind LIST] [--out DIR]\n"
          "                      [--set KEY=VALUE]... [--window T0,T1] [--dds-config FILE]\n"
          "                      [--domain N] [--run-id ID] [--inprocess] [--quiet]\n"
          "\n"
          "Run SCENARIO once per controller, each a whole `hexsim run` (separate processes over\n"
          "Cyclone DDS, loopback-only unless --dds-config says otherwise), and compare them:\n"
          "  position RMSE       3-D |p_O - p_ref| over the window, p_ref the north, east and\n"
          "                      altitude references (and the altitude alone)\n"
          "  max attitude error  largest rotation from the roll/pitch/yaw reference attitude, deg\n"
          "  control effort      integral of sum_i (omega_i / omega_max)^2 of the commands, s\n"
          "  saturation time     time with any rotor command at omega_min or omega_max, s\n"
          "and the RMSE ratio of NAME-massprops to NAME, and of every other controller to\n"
          "cascade-massprops; once per wind condition, one table and plot each.\n"
          "\n"
          "  --controllers LIST  comma-separated (default pid,cascade,cascade-massprops,indi,\n"
          "                      geometric): a controller name as for `hexsim run --controller`;\n"
          "                      cascade runs with cascade.use_massprops=false, cascade-massprops\n"
          "                      with it true\n"
          "  --wind LIST         wind conditions, comma-separated (default still,moderate): still\n"
          "                      (plant.wind=[0, 0, 0]), light, moderate, severe (Dryden turbulence\n"
          "                      of that level, plant.wind={turbulence: {level: L}}); with more than\n"
          "                      one, each condition's files go to DIR/CONDITION/ and DIR/comparison.md\n"
          "                      holds every table\n"
          "  --out DIR           output folder (default out/compare-SCENARIO_NAME): comparison.md,\n"
          "                      .csv, .html, comparison.png/.svg (gnuplot), and per controller\n"
          "                      the run's folder NAME/ (with errors.csv) and its log NAME.log\n"
          "  --set KEY=VALUE     override a scenario key in every run (repeatable)\n"
          "  --window T0,T1      the window of the figures, s (default: the arm's motion, from the\n"
          "                      first to the last step at which a joint moves)\n"
          "  --dds-config FILE   Cyclone DDS configuration, passed to every run\n"
          "  --domain N          DDS domain id, passed to every run\n"
          "  --run-id ID         prefix of the runs' ids (default cmpPID); run NAME is ID-NAME\n"
          "  --inprocess         each run as `hexsim run --inprocess` (one process, no DDS: the\n"
          "                      same controllers and byte-identical files); excludes --dds-config\n"
          "                      and --domain\n"
          "  --quiet             no progress on stderr\n"
          "\n"
          "Exit status: 0 if every run completed and the table is written; 1 for bad input; 2 if a\n"
          "run did not complete (its log is named; a run's own status 1 or 4 is passed on); 3 if\n"
          "interrupted; 4 for a usage error.\n");
}

/* 1 if text is a usable controller name (letters, digits, '-', '_') */
static int valid_name(const char *text, size_t len)
{
  if (len == 0 || len >= CMP_NAME_MAX)
    return 0;
  for (size_t i = 0; i < len; i++)
    if (!(text[i] == '-' || text[i] == '_' || (text[i] >= 'a' && text[i] <= 'z') ||
          (text[i] >= 'A' && text[i] <= 'Z') || (text[i] >= '0' && text[i] <= '9')))
      return 0;
  return 1;
}

/* parse --controllers; 0, or -1 with a message */
static int parse_controllers(const char *list, cmp_opts *o)
{
  o->n = 0;
  for (const char *p = list; *p;) {
    size_t len = strcspn(p, ",");
    if (!valid_name(p, len) || o->n >= CMP_MAX) {
      cli_error(CMD, "--controllers takes 1 to %d names of letters, digits, '-' and '_', "
                "separated by commas (got '%s')", CMP_MAX, list);
      return -1;
    }
    snprintf(o->names[o->n++], CMP_NAME_MAX, "%.*s", (int)len, p);
    p += len + (p[len] == ',');
  }
  return o->n > 0 ? 0 : (cli_error(CMD, "--controllers: empty list"), -1);
}

/* parse --wind; 0, or -1 with a message */
static int parse_wind(const char *list, cmp_opts *o)
{
  o->n_cond = 0;
  for (const char *p = list; *p;) {
    size_t len = strcspn(p, ",");
    int k = 0;
    while (k < N_WIND && !(strlen(wind_conds[k].name) == len && strncmp(p, wind_conds[k].name, len) == 0))
      k++;
    if (k == N_WIND || o->n_cond >= COND_MAX) {
      cli_error(CMD, "--wind takes 1 to %d of still, light, moderate, severe, separated by commas "
                "(got '%s')", COND_MAX, list);
      return -1;
    }
    o->cond[o->n_cond++] = k;
    p += len + (p[len] == ',');
  }
  return o->n_cond > 0 ? 0 : (cli_error(CMD, "--wind: empty list"), -1);
}

/* parse --window; 0, or -1 with a message */
static int parse_window(const char *text, cmp_opts *o)
{
  if (cli_parse_list(text, o->window, 2) != 2 || !(o->window[1] > o->window[0])) {
    cli_error(CMD, "--window takes T0,T1 with T0 < T1, in s (got '%s')", text);
    return -1;
  }
  o->window_given = 1;
  return 0;
}

/* the command line as one string (for the table's heading) */
static void record_command(int argc, char **argv, cmp_opts *o)
{
  size_t used = (size_t)snprintf(o->command, sizeof o->command, "hexsim");
  for (int i = 0; i < argc && used < sizeof o->command; i++) {
    int plain = argv[i][0] && strcspn(argv[i], " \"'$`\\{}[]*?") == strlen(argv[i]);
    used += (size_t)snprintf(o->command + used, sizeof o->command - used, plain ? " %s" : " '%s'",
                             argv[i]);
  }
}

/* handle one option; 0, 1 for --help, -1 on a usage error */
static int parse_option(int ch, const char *arg, void *ctx)
{
  cmp_opts *o = ctx;
  switch (ch) {
  case 'c': return parse_controllers(arg, o);
  case 'o': snprintf(o->out, sizeof o->out, "%s", arg); return 0;
  case 'S': return cli_sets_add(&o->sets, CMD, arg);
  case 'w': return parse_window(arg, o);
  case 'W': return parse_wind(arg, o);
  case 'D': o->dds_config = arg; return 0;
  case 'd': o->domain = arg; return 0;
  case 'r': snprintf(o->run_id, sizeof o->run_id, "%s", arg); return 0;
  case 'q': o->quiet = 1; return 0;
  case 'i': o->inprocess = 1; return 0;
  case 'h': return 1;
  default: return -1;
  }
}

/* parse the command line; 0, 1 for --help, -1 on a usage error */
static int parse_args(int argc, char **argv, cmp_opts *o)
{
  static const struct option longopts[] = {
    {"controllers", required_argument, NULL, 'c'}, {"out", required_argument, NULL, 'o'},
    {"set", required_argument, NULL, 'S'},         {"window", required_argument, NULL, 'w'},
    {"dds-config", required_argument, NULL, 'D'},  {"domain", required_argument, NULL, 'd'},
    {"run-id", required_argument, NULL, 'r'},      {"quiet", no_argument, NULL, 'q'},
    {"wind", required_argument, NULL, 'W'},        {"inprocess", no_argument, NULL, 'i'},
    {"help", no_argument, NULL, 'h'},              {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  record_command(argc, argv, o);
  parse_controllers("pid,cascade,cascade-massprops,indi,geometric", o);
  parse_wind("still,moderate", o);
  snprintf(o->run_id, sizeof o->run_id, "cmp%ld", (long)getpid());
  int rc = cli_getopt(CMD, argc, argv, longopts, parse_option, o, 1, &o->scenario);
  if (rc != 0)
    return rc;
  if (o->inprocess && (o->dds_config || o->domain)) {
    cli_error(CMD, "--inprocess excludes --dds-config and --domain");
    return -1;
  }
  return 0;
}

/* ------------------------------------------------------------ the runs */

/* 1 if name is BASE-massprops; base gets BASE */
static int massprops_variant(const char *name, char *base, size_t len)
{
  size_t n = strlen(name), s = strlen(MASSPROPS_SUFFIX);
  int yes = n > s && strcmp(name + n - s, MASSPROPS_SUFFIX) == 0;
  snprintf(base, len, "%.*s", (int)(yes ? n - s : n), name);
  return yes;
}

/* fail unless every controller is the table's (NAME-massprops: only the cascade's) and, over
 * DDS, its executable is there, before anything runs */
static int check_controllers(const cmp_opts *o)
{
  for (int i = 0; i < o->n; i++) {
    char base[CMP_NAME_MAX], exe[80], path[1024], err[512];
    int mp = massprops_variant(o->names[i], base, sizeof base);
    if (hx_ctl_check(base, err, sizeof err) != 0) {
      cli_error(CMD, "--controllers: %s", err);
      return -1;
    }
    if (mp && strcmp(base, "cascade") != 0) {
      cli_error(CMD, "--controllers: '%s': only the cascade takes the arm's mass properties "
                "(cascade-massprops)", o->names[i]);
      return -1;
    }
    snprintf(exe, sizeof exe, "hexsim-controller-%s", base);
    if (!o->inprocess && cli_proc_find(exe, path, sizeof path) != 0) {
      cli_error(CMD, "--controllers: no executable %s next to hexsim", exe);
      return -1;
    }
  }
  return 0;
}

/* the arguments of `hexsim run` for controller i (strings in buf, which outlives the process) */
static void run_args(const cmp_opts *o, int i, cli_proc *p, char buf[][PATH_MAX])
{
  char base[CMP_NAME_MAX];
  int mp = massprops_variant(o->names[i], base, sizeof base), b = 0;
  cli_proc_arg(p, p->exe);
  cli_proc_arg(p, "run");
  cli_proc_arg(p, (char *)o->scenario);
  for (int k = 0; k < o->sets.n; k++) {
    cli_proc_arg(p, "--set");
    cli_proc_arg(p, (char *)o->sets.item[k]);
  }
  cli_proc_arg(p, "--controller");
  snprintf(buf[b], PATH_MAX, "%s", base);
  cli_proc_arg(p, buf[b++]);
  if (strcmp(base, "cascade") == 0) {
    /* after the user's settings: the column says what it is whatever the scenario has */
    cli_proc_arg(p, "--set");
    cli_proc_arg(p, mp ? "cascade.use_massprops=true" : "cascade.use_massprops=false");
  }
  cli_proc_arg(p, "--out");
  snprintf(buf[b], PATH_MAX, "%s/%s", o->out, o->names[i]);
  cli_proc_arg(p, buf[b++]);
  cli_proc_arg(p, "--run-id");
  snprintf(buf[b], PATH_MAX, "%s-%s", o->run_id, o->names[i]);
  cli_proc_arg(p, buf[b++]);
  if (o->dds_config) {
    cli_proc_arg(p, "--dds-config");
    cli_proc_arg(p, (char *)o->dds_config);
  }
  if (o->domain) {
    cli_proc_arg(p, "--domain");
    cli_proc_arg(p, (char *)o->domain);
  }
  if (o->inprocess)
    cli_proc_arg(p, "--inprocess");
  cli_proc_arg(p, "--no-report");
  cli_proc_arg(p, "--quiet");
}

/* run the scenario with controller i and wait for it; its exit status (CLI_EXIT_*), the run's own
 * when it failed, CLI_EXIT_SIGNAL if interrupted */
static int run_one(const cmp_opts *o, int i, double *wall)
{
  static char buf[3][PATH_MAX];
  cli_proc p;
  memset(&p, 0, sizeof p);
  p.name = o->names[i];
  ssize_t n = readlink("/proc/self/exe", p.exe, sizeof p.exe - 1);
  if (n <= 0) {
    cli_error(CMD, "cannot find the hexsim executable (/proc/self/exe): %s", strerror(errno));
    return 1;
  }
  p.exe[n] = '\0';
  run_args(o, i, &p, buf);
  snprintf(p.log, sizeof p.log, "%s/%s.log", o->out, o->names[i]);
  unlink(p.log);
  if (!o->quiet)
    fprintf(stderr, "hexsim compare: [%d/%d] %s: hexsim run (log %s)\n", i + 1, o->n, o->names[i], p.log);
  double t0 = cli_now();
  if (cli_proc_spawn(&p) != 0) {
    cli_error(CMD, "cannot start %s: %s", p.exe, strerror(errno));
    return 1;
  }
  int signalled = 0;
  while (cli_proc_running(&p, 1) > 0) {
    cli_proc_reap(&p, 1);
    if (compare_stop_flag && !signalled) {
      cli_proc_signal_all(&p, 1, SIGTERM);   /* hexsim run stops its services itself */
      signalled = 1;
    }
    usleep(50000);
  }
  *wall = cli_now() - t0;
  if (compare_stop_flag)
    return CLI_EXIT_SIGNAL;
  if (!cli_proc_ok(&p)) {
    char how[128], tail[1024];
    cli_proc_describe(&p, how, sizeof how);
    cli_last_line(p.log, tail, sizeof tail);
    cli_error(CMD, "the run with %s failed (%s)%s%s; see %s", o->names[i], how, tail[0] ? ": " : "",
              tail, p.log);
    /* the run's own status says what went wrong (a bad input, an abort); a killed run aborted */
    return WIFEXITED(p.status) && WEXITSTATUS(p.status) != 0 ? WEXITSTATUS(p.status) : CLI_EXIT_ABORT;
  }
  if (!o->quiet)
    fprintf(stderr, "hexsim compare: [%d/%d] %s: completed in %.1f s\n", i + 1, o->n, o->names[i], *wall);
  return 0;
}

/* DIR/NAME opened for writing, its path in path; NULL after a message */
static FILE *out_open(const char *dir, const char *name, char *path, size_t len)
{
  snprintf(path, len, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f)
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
  return f;
}

/* close a file out_open gave; 0, or 1 after a message if a write failed */
static int out_close(FILE *f, const char *path)
{
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    cli_error(CMD, "error writing %s", path);
    return 1;
  }
  return 0;
}

/* the figures of controller i's run, and its error series NAME/errors.csv; 0 or 1 */
static int figures(const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg, int i,
                   cmp_result *r)
{
  char dir[PATH_MAX], path[PATH_MAX + 16], err[PATH_MAX + 256];
  snprintf(dir, sizeof dir, "%s/%s", o->out, o->names[i]);
  snprintf(path, sizeof path, "%s/errors.csv", dir);
  FILE *series = fopen(path, "w");
  if (!series) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    return 1;
  }
  int rc = hx_compare_run(sc, cfg, dir, series, &r->m, err, sizeof err);
  if (fclose(series) != 0 && rc == 0) {
    cli_error(CMD, "error writing %s", path);
    return 1;
  }
  if (rc != 0) {
    cli_error(CMD, "%s", err);
    return 1;
  }
  return 0;
}

/* ------------------------------------------------------------ the table */

/* what a column is, for the table's last column */
static const char *controller_note(const char *name)
{
  char base[CMP_NAME_MAX];
  int mp = massprops_variant(name, base, sizeof base);
  if (strcmp(base, "pid") == 0)
    return "the paper's four loops: no horizontal position loop, so the north/east references "
           "are ignored (the vehicle drifts); altitude and attitude only";
  if (strcmp(base, "cascade") == 0)
    return mp ? "cascade, use_massprops: true (the arm's mass, CG, inertia and coupling fed forward)"
              : "cascade, use_massprops: false (the arm is a disturbance for the integrators)";
  if (strcmp(base, "openloop") == 0)
    return "hover trim held, no feedback";
  if (strcmp(base, "indi") == 0)
    return "incremental nonlinear dynamic inversion: angular-acceleration feedback on rotor-speed "
           "increments, incremental position loop, flat feed-forward, the arm's mass, inertia and "
           "CG acceleration";
  if (strcmp(base, "geometric") == 0)
    return "geometric tracking on SE(3) (Lee, Leok and McClamroch), flat feed-forward, the arm's "
           "mass, inertia, CG and coupling torque";
  const hx_ctl_entry *e = hx_ctl_find(base);
  return e ? e->summary : "";
}

/* the index of the plain controller whose -massprops variant is i, or -1 */
static int plain_of(const cmp_opts *o, int i)
{
  char base[CMP_NAME_MAX];
  if (!massprops_variant(o->names[i], base, sizeof base))
    return -1;
  for (int j = 0; j < o->n; j++)
    if (strcmp(o->names[j], base) == 0)
      return j;
  return -1;
}

/* DIR/comparison.csv; 0 or 1 */
static int write_csv(const cmp_opts *o, const cmp_result *r)
{
  char path[PATH_MAX];
  FILE *f = out_open(o->out, "comparison.csv", path, sizeof path);
  if (!f)
    return 1;
  fprintf(f, "controller[-],pos_rmse[m],alt_rmse[m],att_err_max[deg],effort[s],sat_time[s],"
             "rmse_ratio[-],samples[-]\n");
  for (int i = 0; i < o->n; i++) {
    int j = plain_of(o, i);
    fprintf(f, "%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%ld\n", o->names[i], r[i].m.pos_rmse, r[i].m.alt_rmse,
            hx_rad2deg(r[i].m.att_max), r[i].m.effort, r[i].m.sat_time,
            j >= 0 ? r[i].m.pos_rmse / r[j].m.pos_rmse : NAN, r[i].m.n_state);
  }
  return out_close(f, path);
}

/* the Markdown table, to f */
static void table_md(FILE *f, const cmp_opts *o, const cmp_result *r)
{
  fprintf(f, "| controller | position RMSE (m) | altitude RMSE (m) | max attitude error (deg) | "
             "control effort (s) | saturation time (s) | what it is |\n"
             "| --- | --- | --- | --- | --- | --- | --- |\n");
  for (int i = 0; i < o->n; i++)
    fprintf(f, "| %s | %.4f | %.4f | %.2f | %.3f | %.3f | %s |\n", o->names[i], r[i].m.pos_rmse,
            r[i].m.alt_rmse, hx_rad2deg(r[i].m.att_max), r[i].m.effort, r[i].m.sat_time,
            controller_note(o->names[i]));
  int ref = -1;
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->names[i], REFERENCE_NAME) == 0)
      ref = i;
  for (int i = 0; i < o->n; i++) {
    int j = plain_of(o, i);
    if (j < 0 && ref >= 0 && strcmp(o->names[i], "pid") != 0 && strncmp(o->names[i], "cascade", 7) != 0)
      j = ref;
    if (j >= 0)
      fprintf(f, "\nPosition RMSE ratio %s / %s: **%.3f** (%.4f m / %.4f m).\n", o->names[i],
              o->names[j], r[i].m.pos_rmse / r[j].m.pos_rmse, r[i].m.pos_rmse, r[j].m.pos_rmse);
  }
}

/* what the figures are, one paragraph of plain text (for the Markdown and the HTML page), to f */
static void definitions(FILE *f, const hx_compare_cfg *cfg)
{
  fprintf(f, "Figures over the window (common/study/hx_compare.h): position RMSE = sqrt(mean "
             "|p_O − p_ref|²) over the logged states, 3-D, p_ref = (north, east, −altitude) "
             "references; max attitude error = the largest rotation angle between the attitude "
             "and the reference attitude (the roll, pitch and yaw references), so it includes the "
             "tilt a position loop needs to move; control effort = ∫ Σ_i (ω_i/ω_max)² dt of the "
             "rotor commands (ω_max = %g rad/s; %d rotors at hover speed ω_h for T s give "
             "%d (ω_h/ω_max)² T); saturation time = the time any rotor command is at ω_min = %g "
             "or ω_max (within %g rad/s).\n\n"
             "Plots of both errors against time: comparison.png and .svg in the output folder; "
             "each run in its own folder, with errors.csv (the errors row by row), and NAME.log "
             "its log.\n",
          cfg->omega_max, cfg->n_rotors, cfg->n_rotors, cfg->omega_min, cfg->sat_tol);
}

/* DIR/comparison.html: the table, the ratio and the error plot, for a browser; 0 or 1 */
static int write_html(const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg,
                      const cmp_result *r)
{
  char path[PATH_MAX];
  FILE *f = out_open(o->out, "comparison.html", path, sizeof path);
  if (!f)
    return 1;
  fprintf(f, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>hexsim compare: %s</title>\n"
             "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
             "table{border-collapse:collapse}td,th{border:1px solid #999;padding:.3em .6em}"
             "td.n{text-align:right}</style></head><body>\n<h1>Controller comparison: %s</h1>\n"
             "<p>Scenario %s, %g s to %g s (%ld logged states); each controller ran as a "
             "<code>hexsim run</code> %s.</p>\n<table>\n<tr><th>controller</th>"
             "<th>position RMSE (m)</th><th>altitude RMSE (m)</th><th>max attitude error (deg)"
             "</th><th>control effort (s)</th><th>saturation time (s)</th><th>ratio</th>"
             "<th>what it is</th></tr>\n",
          sc->name, sc->name, o->scenario, cfg->t0, cfg->t1, r[0].m.n_state,
          o->inprocess ? "in one process (<code>--inprocess</code>)" : "over Cyclone DDS");
  for (int i = 0; i < o->n; i++) {
    int j = plain_of(o, i);
    char ratio[64] = "";
    if (j >= 0)
      snprintf(ratio, sizeof ratio, "%.3f of %s", r[i].m.pos_rmse / r[j].m.pos_rmse, o->names[j]);
    fprintf(f, "<tr><td>%s</td><td class=n>%.4f</td><td class=n>%.4f</td><td class=n>%.2f</td>"
               "<td class=n>%.3f</td><td class=n>%.3f</td><td>%s</td><td>%s</td></tr>\n",
            o->names[i], r[i].m.pos_rmse, r[i].m.alt_rmse, hx_rad2deg(r[i].m.att_max),
            r[i].m.effort, r[i].m.sat_time, ratio, controller_note(o->names[i]));
  }
  fprintf(f, "</table>\n<p><img src=\"comparison.svg\" alt=\"position and attitude errors against "
             "time\" style=\"max-width:100%%\"></p>\n<p>");
  definitions(f, cfg);
  fprintf(f, "</p>\n</body></html>\n");
  return out_close(f, path);
}

/* the Markdown page's heading: title, command, scenario (extra ends its sentence), window */
static void md_heading(FILE *f, const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg,
                       long n_state, const char *extra)
{
  fprintf(f, "# Controller comparison: %s\n\n", sc->name);
  fprintf(f, "Generated by `%s`; not to be edited by hand.\n\n", o->command);
  fprintf(f, "Scenario `%s`: %s. Each controller ran the scenario as a `hexsim run` (%s); %ld "
             "steps of %g s, %g s simulated%s.\n\n", o->scenario, sc->description,
          o->inprocess ? "in one process, `--inprocess`" : "separate processes over Cyclone DDS",
          sc->steps, sc->dt, sc->duration, extra);
  fprintf(f, "Window: %g s to %g s (%s), %ld logged states.\n", cfg->t0, cfg->t1,
          o->window_given ? "--window" : "the arm's motion: first to last step at which a joint moves",
          n_state);
}

/* DIR/comparison.md; 0 or 1 */
static int write_md(const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg,
                    const cmp_result *r)
{
  char path[PATH_MAX];
  FILE *f = out_open(o->out, "comparison.md", path, sizeof path);
  if (!f)
    return 1;
  md_heading(f, o, sc, cfg, r[0].m.n_state, "");
  fputc('\n', f);
  table_md(f, o, r);
  fputc('\n', f);
  definitions(f, cfg);
  return out_close(f, path);
}

/* ------------------------------------------------------------ the plot */

/* the gnuplot script DIR/comparison.gp: |p - p_ref| and the attitude error of every run */
static int write_script(const cmp_opts *o, const hx_compare_cfg *cfg)
{
  char path[PATH_MAX];
  FILE *gp = out_open(o->out, "comparison.gp", path, sizeof path);
  if (!gp)
    return 1;
  fprintf(gp, "# Written by hexsim compare. Redraw with: gnuplot comparison.gp (in this folder)\n"
              "set datafile separator comma\nset encoding utf8\nset key top left\n"
              "set grid lc rgb '#d8d8d8'\nset xlabel 't (s)'\nset lmargin 12\n"
              "set object 1 rect from %g, graph 0 to %g, graph 1 back fc rgb '#f2f2f2' fs solid noborder\n",
          cfg->t0, cfg->t1);
  for (int e = 0; e < 2; e++) {
    if (e == 0)
      fprintf(gp, "set terminal pngcairo size 1000,700 enhanced font 'Sans,10'\nset output 'comparison.png'\n");
    else
      fprintf(gp, "set terminal svg size 1000,700 dynamic enhanced font 'Sans,10'\nset output 'comparison.svg'\n");
    fprintf(gp, "set multiplot layout 2,1\nset ylabel '|p_O - p_{ref}| (m)'\nset logscale y\n"
                "set yrange [1e-3:100]\n"
                "set title 'position error (shaded: the window of the figures)'\nplot ");
    for (int i = 0; i < o->n; i++)
      fprintf(gp, "%s'%s/errors.csv' using 1:2 every ::1 with lines lw 1.5 title '%s'", i ? ", " : "",
              o->names[i], o->names[i]);
    fprintf(gp, "\nunset logscale y\nset yrange [0:*]\nset ylabel 'attitude error (deg)'\n"
                "set title 'rotation from the reference attitude'\nplot ");
    for (int i = 0; i < o->n; i++)
      fprintf(gp, "%s'%s/errors.csv' using 1:3 every ::1 with lines lw 1.5 title '%s'", i ? ", " : "",
              o->names[i], o->names[i]);
    fprintf(gp, "\nunset multiplot\nunset output\n");
  }
  return out_close(gp, path);
}

/* ------------------------------------------------------------ main */

/* the comparison's settings from the scenario and the options; 0 or 1 */
static int compare_cfg(const cmp_opts *o, const hx_scenario *sc, hx_compare_cfg *cfg)
{
  memset(cfg, 0, sizeof *cfg);
  cfg->n_rotors = sc->plant.rotor.n;
  cfg->omega_min = sc->plant.rotor.omega_min;
  cfg->omega_max = sc->plant.rotor.omega_max;
  cfg->sat_tol = SAT_TOL;
  if (o->window_given) {
    cfg->t0 = o->window[0];
    cfg->t1 = o->window[1];
  } else if (hx_compare_motion_window(sc, &cfg->t0, &cfg->t1) != 0) {
    cli_error(CMD, "%s: the arm never moves (motion), so there is no arm-motion window; give "
              "--window T0,T1", o->scenario);
    return 1;
  }
  return 0;
}

/* run every controller and write the table; the exit status */
static int compare(const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg, cmp_result *r)
{
  memset(r, 0, sizeof(cmp_result) * CMP_MAX);
  for (int i = 0; i < o->n; i++) {
    int rc = run_one(o, i, &r[i].wall);
    if (rc != 0)
      return rc;
    if (figures(o, sc, cfg, i, &r[i]) != 0)
      return 1;
  }
  if (write_csv(o, r) != 0 || write_md(o, sc, cfg, r) != 0 || write_html(o, sc, cfg, r) != 0 ||
      write_script(o, cfg) != 0)
    return 1;
  if (cli_gnuplot(CMD, o->out, "comparison.gp") != 0)
    fprintf(stderr, "hexsim compare: the table is written without its plot\n");
  table_md(stdout, o, r);
  printf("\ntable in %s/comparison.md (and .csv), page %s/comparison.html, plot %s/comparison.png\n",
         o->out, o->out, o->out);
  return 0;
}

/* make a folder and its parents; 0, or -1 with a message */
static int make_folder(const char *dir)
{
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s", dir);
  for (char *p = path + 1; *p; p++)   /* the folder's parents */
    if (*p == '/') {
      *p = '\0';
      mkdir(path, 0755);
      *p = '/';
    }
  if (mkdir(path, 0755) != 0 && errno != EEXIST) {
    cli_error(CMD, "cannot create %s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* the options of condition c: its folder and its wind setting laid over the user's */
static int condition_opts(const cmp_opts *o, int c, cmp_opts *oc)
{
  *oc = *o;
  oc->n_cond = 1;
  oc->cond[0] = o->cond[c];
  if (o->n_cond > 1 && (size_t)snprintf(oc->out, sizeof oc->out, "%.1000s/%s", o->out,
                                        wind_conds[o->cond[c]].name) >= sizeof oc->out) {
    cli_error(CMD, "--out: path too long");
    return -1;
  }
  return cli_sets_add(&oc->sets, CMD, wind_conds[o->cond[c]].set);
}

/* DIR/comparison.md of several conditions: every condition's table and plot; 0 or 1 */
static int write_all_md(const cmp_opts *o, const hx_scenario *sc, const hx_compare_cfg *cfg,
                        const cmp_result r[][CMP_MAX])
{
  char path[PATH_MAX];
  FILE *f = out_open(o->out, "comparison.md", path, sizeof path);
  if (!f)
    return 1;
  md_heading(f, o, sc, cfg, r[0][0].m.n_state,
             "; once per wind condition (its setting laid over the scenario's)");
  for (int c = 0; c < o->n_cond; c++) {
    const cmp_wind *w = &wind_conds[o->cond[c]];
    fprintf(f, "\n## %s\n\n`--set '%s'`; files in `%s/`, plot `%s/comparison.png`.\n\n", w->title,
            w->set, w->name, w->name);
    table_md(f, o, r[c]);
  }
  fputc('\n', f);
  definitions(f, cfg);
  return out_close(f, path);
}

/* the comparison in one condition: its scenario, window and runs; the exit status */
static int compare_condition(const cmp_opts *oc, hx_compare_cfg *cfg, cmp_result *r)
{
  static hx_scenario sc;
  if (cli_load_scenario(oc->scenario, &oc->sets, &sc) != 0)
    return 1;
  if (compare_cfg(oc, &sc, cfg) != 0 || make_folder(oc->out) != 0)
    return 1;
  if (!oc->quiet)
    fprintf(stderr, "hexsim compare: %s, %s, %d controllers, window %g..%g s, output in %s\n",
            sc.name, wind_conds[oc->cond[0]].name, oc->n, cfg->t0, cfg->t1, oc->out);
  return compare(oc, &sc, cfg, r);
}

/* `hexsim compare`: see usage() */
int cli_compare_main(int argc, char **argv)
{
  static cmp_opts o, oc;
  static cmp_result r[COND_MAX][CMP_MAX];
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  static hx_scenario sc;
  hx_compare_cfg cfg;
  /* every condition's settings are checked before anything runs */
  for (int c = 0; c < o.n_cond; c++)
    if (condition_opts(&o, c, &oc) != 0 || cli_load_scenario(oc.scenario, &oc.sets, &sc) != 0)
      return 1;
  if (check_controllers(&o) != 0 || compare_cfg(&o, &sc, &cfg) != 0)
    return 1;
  if (!o.out[0])
    snprintf(o.out, sizeof o.out, "out/compare-%s", sc.name);
  if (make_folder(o.out) != 0)
    return 1;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = compare_on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  for (int c = 0; c < o.n_cond; c++) {
    condition_opts(&o, c, &oc);
    if ((rc = compare_condition(&oc, &cfg, r[c])) != 0)
      return rc;
  }
  if (o.n_cond > 1) {
    if (write_all_md(&o, &sc, &cfg, r) != 0)
      return 1;
    printf("\nevery condition's table in %s/comparison.md\n", o.out);
  }
  return 0;
}
