/* svc: command line, signals, time, and the DDS helpers every service shares. */
#include "svc.h"
#include "hx_install.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* the shipped Cyclone configuration, found from the executable (hx_install: the data directory
 * of the prefix it is installed in, or the copy in the build tree) */
#define SVC_DEFAULT_DDS_CONFIG "config/cyclonedds-loopback.xml"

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
  OPT_ACK_EVERY, OPT_DEADLINE, OPT_STARTUP, OPT_TIMEOUT, OPT_PARTICIPANTS, OPT_QUIET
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
           "                         (default 64; 1 = strict lock-step); results do not depend on it\n"
           "  --ack-every N          steps between batched acknowledgements (default W/2, >= 1)\n"
           "  --deadline S           step deadline: abort if no participant advances for S s (default 5)\n"
           "  --timeout S            services give up after S s without progress (default 15)\n"
           "  --participants LIST    gating participants (default plant,arm,controller,logger)\n",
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

/* set the defaults of every option */
static void svc_args_defaults(svc_args *a, const char *prog)
{
  memset(a, 0, sizeof(*a));
  a->prog = prog;
  strcpy(a->run_id, "default");
  a->out_dir = "out";
  a->window = 64;   /* wide enough that acknowledgements and grants cost little (docs/protocol.md) */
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
    {NULL, 0, NULL, 0}};
  unsigned need[] = {[OPT_SCENARIO - OPT_RUN_ID] = SVC_OPT_SCENARIO,
                     [OPT_SET - OPT_RUN_ID] = SVC_OPT_SCENARIO,
                     [OPT_OUT - OPT_RUN_ID] = SVC_OPT_OUT,
                     [OPT_WINDOW - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_ACK_EVERY - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_DEADLINE - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_TIMEOUT - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_PARTICIPANTS - OPT_RUN_ID] = SVC_OPT_CLOCK,
                     [OPT_QUIET - OPT_RUN_ID] = 0};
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

/* ---- DDS ---- */

void svc_exit_setup(void)
{
  /* no exit handlers: with DDS Security on, OpenSSL's would free its state while Cyclone's
   * threads (still running, the domain not deleted) encrypt with it, and crash the process */
  fflush(NULL);
  _exit(SVC_EXIT_SETUP);
}

void svc_participant_delete(dds_entity_t pp)
{
  dds_entity_t dom = dds_get_parent(pp);
  /* the domain, and with it the participant: deleting only the participant leaves the domain's
   * threads running into exit() (see svc_exit_setup) */
  dds_delete(dom > 0 ? dom : pp);
}

dds_entity_t svc_check_rc(const char *prog, dds_entity_t rc, const char *what, const char *file,
                          int line)
{
  if (rc < 0) {
    fprintf(stderr, "%s: fatal: %s: %s (%s:%d)\n", prog, what, dds_strretcode(-rc), file, line);
    svc_exit_setup();
  }
  return rc;
}

/* the configuration file of identity `role` in the --secure set (malloc'd "file://" URI); exits
 * naming the file if it is not there or not readable */
static char *svc_secure_config(const svc_args *a, const char *role)
{
  char *file = malloc(strlen(a->secure) + strlen(role) + 8), *abs, *res;
  FILE *f;
  sprintf(file, "%s/%s.xml", a->secure, role);
  if (!(f = fopen(file, "r")) || !(abs = realpath(file, NULL))) {
    svc_log(a->prog, "fatal: --secure %s: %s: %s (make the set with `hexsim security init %s`)",
            a->secure, file, strerror(errno), a->secure);
    svc_exit_setup();
  }
  fclose(f);
  free(file);
  res = malloc(strlen(abs) + 8);
  sprintf(res, "file://%s", abs);
  free(abs);
  return res;
}

/* the configuration to use: --secure DIR/role.xml, else --dds-config, else $CYCLONEDDS_URI, else
 * the shipped file (malloc'd) */
static char *svc_dds_config(const svc_args *a, const char *role)
{
  const char *file = a->dds_config;
  const char *env = getenv("CYCLONEDDS_URI");
  char *res, *abs, shipped[PATH_MAX];
  if (a->secure)
    return svc_secure_config(a, role);
  if (!file && env && *env)
    return strdup(env);
  if (!file && hx_install_find_data(SVC_DEFAULT_DDS_CONFIG, shipped, sizeof(shipped)) != 0) {
    svc_log(a->prog, "fatal: no shipped DDS configuration %s beside this executable's prefix "
            "(pass --dds-config FILE or set CYCLONEDDS_URI)", SVC_DEFAULT_DDS_CONFIG);
    svc_exit_setup();
  }
  if (!file)
    file = shipped;
  if (!(abs = realpath(file, NULL))) {
    svc_log(a->prog, "fatal: DDS configuration %s: %s%s", file, strerror(errno),
            a->dds_config ? "" : " (the shipped default; pass --dds-config FILE or set CYCLONEDDS_URI)");
    svc_exit_setup();
  }
  res = malloc(strlen(abs) + 8);
  sprintf(res, "file://%s", abs);
  free(abs);
  return res;
}

