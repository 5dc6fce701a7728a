/* svc_args: the process side of a service: command line, signals, time and log. */
#include "svc_args.h"

#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/random.h>
#include <unistd.h>

/* the one mutable global: set by SIGINT / SIGTERM */
static volatile sig_atomic_t svc_stop_flag;

/* signal handler: only sets the flag */
static void svc_on_signal(int sig)
{
  (void)sig;
  svc_stop_flag = 1;
}

void svc_signals_install(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof(sa));
  sa.sa_handler = svc_on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

int svc_stopping(void)
{
  return svc_stop_flag != 0;
}

double svc_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void svc_log(const char *prog, const char *fmt, ...)
{
  char line[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof(line), fmt, ap);
  va_end(ap);
  fprintf(stderr, "%s: %s\n", prog, line);
}

/* ---- command line ---- */

enum {
  OPT_RUN_ID = 256, OPT_DOMAIN, OPT_DDS_CONFIG, OPT_SECURE, OPT_SCENARIO, OPT_SET, OPT_OUT, OPT_WINDOW,
  OPT_ACK_EVERY, OPT_DEADLINE, OPT_STARTUP, OPT_TIMEOUT, OPT_PARTICIPANTS, OPT_QUIET, OPT_INSTANCE
};

/* print the usage of a service */
static void svc_usage(const char *prog, unsigned which, const char *what)
{
  printf("usage: %s [OPTIONS]\n\n%s\n\ncommon options:\n", prog, what);
  printf("  --run-id ID            run id, [A-Za-z0-9_.-]{1,63} (default \"default\"); the run's\n"
         "                         DDS partition is \"hexsim.ID\"\n"
         "  --domain N             DDS domain id (default 0)\n"
         "  --dds-config FILE      Cyclone DDS configuration (default: $CYCLONEDDS_URI, else the\n"
         "                         shipped loopback-only config/cyclonedds-loopback.xml)\n"
         "  --secure DIR           DDS Security on: the configuration DIR/SERVICE.xml of a\n"
         "                         `hexsim security init DIR` set (excludes --dds-config)\n"
         "  --startup-timeout S    bound of every start-up wait, s (default 30)\n"
         "  --quiet                no progress lines\n"
         "  -h, --help             this text\n");
  if (which & SVC_OPT_SCENARIO)
    printf("  --scenario FILE        scenario YAML (required); its flattened text goes to every\n"
           "                         service in the durable RunParams sample\n"
           "  --set KEY=VALUE        override a scenario key (dotted), repeatable\n");
  if (which & SVC_OPT_OUT)
    printf("  --out DIR              output directory (created; default \"out\")\n");
  if (which & SVC_OPT_CLOCK)
    printf("  --window W             steps granted ahead of the slowest acknowledgement, 1..%d\n"
           "                         (default 128; 1 = strict lock-step); results do not depend on it\n"
           "  --ack-every N          steps between batched acknowledgements (default W/2, >= 1)\n"
           "  --deadline S           step deadline: abort if no participant advances for S s (default 5)\n"
           "  --timeout S            services give up after S s without progress (default 15)\n"
           "  --participants LIST    gating participants (default plant,arm,controller,logger)\n"
           "  --instance HEX         this launch of the run, 16 hex digits, not 0 (default: random);\n"
           "                         the run's topics are in partition hexsim.ID.HEX\n",
           SVC_WINDOW_MAX);
  printf("\nexit status: 0 run completed, 1 setup error, 2 run aborted or failed, 3 interrupted\n");
}

/* 1 if s is a valid run id */
static int svc_valid_run_id(const char *s)
{
  size_t n = strlen(s);
  if (n < 1 || n > 63)
    return 0;
  for (size_t i = 0; i < n; i++) {
    char c = s[i];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '.' || c == '-'))
      return 0;
  }
  return 1;
}

/* parse a number with bounds; 0 or -1 with a message */
static int svc_num(const char *prog, const char *opt, const char *s, double lo, double hi, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (errno || end == s || *end || !(*v >= lo && *v <= hi)) {
    svc_log(prog, "%s: expected a number in [%g, %g], got \"%s\"", opt, lo, hi, s);
    return -1;
  }
  return 0;
}

int svc_parse_instance(const char *s, uint64_t *v)
{
  char *end;
  if (strlen(s) != 16 || strspn(s, "0123456789abcdefABCDEF") != 16)
    return -1;
  *v = strtoull(s, &end, 16);
  return *v != 0 && *end == 0 ? 0 : -1;
}

uint64_t svc_new_instance(void)
{
  uint64_t v = 0;
  while (v == 0)
    if (getrandom(&v, sizeof(v), 0) != (ssize_t)sizeof(v))
      v = ((uint64_t)time(NULL) << 32) ^ (uint64_t)getpid() ^ (uint64_t)clock();
  return v;
}

/* set the defaults of every option */
static void svc_args_defaults(svc_args *a, const char *prog)
{
  memset(a, 0, sizeof(*a));
  a->prog = prog;
  strcpy(a->run_id, "default");
  a->out_dir = "out";
  a->window = 128;  /* wide enough that acknowledgements, grants and batches cost little (docs/protocol.md) */
  a->deadline = 5.0;
  a->startup_timeout = 30.0;
  a->timeout = 15.0;
  a->participants = "plant,arm,controller,logger";
}

