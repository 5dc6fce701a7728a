#define _GNU_SOURCE /* sched_getaffinity, CPU_SET */
/* cli_run: `hexsim run`, the launcher of a distributed run.
 *
 * It checks the scenario, starts the services as separate processes (all of
 * them, or the `--only` subset this host runs), follows the run through the
 * clock's RunStatus over DDS to show progress, and ends with one exit status
 * and, when the logger ran here, the per-loop figures from summary.json.
 */
#include "cli.h"
#include "cli_proc.h"
#include "hexsim.h"
#include "hx_cosim.h"
#include "hx_ctl.h"
#include "hx_records.h"
#include "hx_scenario.h"
#include "svc_args.h"
#include "svc_dds.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <libfyaml.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <wordexp.h>

#define CMD "run"
#define N_SERVICES 5
#define GRACE_AFTER_DEATH 2.5   /* s a dead service leaves the clock to abort the run itself */
#define GRACE_AFTER_STOP 1.5    /* s after a stop request before every service gets SIGTERM */
#define GRACE_KILL 3.0          /* s after a stop request before SIGKILL */
/* once the run is known aborted, every service has its reason and ends on its own at once; one
 * that does not is frozen or stuck, and the run must end within the deadline + 2 s */
#define GRACE_ABORT_TERM 0.3    /* s after the abort was seen before SIGCONT and SIGTERM */
#define GRACE_ABORT_KILL 0.8    /* s after it before SIGKILL */
#define GRACE_ABORT_KILL_LOGGER 1.8 /* s, the logger's and the clock's: time to write every row
                                     * acknowledged, and to see the others leave */

static const char *const service_names[N_SERVICES] = {"logger", "plant", "arm", "controller", "clock"};

/* the launcher's stop flag, set by SIGINT / SIGTERM */
static volatile sig_atomic_t run_stop_flag;

typedef struct {
  const char *scenario;         /* scenario file */
  cli_sets sets;                /* --set overrides */
  char out[1024];               /* output directory */
  const char *only;             /* --only list, or NULL for every service */
  const char *dds_config;       /* --dds-config, or NULL */
  const char *secure;           /* --secure DIR (a `hexsim security init` set), or NULL */
  const char *run_id_arg;       /* --run-id, as given */
  char run_id[64];              /* --run-id or a generated one */
  const char *domain;           /* --domain, as given; once an `auto` one is chosen, its number */
  int domain_auto;              /* --domain auto: a domain of its own, chosen at the launch */
  char domain_num[16];          /* the chosen domain, as the services are given it */
  const char *window;           /* --window, as given */
  const char *startup_timeout;  /* --startup-timeout, as given */
  const char *deadline;         /* --deadline, as given */
  const char *controller;       /* --controller NAME, or NULL for the scenario's */
  const char *controller_cmd;   /* --controller-cmd COMMAND, or NULL */
  wordexp_t cmd_words;          /* its words, once split (cmd_split) */
  int quiet;                    /* --quiet: no progress */
  int no_report;                /* --no-report: no plots and report.html */
  int inprocess;                /* --inprocess: one process, no DDS */
  int mcap;                     /* --mcap: also OUT/run.mcap (hexsim export) */
  int pin;                      /* --pin: plant and controller on one CPU, the others elsewhere */
  svc_args svc;                 /* the options the services take, checked as they check them */
  char instance[17];            /* this launch of the run, 16 hex digits (the clock's --instance) */
} run_opts;

/* what the launcher knows of the run */
typedef struct {
  hexsim_RunStatus last;        /* newest RunStatus seen */
  int seen;                     /* 1 once a RunStatus arrived */
  double t_start;               /* monotonic s at launch */
  double t_progress;            /* monotonic s of the last progress output */
  double t_death;               /* monotonic s when a service died unexpectedly, 0 if none */
  double t_stop;                /* monotonic s of the stop request, 0 if none */
  double t_abort;               /* monotonic s when the launcher saw the run aborted, 0 if not */
  int tty;                      /* stderr is a terminal */
} run_watch;