dds_entity_t svc_participant(const svc_args *a, const char *role)
{
  char *cfg = svc_dds_config(a, role);
  dds_entity_t dom = dds_create_domain((dds_domainid_t)a->domain, cfg), pp;
  if (dom < 0) {
    svc_log(a->prog, "fatal: DDS domain %d with configuration %s: %s", a->domain, cfg,
            dds_strretcode(-dom));
    free(cfg);
    svc_exit_setup();
  }
  /* the security plugins load (and check the identity, the CA and the signed documents) only
   * when the participant is made: Cyclone has logged its reason on stderr by then */
  if ((pp = dds_create_participant((dds_domainid_t)a->domain, NULL, NULL)) < 0) {
    if (a->secure)
      svc_log(a->prog, "fatal: DDS Security did not initialise with %s as %s: %s (Cyclone's reason, "
              "if any, is above)", cfg + 7, role, dds_strretcode(-pp));
    else
      svc_log(a->prog, "fatal: dds_create_participant with configuration %s: %s", cfg,
              dds_strretcode(-pp));
    free(cfg);
    svc_exit_setup();
  }
  free(cfg);
  return pp;
}

/* QoS of a topic class; depth > 0 makes a keep-last writer history of that depth (caller deletes) */
static dds_qos_t *svc_qos(svc_qos_class cls, int depth)
{
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (cls == SVC_QOS_STATE) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    if (depth > 0)
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    else
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  return q;
}

/* QoS of a publisher or subscriber: the run's partition "hexsim.<run_id>" (caller deletes) */
static dds_qos_t *svc_partition_qos(const svc_args *a)
{
  dds_qos_t *q = dds_create_qos();
  char partition[80];
  snprintf(partition, sizeof(partition), "hexsim.%s", a->run_id);
  dds_qset_partition1(q, partition);
  return q;
}

dds_entity_t svc_topic(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                       const char *name, svc_qos_class cls)
{
  dds_qos_t *q = svc_qos(cls, 0);
  dds_entity_t t = dds_create_topic(pp, desc, name, q, NULL);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, t, name);
}

dds_entity_t svc_reader(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        const dds_listener_t *listener)
{
  dds_qos_t *pq = svc_partition_qos(a);
  dds_entity_t sub = dds_create_subscriber(pp, pq, NULL);
  dds_qos_t *q = svc_qos(cls, 0);
  dds_entity_t rd;
  dds_delete_qos(pq);
  SVC_CHECK(a->prog, sub, "dds_create_subscriber");
  rd = dds_create_reader(sub, topic, q, listener);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, rd, "dds_create_reader");
}

dds_entity_t svc_writer(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        int depth)
{
  dds_qos_t *pq = svc_partition_qos(a);
  dds_entity_t pub = dds_create_publisher(pp, pq, NULL);
  dds_qos_t *q = svc_qos(cls, depth);
  dds_entity_t wr;
  dds_delete_qos(pq);
  SVC_CHECK(a->prog, pub, "dds_create_publisher");
  wr = dds_create_writer(pub, topic, q, NULL);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, wr, "dds_create_writer");
}

dds_listener_t *svc_data_listener(dds_on_data_available_fn fn, void *arg)
{
  dds_listener_t *l = dds_create_listener(arg);
  dds_lset_data_available(l, fn);
  return l;
}

dds_entity_t svc_reader_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, dds_on_data_available_fn fn,
                           void *arg)
{
  dds_listener_t *l = fn ? svc_data_listener(fn, arg) : NULL;
  dds_entity_t rd = svc_reader(a, pp, svc_topic(a, pp, desc, name, cls), cls, l);
  if (l)
    dds_delete_listener(l);
  return rd;
}

dds_entity_t svc_writer_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, int depth)
{
  return svc_writer(a, pp, svc_topic(a, pp, desc, name, cls), cls, depth);
}

int svc_take(dds_entity_t rd, void *buf, size_t elem_size, int max, dds_sample_info_t *info)
{
  void *ptr[SVC_TAKE_MAX];
  if (max > SVC_TAKE_MAX)
    max = SVC_TAKE_MAX;
  for (int i = 0; i < max; i++)
    ptr[i] = (char *)buf + (size_t)i * elem_size;
  return dds_take(rd, ptr, info, (size_t)max, (uint32_t)max);
}

int svc_take_loan(dds_entity_t rd, void **ptr, dds_sample_info_t *info)
{
  for (int i = 0; i < SVC_TAKE_MAX; i++)
    ptr[i] = NULL;
  return dds_take(rd, ptr, info, SVC_TAKE_MAX, SVC_TAKE_MAX);
}