/* handle one numeric option; 0 or -1 */
static int svc_args_number(svc_args *a, int opt, const char *val)
{
  double v;
  switch (opt) {
  case OPT_DOMAIN:
    if (svc_num(a->prog, "--domain", val, 0, 232, &v) < 0 || v != (int)v) return -1;
    a->domain = (int)v;
    return 0;
  case OPT_WINDOW:
    if (svc_num(a->prog, "--window", val, 1, SVC_WINDOW_MAX, &v) < 0 || v != (int)v) return -1;
    a->window = (int)v;
    return 0;
  case OPT_ACK_EVERY:
    if (svc_num(a->prog, "--ack-every", val, 1, SVC_WINDOW_MAX, &v) < 0 || v != (int)v) return -1;
    a->ack_every = (int)v;
    return 0;
  case OPT_DEADLINE: return svc_num(a->prog, "--deadline", val, 0.05, 3600, &a->deadline);
  case OPT_STARTUP: return svc_num(a->prog, "--startup-timeout", val, 0.1, 3600, &a->startup_timeout);
  case OPT_TIMEOUT: return svc_num(a->prog, "--timeout", val, 0.1, 3600, &a->timeout);
  default: return -1;
  }
}

int svc_args_parse(svc_args *a, int argc, char **argv, unsigned which, const char *what)
{
  const char *prog = strrchr(argv[0], '/') ? strrchr(argv[0], '/') + 1 : argv[0];
  static const struct option opts[] = {
    {"help", no_argument, NULL, 'h'},
    {"run-id", required_argument, NULL, OPT_RUN_ID},
    {"domain", required_argument, NULL, OPT_DOMAIN},
    {"dds-config", required_argument, NULL, OPT_DDS_CONFIG},
    {"secure", required_argument, NULL, OPT_SECURE},
    {"scenario", required_argument, NULL, OPT_SCENARIO},
    {"set", required_argument, NULL, OPT_SET},
    {"out", required_argument, NULL, OPT_OUT},
    {"window", required_argument, NULL, OPT_WINDOW},
    {"ack-every", required_argument, NULL, OPT_ACK_EVERY},
    {"deadline", required_argument, NULL, OPT_DEADLINE},
    {"startup-timeout", required_argument, NULL, OPT_STARTUP},
    {"timeout", required_argument, NULL, OPT_TIMEOUT},
    {"participants", required_argument, NULL, OPT_PARTICIPANTS},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {"instance", required_argument, NULL, OPT_INSTANCE},
    {NULL, 0, NULL, 0}};
  unsigned need[] = {[OPT_SCENARIO - OPT_RUN_ID] = SVC_OPT_SCENARIO,
                     [OPT_SET - OPT_RUN_ID] = SVC_OPT_SCENARIO,
                     [OPT_OUT - OPT_RUN_ID] = SVC_OPT_OUT,
                     [OPT_WINDOW - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_ACK_EVERY - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_DEADLINE - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_TIMEOUT - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_PARTICIPANTS - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_QUIET - OPT_RUN_ID] = 0,
                     [OPT_INSTANCE - OPT_RUN_ID] = SVC_OPT_CLOCK};
  int c;
  svc_args_defaults(a, prog);
  opterr = 0;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    if (c == 'h') {
      svc_usage(prog, which, what);
      return 1;
    }
    if (c == '?' || c == ':') {
      svc_log(prog, "unknown option or missing value: %s (see --help)", argv[optind - 1]);
      return -1;
    }
    if (c >= OPT_RUN_ID && need[c - OPT_RUN_ID] && !(need[c - OPT_RUN_ID] & which)) {
      svc_log(prog, "%s: not an option of this service (see --help)", argv[optind - 2 >= 0 ? optind - 2 : 0]);
      return -1;
    }
    switch (c) {
    case OPT_RUN_ID:
      if (!svc_valid_run_id(optarg)) {
        svc_log(prog, "--run-id: \"%s\" is not 1..63 characters of [A-Za-z0-9_.-]", optarg);
        return -1;
      }
      strcpy(a->run_id, optarg);
      break;
    case OPT_DDS_CONFIG: a->dds_config = optarg; break;
    case OPT_SECURE: a->secure = optarg; break;
    case OPT_SCENARIO: a->scenario = optarg; break;
    case OPT_SET:
      if (a->nsets == SVC_MAX_SETS) {
        svc_log(prog, "--set: at most %d", SVC_MAX_SETS);
        return -1;
      }
      a->sets[a->nsets++] = optarg;
      break;
    case OPT_OUT: a->out_dir = optarg; break;
    case OPT_PARTICIPANTS: a->participants = optarg; break;
    case OPT_QUIET: a->quiet = 1; break;
    case OPT_INSTANCE:
      if (svc_parse_instance(optarg, &a->instance) < 0) {
        svc_log(prog, "--instance: \"%s\" is not 16 hex digits other than all zeros", optarg);
        return -1;
      }
      break;
    default:
      if (svc_args_number(a, c, optarg) < 0)
        return -1;
    }
  }
  if (optind < argc) {
    svc_log(prog, "unexpected argument \"%s\" (see --help)", argv[optind]);
    return -1;
  }
  if (a->secure && a->dds_config) {
    /* which configuration a secured service runs with must not depend on option order */
    svc_log(prog, "--secure and --dds-config exclude each other (--secure DIR uses DIR/SERVICE.xml)");
    return -1;
  }
  if ((which & SVC_OPT_SCENARIO) && !a->scenario) {
    svc_log(prog, "--scenario FILE is required (see --help)");
    return -1;
  }
  return 0;
}