/* signal handler: only sets the flag */
static void run_on_signal(int sig)
{
  (void)sig;
  run_stop_flag = 1;
}

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim run SCENARIO [--out DIR] [--set KEY=VALUE]... [--only SERVICE,...]\n"
          "                  [--run-id ID] [--domain N|auto] [--dds-config FILE | --secure DIR]\n"
          "                  [--window W] [--startup-timeout S] [--deadline S] [--controller NAME]\n"
          "                  [--controller-cmd COMMAND] [--quiet]\n"
          "                  [--no-report] [--inprocess] [--mcap] [--pin]\n"
          "\n"
          "Run a scenario as a co-simulation: clock, plant, arm, controller and logger as separate\n"
          "processes exchanging samples over Cyclone DDS.\n"
          "\n"
          "  --out DIR            output directory (default out/RUN_ID): state.csv, arm.csv,\n"
          "                       command.csv, summary.json, and logs/SERVICE.log\n"
          "  --set KEY=VALUE      override a scenario key (dotted, e.g. run.duration=5); repeatable\n"
          "  --only LIST          start only these of clock,plant,arm,controller,logger (the others\n"
          "                       run elsewhere with the same --run-id, --domain and scenario)\n"
          "  --run-id ID          run id, [A-Za-z0-9_.-]{1,63} (default: scenario name, time, pid);\n"
          "                       runs with different ids share a domain without crosstalk\n"
          "  --domain N|auto      DDS domain id (default 0); auto: a domain of this run's own, the\n"
          "                       lowest of 1..100 no other hexsim run on this host holds (for\n"
          "                       runs at once: in one domain each run discovers every other's\n"
          "                       participants; not with --only); summary.json says which\n"
          "  --dds-config FILE    Cyclone DDS configuration (default: $CYCLONEDDS_URI, else the\n"
          "                       shipped loopback-only config/cyclonedds-loopback.xml)\n"
          "  --secure DIR         DDS Security on: every service (and this launcher, for RunStatus)\n"
          "                       uses its identity's configuration DIR/SERVICE.xml of a\n"
          "                       `hexsim security init DIR` set; excludes --dds-config\n"
          "  --window W           steps the clock grants ahead (default 128; 1 = strict lock-step);\n"
          "                       results are identical for every W\n"
          "  --startup-timeout S  bound of the start-up barrier, s (default 30)\n"
          "  --deadline S         abort when no participant advances for S s (default 5)\n"
          "  --controller NAME    controller to run, in process or not: a name of the controller\n"
          "                       table (below; default: the scenario's controller.name)\n"
          "  --controller-cmd C   run the command C (split into words as by the shell, without\n"
          "                       substitutions) as the controller, with the standard service\n"
          "                       arguments appended: a controller in any language\n"
          "  --quiet              no progress on stderr\n"
          "  --no-report          do not draw the plots and report.html (`hexsim report DIR` does later)\n"
          "  --inprocess          run every participant in this one process, without DDS: the same\n"
          "                       step functions in the protocol's order, byte-identical CSVs; for\n"
          "                       tuning, sweeps and batches\n"
          "  --mcap               also write OUT/run.mcap, as `hexsim export OUT --mcap` does\n"
          "  --pin                plant and controller on one CPU, the other services on the rest:\n"
          "                       faster where the controller runs at (nearly) every step on a\n"
          "                       virtual machine; for one run at a time (runs side by side would\n"
          "                       share that CPU)\n"
          "\n"
          "Progress goes to stderr (a live line on a terminal, plain lines otherwise). The exit\n"
          "status is 0 only if the run completed; 1 for bad input or a setup failure; 2 if the run\n"
          "was aborted (the reason names the participant); 3 if interrupted; 4 for a usage error\n"
          "(nothing started).\n");
  fprintf(out, "\nControllers (the controller table, docs/controllers.md):\n");
  for (int i = 0; i < hx_ctl_count(); i++)
    fprintf(out, "  %-20s %s\n", hx_ctl_at(i)->name, hx_ctl_at(i)->summary);
}

/* a default run id: scenario name, UTC time and pid (valid as a DDS partition suffix) */
static void default_run_id(char *id, size_t len, const char *scenario_name)
{
  char stamp[32];
  time_t now = time(NULL);
  struct tm tm;
  gmtime_r(&now, &tm);
  strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", &tm);
  snprintf(id, len, "%.24s-%s-%d", scenario_name, stamp, (int)getpid());
  for (char *c = id; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
          *c == '_' || *c == '.' || *c == '-'))
      *c = '_';
}

/* 1 if name is one of the services */
static int is_service(const char *name, size_t len)
{
  for (int i = 0; i < N_SERVICES; i++)
    if (strlen(service_names[i]) == len && strncmp(service_names[i], name, len) == 0)
      return 1;
  return 0;
}

/* check the --only list; 0, or -1 with a message */
static int check_only(const char *list)
{
  const char *p = list;
  while (*p) {
    size_t n = strcspn(p, ",");
    if (n == 0 || !is_service(p, n)) {
      cli_error(CMD, "--only: '%.*s' is not one of clock,plant,arm,controller,logger", (int)n, p);
      return -1;
    }
    p += n;
    if (*p == ',')
      p++;
  }
  return 0;
}

/* 1 if this host runs the named service */
static int runs_here(const run_opts *o, const char *name)
{
  return hx_records_runs(o->only, name);
}

/* check --secure: DIR/SERVICE.xml readable for the launcher and every service started here (the
 * services check again, naming the file); 0, or -1 with a message */
static int check_secure(const run_opts *o)
{
  char file[1200];
  if (!o->secure)
    return 0;
  for (int i = -1; i < N_SERVICES; i++) {
    const char *name = i < 0 ? "launcher" : service_names[i];
    if (i >= 0 && !runs_here(o, name))
      continue;
    snprintf(file, sizeof file, "%s/%s.xml", o->secure, name);
    if (access(file, R_OK) != 0) {
      cli_error(CMD, "--secure %s: %s: %s (make the set with `hexsim security init %s`)", o->secure,
                file, strerror(errno), o->secure);
      return -1;
    }
  }
  return 0;
}

/* check the options handed on to the services as the services check them (the clock takes them
 * all), before anything starts: a bad value is a usage error here rather than five services'
 * start-up failures; 0, or -1 with a message */
static int check_service_options(run_opts *o)
{
  char *argv[16];
  int argc = 0;
  argv[argc++] = "hexsim run";
  argv[argc++] = "--scenario";
  argv[argc++] = (char *)o->scenario;
  const char *pairs[][2] = {{"--run-id", o->run_id_arg}, {"--domain", o->domain_auto ? NULL : o->domain},
                            {"--window", o->window}, {"--startup-timeout", o->startup_timeout},
                            {"--deadline", o->deadline}};
  for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++)
    if (pairs[i][1]) {
      argv[argc++] = (char *)pairs[i][0];
      argv[argc++] = (char *)pairs[i][1];
    }
  argv[argc] = NULL;
  optind = 0;   /* getopt starts over on this argv */
  int rc = svc_args_parse(&o->svc, argc, argv, SVC_OPT_SCENARIO | SVC_OPT_CLOCK, "");
  optind = 1;
  return rc == 0 ? 0 : -1;
}

/* parse the command line; 0, 1 for --help, -1 on a usage error */
static int parse_args(int argc, char **argv, run_opts *o)
{
  enum { O_OUT = 256, O_SET, O_ONLY, O_RUNID, O_DOMAIN, O_DDS, O_SECURE, O_WINDOW, O_STARTUP, O_DEADLINE,
         O_CONTROLLER, O_CONTROLLER_CMD, O_QUIET, O_NO_REPORT, O_INPROCESS, O_MCAP, O_PIN };
  static const struct option longopts[] = {
    {"out", required_argument, NULL, O_OUT},         {"set", required_argument, NULL, O_SET},
    {"only", required_argument, NULL, O_ONLY},       {"run-id", required_argument, NULL, O_RUNID},
    {"domain", required_argument, NULL, O_DOMAIN},   {"dds-config", required_argument, NULL, O_DDS},
    {"secure", required_argument, NULL, O_SECURE},
    {"window", required_argument, NULL, O_WINDOW},   {"startup-timeout", required_argument, NULL, O_STARTUP},
    {"deadline", required_argument, NULL, O_DEADLINE}, {"controller", required_argument, NULL, O_CONTROLLER},
    {"controller-cmd", required_argument, NULL, O_CONTROLLER_CMD},
    {"quiet", no_argument, NULL, O_QUIET},           {"no-report", no_argument, NULL, O_NO_REPORT},
    {"inprocess", no_argument, NULL, O_INPROCESS},   {"help", no_argument, NULL, 'h'},
    {"mcap", no_argument, NULL, O_MCAP},
    {"pin", no_argument, NULL, O_PIN},
    {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  optind = 1;
  int ch;
  while ((ch = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
    switch (ch) {
    case O_OUT: snprintf(o->out, sizeof o->out, "%s", optarg); break;
    case O_SET:
      if (cli_sets_add(&o->sets, CMD, optarg) < 0)
        return -1;
      break;
    case O_ONLY:
      if (check_only(optarg) < 0)
        return -1;
      o->only = optarg;
      break;
    case O_RUNID: o->run_id_arg = optarg; break;
    case O_DOMAIN:
      o->domain = optarg;
      o->domain_auto = strcmp(optarg, "auto") == 0;
      break;
    case O_DDS: o->dds_config = optarg; break;
    case O_SECURE: o->secure = optarg; break;
    case O_WINDOW: o->window = optarg; break;
    case O_STARTUP: o->startup_timeout = optarg; break;
    case O_DEADLINE: o->deadline = optarg; break;
    case O_CONTROLLER: o->controller = optarg; break;
    case O_CONTROLLER_CMD: o->controller_cmd = optarg; break;
    case O_QUIET: o->quiet = 1; break;
    case O_NO_REPORT: o->no_report = 1; break;
    case O_INPROCESS: o->inprocess = 1; break;
    case O_MCAP: o->mcap = 1; break;
    case O_PIN: o->pin = 1; break;
    case 'h': return 1;
    default: return -1;
    }
  }
  if (optind != argc - 1) {
    cli_error(CMD, "expected one SCENARIO file");
    return -1;
  }
  o->scenario = argv[optind];
  if (o->controller && o->controller_cmd) {
    cli_error(CMD, "--controller and --controller-cmd exclude each other");
    return -1;
  }
  if (o->inprocess && (o->only || o->dds_config || o->secure || o->domain || o->window ||
                       o->controller_cmd || o->pin)) {
    cli_error(CMD, "--inprocess takes none of --only, --dds-config, --secure, --domain, --window, "
              "--controller-cmd, --pin");
    return -1;
  }
  if (o->domain_auto && o->only) {
    cli_error(CMD, "--domain auto needs every service started here: with --only the services "
              "on the other hosts must be given the same domain id (name one)");
    return -1;
  }
  if (o->only && !o->run_id_arg) {
    cli_error(CMD, "--only needs --run-id: the services on every host of the run must name the "
              "same run (the default id differs from host to host)");
    return -1;
  }
  if (o->secure && o->dds_config) {
    cli_error(CMD, "--secure and --dds-config exclude each other (--secure DIR uses DIR/SERVICE.xml)");
    return -1;
  }
  return check_service_options(o);
}

/* check the files the options name (the DDS configuration, the security set); 0, or -1 with a
 * message */
static int check_files(const run_opts *o)
{
  if (o->dds_config && access(o->dds_config, R_OK) != 0) {
    cli_error(CMD, "--dds-config %s: %s", o->dds_config, strerror(errno));
    return -1;
  }
  return check_secure(o);
}


/* the arguments every service takes: run id, domain, configuration or security set, quiet */
static void common_args(cli_proc *p, run_opts *o)
{
  cli_proc_arg(p, "--run-id");
  cli_proc_arg(p, o->run_id);
  if (o->domain) {
    cli_proc_arg(p, "--domain");
    cli_proc_arg(p, (char *)o->domain);
  }
  if (o->dds_config) {
    cli_proc_arg(p, "--dds-config");
    cli_proc_arg(p, (char *)o->dds_config);
  }
  if (o->secure) {
    cli_proc_arg(p, "--secure");
    cli_proc_arg(p, (char *)o->secure);
  }
  if (o->startup_timeout) {
    cli_proc_arg(p, "--startup-timeout");
    cli_proc_arg(p, (char *)o->startup_timeout);
  }
  cli_proc_arg(p, "--quiet");
}

/* the clock's own arguments: scenario, settings, window, deadline */
static void clock_args(cli_proc *p, run_opts *o)
{
  cli_proc_arg(p, "--scenario");
  cli_proc_arg(p, (char *)o->scenario);
  for (int i = 0; i < o->sets.n; i++) {
    cli_proc_arg(p, "--set");
    cli_proc_arg(p, (char *)o->sets.item[i]);
  }
  if (o->window) {
    cli_proc_arg(p, "--window");
    cli_proc_arg(p, (char *)o->window);
  }
  if (o->deadline) {
    cli_proc_arg(p, "--deadline");
    cli_proc_arg(p, (char *)o->deadline);
  }
  cli_proc_arg(p, "--instance");
  cli_proc_arg(p, o->instance);
}

/* find a command word without a slash on PATH, like the shell; 0, or -1 */
static int cmd_resolve(const char *word, char *path, size_t len)
{
  const char *d = getenv("PATH");
  if (strchr(word, '/') || !d) {
    snprintf(path, len, "%s", word);
    return 0;
  }
  while (*d) {
    size_t n = strcspn(d, ":");
    snprintf(path, len, "%.*s/%s", (int)n, d, word);
    if (access(path, X_OK) == 0)
      return 0;
    d += d[n] ? n + 1 : n;
  }
  return -1;
}

/* --controller-cmd: split it (no command substitution), take its words as exe and first
 * arguments; 0, or -1 with a message */
static int cmd_split(run_opts *o, cli_proc *p)
{
  int rc = wordexp(o->controller_cmd, &o->cmd_words, WRDE_NOCMD);
  if (rc == WRDE_NOSPACE || (rc == 0 && o->cmd_words.we_wordc == 0))
    wordfree(&o->cmd_words);
  if (rc != 0 || o->cmd_words.we_wordc == 0) {
    memset(&o->cmd_words, 0, sizeof o->cmd_words);
    cli_error(CMD, "--controller-cmd '%s': not a command (no words, or a substitution)",
              o->controller_cmd);
    return -1;
  }
  if (cmd_resolve(o->cmd_words.we_wordv[0], p->exe, sizeof p->exe) != 0) {
    cli_error(CMD, "--controller-cmd: %s not found on PATH", o->cmd_words.we_wordv[0]);
    return -1;
  }
  for (size_t i = 0; i < o->cmd_words.we_wordc; i++)
    cli_proc_arg(p, o->cmd_words.we_wordv[i]);
  return 0;
}

/* the executable of service `name` (controller: hexsim-controller-CONTROLLER) next to hexsim,
 * as p->exe and argv[0]; 0, or -1 with a message */
static int service_exe(const char *name, const char *controller, cli_proc *p)
{
  char exe_name[128];
  int is_ctl = strcmp(name, "controller") == 0;
  if (is_ctl)
    snprintf(exe_name, sizeof exe_name, "hexsim-controller-%s", controller);
  else
    snprintf(exe_name, sizeof exe_name, "hexsim-%s", name);
  if (cli_proc_find(exe_name, p->exe, sizeof p->exe) != 0) {
    cli_error(CMD, "no executable %s next to hexsim (is '%s' a known %s?)", exe_name,
              is_ctl ? controller : name, name);
    return -1;
  }
  cli_proc_arg(p, p->exe);
  return 0;
}

/* fill the process table with the services this host runs; returns their count or -1 */
static int plan_services(run_opts *o, const hx_scenario *sc, cli_proc *procs)
{
  static char logs[1100];
  const char *controller = sc->controller;
  int n = 0;
  snprintf(logs, sizeof logs, "%s/logs", o->out);
  if (cli_mkdirs(logs) != 0) {
    cli_error(CMD, "cannot create %s: %s", logs, strerror(errno));
    return -1;
  }
  for (int i = 0; i < N_SERVICES; i++) {
    const char *name = service_names[i];
    if (!runs_here(o, name))
      continue;
    cli_proc *p = &procs[n];
    memset(p, 0, sizeof *p);
    p->name = name;
    if (strcmp(name, "controller") == 0 && o->controller_cmd ? cmd_split(o, p) != 0
                                                               : service_exe(name, controller, p) != 0)
      return -1;
    snprintf(p->log, sizeof p->log, "%s/%s.log", logs, name);
    unlink(p->log);
    common_args(p, o);
    if (strcmp(name, "clock") == 0)
      clock_args(p, o);
    if (strcmp(name, "logger") == 0) {
      cli_proc_arg(p, "--out");
      cli_proc_arg(p, o->out);
    }
    n++;
  }
  return n;
}

/* --pin: the plant and the controller, the two ends of every control update's exchange, on the
 * last CPU this launcher may use, and every other service on the rest, so that each exchange
 * wakes a process on the CPU it runs on (on a virtual machine, waking another CPU from its idle
 * halt is dear: docs/decisions.md, "Lock-step cost"); with one CPU, nothing to place. A line of
 * progress says where they went */
static void pin_services(const run_opts *o, cli_proc *procs, int n)
{
  cpu_set_t all, one, rest;
  int last = -1, count = 0;
  if (!o->pin)
    return;
  if (sched_getaffinity(0, sizeof all, &all) != 0) {
    cli_error(CMD, "--pin: cannot read this process's CPUs (%s): the services run unpinned",
              strerror(errno));
    return;
  }
  for (int c = 0; c < CPU_SETSIZE; c++)
    if (CPU_ISSET(c, &all)) {
      last = c;
      count++;
    }
  if (count < 2) {
    fprintf(stderr, "hexsim run: --pin: one CPU only, nothing to place\n");
    return;
  }
  CPU_ZERO(&one);
  CPU_SET(last, &one);
  rest = all;
  CPU_CLR(last, &rest);
  for (int i = 0; i < n; i++) {
    int critical = strcmp(procs[i].name, "plant") == 0 || strcmp(procs[i].name, "controller") == 0;
    procs[i].pinned = 1;
    procs[i].cpus = critical ? one : rest;
  }
  if (!o->quiet)
    fprintf(stderr, "hexsim run: --pin: plant and controller on CPU %d, the others on the other %d\n",
            last, count - 1);
}

/* the DDS side of the launcher: a reader of RunStatus in the run's partition */
static dds_entity_t status_reader(const svc_args *a, dds_entity_t pp)
{
  dds_entity_t topic = svc_topic(a, pp, &hexsim_RunStatus_desc, "hexsim_RunStatus", SVC_QOS_STATE);
  return svc_reader(a, pp, topic, SVC_QOS_STATE, NULL);
}

/* with the clock elsewhere: the launch's instance from the first RunParams of the run id, and
 * then the RunStatus reader of that launch (*rd, once known) */
static void find_launch(svc_args *a, dds_entity_t pp, dds_entity_t rd_params, dds_entity_t *rd)
{
  void *ptr[1] = {NULL};
  dds_sample_info_t info;
  while (*rd == 0 && dds_take(rd_params, ptr, &info, 1, 1) > 0) {
    const hexsim_RunParams *rp = ptr[0];
    if (info.valid_data && strcmp(rp->run_id, a->run_id) == 0 && rp->instance != 0) {
      a->instance = rp->instance;
      *rd = status_reader(a, pp);
    }
    dds_return_loan(rd_params, ptr, 1);
  }
}

/* take any new RunStatus into the watch */
static void poll_status(dds_entity_t rd, run_watch *w, const char *run_id)
{
  hexsim_RunStatus buf[4];
  dds_sample_info_t info[4];
  int n;
  while ((n = svc_take(rd, buf, sizeof buf[0], 4, info)) > 0)
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && strcmp(buf[i].run_id, run_id) == 0) {
        w->last = buf[i];
        w->seen = 1;
      }
}

/* show progress: a live line on a terminal, a plain line every few seconds otherwise */
static void show_progress(run_watch *w, const hx_scenario *sc, int quiet)
{
  double now = cli_now();
  double every = w->tty ? 0.25 : 2.0;
  if (quiet || !w->seen || w->last.state != hexsim_RUN_RUNNING || w->last.step <= 0 ||
      now - w->t_progress < every)
    return;
  w->t_progress = now;
  double done = (double)w->last.step, total = (double)sc->steps;
  double rate = w->last.wall_time > 0 ? done / w->last.wall_time : 0;
  double eta = rate > 0 ? (total - done) / rate : 0;
  char line[256];
  snprintf(line, sizeof line, "t = %.2f / %.2f s  (%3.0f %%)  %.0f steps/s  ETA %.1f s",
           w->last.sim_time, sc->duration, total > 0 ? 100.0 * done / total : 0.0, rate, eta);
  if (w->tty)
    fprintf(stderr, "\r\033[K%s", line);
  else
    fprintf(stderr, "hexsim run: %s\n", line);
}

/* react to deaths and stop requests: escalate from the clock to everyone, bounded in time */
static void supervise(cli_proc *procs, int n, run_watch *w)
{
  double now = cli_now();
  if (run_stop_flag && w->t_stop == 0) {
    w->t_stop = now;
    cli_proc *clock = NULL;
    for (int i = 0; i < n; i++)
      if (strcmp(procs[i].name, "clock") == 0 && procs[i].running)
        clock = &procs[i];
    /* the clock aborts the run, so every service hears why and the logger closes its files */
    if (clock)
      kill(clock->pid, SIGTERM);
    else
      cli_proc_signal_all(procs, n, SIGTERM);
  }
  for (int i = 0; i < n && w->t_death == 0; i++)
    if (!procs[i].running && !cli_proc_ok(&procs[i]))
      w->t_death = procs[i].t_exit;
  if (w->t_abort == 0 && w->seen && w->last.state == hexsim_RUN_ABORTED)
    w->t_abort = now;
  double since_stop = w->t_stop > 0 ? now - w->t_stop : 0;
  double since_death = w->t_death > 0 ? now - w->t_death : 0;
  double since_abort = w->t_abort > 0 ? now - w->t_abort : 0;
  static int termed, killed, others_killed;
  if (!termed && (since_stop > GRACE_AFTER_STOP || since_death > GRACE_AFTER_DEATH ||
                  since_abort > GRACE_ABORT_TERM)) {
    termed = 1;
    cli_proc_signal_all(procs, n, SIGTERM);
  }
  /* after an abort, what is frozen or stuck is killed; the logger and the clock last, which still
   * write the files and see the others leave */
  if (!others_killed && since_abort > GRACE_ABORT_KILL) {
    others_killed = 1;
    for (int i = 0; i < n; i++)
      if (strcmp(procs[i].name, "logger") != 0 && strcmp(procs[i].name, "clock") != 0)
        cli_proc_signal_all(&procs[i], 1, SIGKILL);
  }
  if (!killed && (since_stop > GRACE_KILL || since_death > GRACE_AFTER_DEATH + GRACE_KILL ||
                  since_abort > GRACE_ABORT_KILL_LOGGER)) {
    killed = 1;
    cli_proc_signal_all(procs, n, SIGKILL);
  }
}

/* a scalar of summary.json by path, or NULL */
static const char *summary_value(struct fy_document *doc, const char *path, char *buf, size_t len)
{
  struct fy_node *node = fy_node_by_path(fy_document_root(doc), path, (size_t)-1, FYNWF_DONT_FOLLOW);
  size_t n;
  const char *s = node ? fy_node_get_scalar(node, &n) : NULL;
  if (!s || (n == 4 && strncmp(s, "null", 4) == 0))
    return NULL;
  snprintf(buf, len, "%.*s", (int)n, s);
  return buf;
}

/* one line with the samples each service rejected, if any did (summary.json's "rejected") */
static void print_rejected(struct fy_document *doc)
{
  static const char *const svcs[] = {"plant", "arm", "controller", "logger", "clock"};
  char line[256] = "", path[64], buf[32];
  for (int i = 0; i < 5; i++) {
    snprintf(path, sizeof path, "/rejected/%s/total", svcs[i]);
    const char *v = summary_value(doc, path, buf, sizeof buf);
    if (v && strtoull(v, NULL, 10) > 0)
      snprintf(line + strlen(line), sizeof line - strlen(line), "%s%s %s", line[0] ? ", " : "",
               svcs[i], v);
  }
  if (line[0])
    printf("samples rejected: %s (by reason in summary.json, in full in logs/SERVICE.log)\n", line);
}

/* print the per-loop figures as report.html shows them, and the rejected samples */
static void print_metrics(const char *out)
{
  char path[1100];
  snprintf(path, sizeof path, "%s/summary.json", out);
  struct fy_document *doc = fy_document_build_from_file(NULL, path);
  if (!doc)
    return;
  cli_report_table(out, stdout);
  print_rejected(doc);
  fy_document_destroy(doc);
}

/* print how each service ended, and the tail of the log of those that failed */
static void report_services(const cli_proc *procs, int n)
{
  for (int i = 0; i < n; i++) {
    if (cli_proc_ok(&procs[i]))
      continue;
    char how[64], tail[512];
    cli_proc_describe(&procs[i], how, sizeof how);
    cli_last_line(procs[i].log, tail, sizeof tail);
    fprintf(stderr, "hexsim run: %s (pid %d): %s; log: %s\n", procs[i].name, (int)procs[i].pid, how,
            procs[i].log);
    if (tail[0])
      fprintf(stderr, "hexsim run:   %s\n", tail);
  }
}

/* the logger's summary.json missing after a run that was not completed: say so here, where it
 * is seen (the logger's own message may be in a log on the same full disk) */
static void report_no_summary(const run_opts *o)
{
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.json", o->out);
  if (runs_here(o, "logger") && access(path, F_OK) != 0)
    fprintf(stderr, "hexsim run: no %s: the logger could not write it\n", path);
}

/* the outcome line and exit status */
static int conclude(const run_opts *o, const cli_proc *procs, int n, const run_watch *w)
{
  int all_ok = 1, setup_failed = 0, n_own = 0;
  const cli_proc *clock = NULL;
  for (int i = 0; i < n; i++) {
    all_ok &= cli_proc_ok(&procs[i]);
    n_own += !(o->controller_cmd && strcmp(procs[i].name, "controller") == 0);
    setup_failed |= !procs[i].running && WIFEXITED(procs[i].status) && WEXITSTATUS(procs[i].status) == 1;
    if (strcmp(procs[i].name, "clock") == 0)
      clock = &procs[i];
  }
  int seen_completed = w->seen && w->last.state == hexsim_RUN_COMPLETED;
  /* the clock's last RunStatus can be gone before this launcher's reader has seen it (with the
   * clock elsewhere: a short run, a slow secure handshake); a service exits 0 only once it has
   * seen the run completed and done its part (the clock: once every participant acknowledged the
   * last step), so every local one having done so is the same answer; a --controller-cmd
   * program's exit status promises nothing, so it needs a service of the project beside it */
  int completed_by_exits = n_own > 0 && all_ok && !run_stop_flag &&
                           !(w->seen && w->last.state == hexsim_RUN_ABORTED);
  int completed = all_ok && (seen_completed || completed_by_exits);
  double wall = cli_now() - w->t_start;
  if (completed && !seen_completed) {
    printf("run %s completed (every service here finished it%s) in %.1f s; output in %s\n",
           o->run_id, clock ? "" : "; the clock runs elsewhere", wall, o->out);
  } else if (completed) {
    printf("run %s completed: %lld steps, %.3f s simulated in %.2f s (%.0f steps/s); output in %s\n",
           o->run_id, (long long)w->last.step, w->last.sim_time, w->last.wall_time,
           w->last.wall_time > 0 ? (double)w->last.step / w->last.wall_time : 0.0, o->out);
  }
  if (completed) {
    if (runs_here(o, "logger")) {
      print_metrics(o->out);
      fflush(stdout);
      /* the report is a view of the files; a failure to draw it is said but does not fail the run */
      if (!o->no_report)
        cli_report_write(o->out, o->quiet);
    }
    return CLI_EXIT_OK;
  }
  report_services(procs, n);
  report_no_summary(o);
  if (w->seen && w->last.state == hexsim_RUN_ABORTED)
    fprintf(stderr, "hexsim run: run %s aborted at step %lld%s%s: %s\n", o->run_id,
            (long long)w->last.step, w->last.culprit[0] ? ", culprit: " : "", w->last.culprit,
            w->last.reason);
  else
    fprintf(stderr, "hexsim run: run %s did not complete (%.1f s)%s\n", o->run_id, wall,
            clock ? "" : "; the clock runs elsewhere");
  if (run_stop_flag)
    return CLI_EXIT_SIGNAL;
  /* 1 only when a service failed to set up (its exit status 1) and the run was not aborted;
     a service that aborted (2), was interrupted (3) or was killed makes the run aborted (2) */
  if (w->seen && w->last.state == hexsim_RUN_ABORTED)
    return CLI_EXIT_ABORT;
  return setup_failed ? CLI_EXIT_INPUT : CLI_EXIT_ABORT;
}

/* The measured capacity of one domain on one host (docs/decisions.md, "Start-up under load and
 * the capacity of a domain"): runs at once, each CLI_RUN_PARTICIPANTS participants (five services
 * and this launcher). Beyond it, discovery and the 2 s participant leases starve the CPU and
 * every run fails at start-up, so a launch that finds the domain full is refused */
#define CLI_DOMAIN_RUNS 8
#define CLI_RUN_PARTICIPANTS 6
#define CLI_CENSUS_WAIT 0.2     /* s, how long the launcher listens for the domain's participants */
#define CLI_CENSUS_QUIET 0.2    /* s, ... and more, until none came for this long */
#define CLI_CENSUS_LONGEST 1.0  /* s, ... but no longer than this */
#define CLI_CENSUS_MAX 256      /* participants counted at most */
/* the domains --domain auto chooses from: above the default 0, and at most 100, so that no port
 * of any participant index (7400 + 250 D + 10 + 2 i, i <= 99) falls in Linux's ephemeral range
 * (32768 and up), where another socket may hold it */
#define CLI_AUTO_FIRST 1
#define CLI_AUTO_LAST 100

/* the DDS participants alive on the launcher's domain, itself included: those heard within
 * CLI_CENSUS_WAIT, and longer while more still come (each answers a new participant's
 * announcement at once; under load the answers take longer), at most CLI_CENSUS_LONGEST */
static int domain_census(dds_entity_t pp)
{
  dds_entity_t rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  double t0 = cli_now(), t_grew = t0;
  int most = 0;
  if (rd < 0)
    return -1;
  while (cli_now() - t0 < CLI_CENSUS_LONGEST &&
         (cli_now() - t0 < CLI_CENSUS_WAIT || cli_now() - t_grew < CLI_CENSUS_QUIET)) {
    void *ptr[CLI_CENSUS_MAX] = {NULL};
    dds_sample_info_t info[CLI_CENSUS_MAX];
    int n = dds_read_mask(rd, ptr, info, CLI_CENSUS_MAX, CLI_CENSUS_MAX,
                          DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
    if (n > 0) {
      if (n > most) {
        most = n;
        t_grew = cli_now();
      }
      dds_return_loan(rd, ptr, n);
    }
    usleep(20000);
  }
  dds_delete(rd);
  return most;
}

/* slot K of domain D on this host (/tmp/hexsim-domain-D.slot-K), locked (exclusive, without
 * waiting); the fd, or -1 when another process holds it (or it cannot be opened) */
static int lock_domain_slot(int domain, int k)
{
  char path[96];
  snprintf(path, sizeof path, "%s/hexsim-domain-%d.slot-%d", P_tmpdir, domain, k);
  mode_t old = umask(0);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  umask(old);
  if (fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    fd = -1;
  }
  return fd;
}

/* a slot of this host's share of the domain: an exclusive lock on one of CLI_DOMAIN_RUNS files
 * (/tmp/hexsim-domain-D.slot-K), held until this process exits (the kernel drops it, also on a
 * crash). Launches that start at the same moment do not see each other on DDS yet, so they
 * count by the slots; the fd, or -1 after a message when every slot is taken */
static int take_domain_slot(int domain)
{
  for (int k = 0; k < CLI_DOMAIN_RUNS; k++) {
    int fd = lock_domain_slot(domain, k);
    if (fd >= 0)
      return fd;
  }
  cli_error(CMD, "DDS domain %d is full on this host: %d runs are already running on it, the most "
            "that fit one domain on one host (docs/decisions.md): use another --domain (--domain "
            "auto finds one of its own), or start this run when one has ended", domain, CLI_DOMAIN_RUNS);
  return -1;
}

/* 1 if slot k of domain d is free: locked and let go at once, so that a launch onto d by hand
 * never finds every slot held for the moment of the test */
static int domain_slot_free(int d, int k)
{
  int fd = lock_domain_slot(d, k);
  if (fd < 0)
    return 0;
  close(fd);
  return 1;
}

/* --domain auto: the lowest domain of CLI_AUTO_FIRST..CLI_AUTO_LAST whose every slot is free
 * (no other hexsim run on this host holds it), into *domain, holding its first slot as
 * take_domain_slot does; the fd, or -1 after a message. Two launches at once cannot both get
 * one: the first slot is held before the others are looked at, and a launch that finds it held
 * moves on (a launch onto the domain by hand takes another slot, which the next auto launch
 * then sees) */
static int take_free_domain(int *domain)
{
  for (int d = CLI_AUTO_FIRST; d <= CLI_AUTO_LAST; d++) {
    int fd = lock_domain_slot(d, 0), k = 1;
    if (fd < 0)
      continue;
    while (k < CLI_DOMAIN_RUNS && domain_slot_free(d, k))
      k++;
    if (k == CLI_DOMAIN_RUNS) {
      *domain = d;
      return fd;
    }
    close(fd);
  }
  cli_error(CMD, "--domain auto: every domain of %d..%d is held by a hexsim run on this host: name "
            "one with --domain N (8 runs fit one domain), or start this run when one has ended",
            CLI_AUTO_FIRST, CLI_AUTO_LAST);
  return -1;
}

/* refuse a launch onto a domain that already holds its capacity of runs; 0 or -1 after a message */
static int check_domain_room(dds_entity_t pp, int domain)
{
  int n = domain_census(pp), limit = CLI_DOMAIN_RUNS * CLI_RUN_PARTICIPANTS;
  if (n < 0 || n - 1 + CLI_RUN_PARTICIPANTS <= limit)
    return 0;
  cli_error(CMD, "DDS domain %d is full: it already holds %d participants (about %d runs of %d "
            "participants); "
            "at most %d runs at once fit one domain on one host (docs/decisions.md): use another "
            "--domain (--domain auto finds one of its own), or start this run when others have ended", domain, n - 1,
            (n - 1) / CLI_RUN_PARTICIPANTS, CLI_RUN_PARTICIPANTS, CLI_DOMAIN_RUNS);
  return -1;
}

/* summary.json's provenance (the controller that ran, the settings, the hosts), and run.mcap */
static void run_provenance(const run_opts *o, const hx_scenario *sc)
{
  const char *controller = o->controller_cmd ? o->controller_cmd
                                             : (o->controller ? o->controller : sc->controller);
  cli_prov_summary(CMD, o->out, controller, &o->sets, o->inprocess, o->only, o->svc.domain);
  /* like the report, a view of the files: a failure is said but does not fail the run */
  if (o->mcap)
    cli_export_mcap(o->out, NULL, 1);
}

/* launch, watch until every local service has ended, conclude */
static int launch(run_opts *o, const hx_scenario *sc)
{
  cli_proc procs[CLI_PROC_MAX];
  /* the slot is held (never closed) until this process exits; an auto domain is chosen before
   * the services' command lines are made */
  int slot = o->domain_auto ? take_free_domain(&o->svc.domain) : take_domain_slot(o->svc.domain);
  if (slot < 0)
    return CLI_EXIT_INPUT;
  if (o->domain_auto) {
    snprintf(o->domain_num, sizeof o->domain_num, "%d", o->svc.domain);
    o->domain = o->domain_num;
  }
  int n = plan_services(o, sc, procs);
  if (n < 0)
    return CLI_EXIT_INPUT;
  pin_services(o, procs, n);
  svc_args a;
  memset(&a, 0, sizeof a);
  a.prog = "hexsim run";
  snprintf(a.run_id, sizeof a.run_id, "%s", o->run_id);
  a.domain = o->svc.domain;
  a.dds_config = o->dds_config;
  a.secure = o->secure;
  /* the launch's instance: drawn here and handed to the clock, or, with the clock elsewhere, read
   * from its RunParams (the RunStatus reader follows once it is known) */
  dds_entity_t pp = svc_participant(&a, "launcher"), rd = 0, rd_params = 0;
  if (check_domain_room(pp, a.domain) < 0) {
    svc_participant_delete(pp);
    return CLI_EXIT_INPUT;
  }
  if (runs_here(o, "clock")) {
    a.instance = o->svc.instance;
    rd = status_reader(&a, pp);
  } else {
    rd_params = svc_reader_of(&a, pp, &hexsim_RunParams_desc, "hexsim_RunParams", SVC_QOS_STATE,
                              NULL, NULL);
  }
  run_watch w;
  memset(&w, 0, sizeof w);
  w.t_start = cli_now();
  w.t_progress = w.t_start;   /* the first progress line comes one period in, not at once */
  w.tty = isatty(STDERR_FILENO);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = run_on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if (!o->quiet)
    fprintf(stderr, "hexsim run: %s, run id %s, %ld steps of %g s; starting %d service%s on "
            "domain %d\n", sc->name, o->run_id, sc->steps, sc->dt, n, n == 1 ? "" : "s",
            o->svc.domain);
  for (int i = 0; i < n; i++)
    if (cli_proc_spawn(&procs[i]) != 0) {
      cli_error(CMD, "cannot start %s: %s", procs[i].exe, strerror(errno));
      run_stop_flag = 1;
      break;
    }
  while (cli_proc_running(procs, n) > 0) {
    cli_proc_reap(procs, n);
    if (rd == 0)
      find_launch(&a, pp, rd_params, &rd);
    if (rd != 0)
      poll_status(rd, &w, o->run_id);
    show_progress(&w, sc, o->quiet);
    supervise(procs, n, &w);
    usleep(20000);
  }
  cli_proc_end_groups(procs, n);
  if (rd != 0)
    poll_status(rd, &w, o->run_id);
  if (w.tty && !o->quiet && w.t_progress > w.t_start)
    fprintf(stderr, "\r\033[K");
  svc_participant_delete(pp);
  if (runs_here(o, "logger"))
    run_provenance(o, sc);
  return conclude(o, procs, n, &w);
}

/* the run in this process (hx_cosim): the outcome line, the table and the report as for a distributed run */
static int run_inprocess(const run_opts *o, const hx_scenario *sc)
{
  if (!o->quiet)
    fprintf(stderr, "hexsim run: %s, run id %s, %ld steps of %g s, in process\n", sc->name, o->run_id,
            sc->steps, sc->dt);
  hx_cosim_result res;
  int rc = hx_cosim_run(sc, o->run_id, o->out, &res);
  if (res.started)
    run_provenance(o, sc);
  if (rc < 0) {
    if (!res.started) {
      cli_error(CMD, "%s", res.reason);
      return 1;
    }
    fprintf(stderr, "hexsim run: run %s aborted at step %lld: %s\n", o->run_id, (long long)res.steps,
            res.reason);
    return CLI_EXIT_ABORT;
  }
  printf("run %s completed: %lld steps, %.3f s simulated in %.2f s (%.0f steps/s), in process; "
         "output in %s\n", o->run_id, (long long)res.steps, (double)res.steps * sc->dt, res.wall_time,
         res.wall_time > 0 ? (double)res.steps / res.wall_time : 0.0, o->out);
  print_metrics(o->out);
  fflush(stdout);
  if (!o->no_report)
    cli_report_write(o->out, o->quiet);
  return 0;
}

/* `hexsim run`: see usage() */
int cli_run_main(int argc, char **argv)
{
  run_opts o;
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  static hx_scenario sc;
  /* the controller named (--controller, else the scenario's) must be a table entry, in process
   * or not, before anything starts; a --controller-cmd program is the user's own */
  if (o.controller && cli_controller_option(CMD, o.controller, &o.sets) != 0)
    return CLI_EXIT_INPUT;
  if (check_files(&o) < 0 || cli_load_scenario(o.scenario, &o.sets, &sc) != 0)
    return CLI_EXIT_INPUT;
  if (!o.controller_cmd && cli_controller(&sc, &o.sets) != 0)
    return CLI_EXIT_INPUT;
  o.svc.instance = svc_new_instance();
  snprintf(o.instance, sizeof o.instance, "%016llx", (unsigned long long)o.svc.instance);
  if (o.run_id_arg)
    snprintf(o.run_id, sizeof o.run_id, "%s", o.run_id_arg);   /* checked: at most 63 characters */
  else
    default_run_id(o.run_id, sizeof o.run_id, sc.name);
  if (!o.out[0])
    snprintf(o.out, sizeof o.out, "out/%s", o.run_id);
  if (cli_prov_scenario(CMD, o.out, o.scenario, &o.sets) != 0)
    return CLI_EXIT_INPUT;
  rc = o.inprocess ? run_inprocess(&o, &sc) : launch(&o, &sc);
  if (o.cmd_words.we_wordv)
    wordfree(&o.cmd_words);
  return rc;
}
