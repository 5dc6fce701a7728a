/* cli_echo: `hexsim echo TOPIC --run-id ID [--json]`, a running co-simulation's samples as they
 * come, as one would watch a live topic.
 *
 * A reader of the topic in the run's partition, on the same DDS configuration the services use
 * (--dds-config, else $CYCLONEDDS_URI, else the shipped loopback one). Data topics are read
 * best-effort, so a slow terminal never holds a writer back: the run's timing and results are
 * those of a run without it. It ends when the run does (RunStatus completed or aborted), after
 * --count samples, on Ctrl-C, or with exit 1 when nothing came within --timeout.
 */
#include "cli.h"
#include "cli_proc.h"
#include "hexsim.h"
#include "hx_records.h"
#include "svc_args.h"
#include "svc_dds.h"

#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CMD "echo"
#define ECHO_DRAIN 0.5   /* s of samples still printed after the run ended */
#define ECHO_STATUS_DEPTH 8   /* RunStatus samples a reader keeps */

static volatile sig_atomic_t echo_stop_flag;

/* signal handler: only sets the flag */
static void echo_on_signal(int sig)
{
  (void)sig;
  echo_stop_flag = 1;
}

/* one line of output, text ("name value ...") or JSON ({"name": value, ...}) */
typedef struct {
  int json;      /* 1: JSON */
  int n;         /* fields so far */
  long lines;    /* lines printed */
  long max;      /* lines to print at most, 0: no limit */
} line_out;

/* 1 while more lines may be printed */
static int ln_more(const line_out *o)
{
  return o->max == 0 || o->lines < o->max;
}

/* start a line for a sample of topic */
static void ln_begin(line_out *o, const char *topic)
{
  o->n = 0;
  if (o->json)
    printf("{\"topic\": \"%s\"", topic);
  else
    printf("%s", topic);
}

/* the separator and name of the next field */
static void ln_name(line_out *o, const char *name)
{
  printf(o->json ? ", \"%s\": " : " %s ", name);
  o->n++;
}

/* a number field (null / nan when not finite) */
static void ln_num(line_out *o, const char *name, double v)
{
  ln_name(o, name);
  if (!isfinite(v))
    printf(o->json ? "null" : "nan");
  else
    printf(o->json ? "%.17g" : "%.6g", v);
}

/* an integer field */
static void ln_int(line_out *o, const char *name, long long v)
{
  ln_name(o, name);
  printf("%lld", v);
}

/* an array field of n numbers */
static void ln_arr(line_out *o, const char *name, const double *v, int n)
{
  ln_name(o, name);
  putchar('[');
  for (int i = 0; i < n; i++) {
    if (i)
      putchar(',');
    if (!isfinite(v[i]))
      printf(o->json ? "null" : "nan");
    else
      printf(o->json ? "%.17g" : "%.6g", v[i]);
  }
  putchar(']');
}

/* a string field */
static void ln_str(line_out *o, const char *name, const char *s)
{
  ln_name(o, name);
  if (!o->json) {
    printf("\"%s\"", s);
    return;
  }
  hx_json_str(stdout, s);
}

/* end the line */
static void ln_end(line_out *o)
{
  puts(o->json ? "}" : "");
  o->lines++;
}

/* ---- each topic's fields ---- */

/* a VehicleState's fields */
static void put_vehicle(line_out *o, const hexsim_VehicleState *s)
{
  int nr = s->n_rotors < 0 ? 0 : (s->n_rotors > hexsim_MAX_ROTORS ? hexsim_MAX_ROTORS : s->n_rotors);
  ln_int(o, "step", s->step);
  ln_num(o, "t", s->t);
  ln_num(o, "altitude", s->altitude);
  ln_arr(o, "euler", s->euler, 3);
  ln_arr(o, "pos_o", s->pos_o, 3);
  ln_arr(o, "vel_o", s->vel_o, 3);
  ln_arr(o, "quat", s->quat, 4);
  ln_arr(o, "rates", s->rates, 3);
  ln_arr(o, "pos_c", s->pos_c, 3);
  ln_arr(o, "vel_c", s->vel_c, 3);
  ln_arr(o, "rotor_speed", s->rotor_speed, nr);
  ln_num(o, "thrust", s->thrust);
  ln_int(o, "integ_failures", s->integ_failures);
}

/* an ActuatorCommand's fields */
static void put_command(line_out *o, const hexsim_ActuatorCommand *c)
{
  int nr = c->n_rotors < 0 ? 0 : (c->n_rotors > hexsim_MAX_ROTORS ? hexsim_MAX_ROTORS : c->n_rotors);
  ln_int(o, "step", c->step);
  ln_num(o, "t", c->t);
  ln_int(o, "hold_steps", c->hold_steps);
  ln_arr(o, "u", c->u, 4);
  ln_arr(o, "omega", c->omega, nr);
  ln_int(o, "clamped", c->clamped);
}

static const char *const run_states[] = {"waiting", "running", "completed", "aborted"};

/* print one sample of the topic */
typedef void (*echo_print_fn)(line_out *o, const char *topic, const void *sample);

/* VehicleState */
static void echo_vehicle(line_out *o, const char *topic, const void *sample)
{
  ln_begin(o, topic);
  put_vehicle(o, sample);
  ln_end(o);
}

/* ActuatorCommand */
static void echo_command(line_out *o, const char *topic, const void *sample)
{
  ln_begin(o, topic);
  put_command(o, sample);
  ln_end(o);
}

/* PlantRecords: one line per record, the state at its step and the command held over it */
static void echo_records(line_out *o, const char *topic, const void *sample)
{
  const hexsim_PlantRecords *b = sample;
  for (uint32_t i = 0; i < b->records._length && ln_more(o); i++) {
    const hexsim_PlantRecord *r = &b->records._buffer[i];
    ln_begin(o, topic);
    put_vehicle(o, &r->state);
    if (r->has_command)
      ln_arr(o, "u", r->command.u, 4);
    ln_end(o);
  }
}

/* ArmStates: one line per state */
static void echo_arm(line_out *o, const char *topic, const void *sample)
{
  const hexsim_ArmStates *b = sample;
  for (uint32_t i = 0; i < b->states._length && ln_more(o); i++) {
    const hexsim_ArmState *a = &b->states._buffer[i];
    int nj = a->n_joints < 0 ? 0 : (a->n_joints > hexsim_MAX_JOINTS ? hexsim_MAX_JOINTS : a->n_joints);
    ln_begin(o, topic);
    ln_int(o, "step", a->step);
    ln_num(o, "t", a->t);
    ln_arr(o, "q", a->q, nj);
    ln_arr(o, "qd", a->qd, nj);
    ln_arr(o, "force", a->force, 3);
    ln_arr(o, "moment", a->moment, 3);
    ln_end(o);
  }
}

/* RunStatus */
static void echo_status(line_out *o, const char *topic, const void *sample)
{
  const hexsim_RunStatus *s = sample;
  ln_begin(o, topic);
  ln_int(o, "step", s->step);
  ln_str(o, "state", (unsigned)s->state < 4 ? run_states[s->state] : "?");
  ln_num(o, "sim_time", s->sim_time);
  ln_num(o, "wall_time", s->wall_time);
  ln_str(o, "reason", s->reason);
  ln_str(o, "culprit", s->culprit);
  ln_end(o);
}

/* StepGrant */
static void echo_grant(line_out *o, const char *topic, const void *sample)
{
  const hexsim_StepGrant *g = sample;
  ln_begin(o, topic);
  ln_int(o, "step", g->step);
  ln_end(o);
}

/* StepAck */
static void echo_ack(line_out *o, const char *topic, const void *sample)
{
  const hexsim_StepAck *a = sample;
  ln_begin(o, topic);
  ln_str(o, "participant", a->participant);
  ln_int(o, "step", a->step);
  ln_str(o, "error", a->error);
  ln_str(o, "waiting_on", a->waiting_on);
  ln_end(o);
}

/* RunParams (the scenario text left out: it is the run folder's scenario.yaml) */
static void echo_params(line_out *o, const char *topic, const void *sample)
{
  const hexsim_RunParams *p = sample;
  ln_begin(o, topic);
  ln_str(o, "scenario_name", p->scenario_name);
  ln_int(o, "protocol", p->protocol);
  ln_int(o, "steps", p->steps);
  ln_num(o, "dt", p->dt);
  ln_int(o, "window", p->window);
  ln_int(o, "ack_every", p->ack_every);
  ln_end(o);
}

/* the topics one can watch */
typedef struct {
  const char *name;                       /* as typed, without "hexsim_" */
  const dds_topic_descriptor_t *desc;     /* its type */
  int state;                              /* 1: a state topic (durable, keep-last): read reliably */
  echo_print_fn print;
  const char *what;                       /* one line for --help */
} echo_topic;

static const echo_topic topics[] = {
  {"VehicleState", &hexsim_VehicleState_desc, 0, echo_vehicle, "the state the controller gets"},
  {"ActuatorCommand", &hexsim_ActuatorCommand_desc, 0, echo_command, "the controller's commands"},
  {"PlantRecords", &hexsim_PlantRecords_desc, 0, echo_records, "every logged state (one line each)"},
  {"ArmStates", &hexsim_ArmStates_desc, 0, echo_arm, "the arm at every logged step"},
  {"RunStatus", &hexsim_RunStatus_desc, 1, echo_status, "where the run is"},
  {"StepGrant", &hexsim_StepGrant_desc, 1, echo_grant, "the steps granted"},
  {"StepAck", &hexsim_StepAck_desc, 1, echo_ack, "each participant's acknowledgements"},
  {"RunParams", &hexsim_RunParams_desc, 1, echo_params, "what the run is"},
};
#define N_TOPICS ((int)(sizeof topics / sizeof topics[0]))

/* print the usage */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim echo TOPIC --run-id ID [--json] [--count N] [--timeout S] [--domain N]\n"
          "                   [--dds-config FILE]\n"
          "\n"
          "Print a running co-simulation's samples of TOPIC as they come, one line each (a\n"
          "batch topic: one line per element). Data topics are read best-effort: watching never\n"
          "slows the run or changes its results. Ends when the run completes or aborts.\n"
          "\n"
          "topics:\n");
  for (int i = 0; i < N_TOPICS; i++)
    fprintf(out, "  %-16s %s\n", topics[i].name, topics[i].what);
  fprintf(out,
          "\n"
          "  --run-id ID        the run to watch (`hexsim run --run-id ID`)\n"
          "  --json             one JSON object per line (JSON Lines) instead of text\n"
          "  --count N          stop after N lines\n"
          "  --timeout S        give up (exit 1) when no sample came within S s (default 30)\n"
          "  --domain N         DDS domain id (default 0)\n"
          "  --dds-config FILE  Cyclone DDS configuration (default: $CYCLONEDDS_URI, else the\n"
          "                     shipped loopback-only one)\n");
}

typedef struct {
  const echo_topic *topic;
  int json;
  long count;               /* 0: no limit */
  double timeout;           /* s */
  svc_args a;               /* run id, domain, configuration */
} echo_opts;

/* the topic by name ("VehicleState" or "hexsim_VehicleState", any case), or NULL */
static const echo_topic *find_topic(const char *name)
{
  if (strncmp(name, "hexsim_", 7) == 0)
    name += 7;
  for (int i = 0; i < N_TOPICS; i++)
    if (strcasecmp(topics[i].name, name) == 0)
      return &topics[i];
  return NULL;
}

/* one option */
static int echo_option(int ch, const char *arg, void *ctx)
{
  echo_opts *o = ctx;
  char *end;
  switch (ch) {
  case 'j': o->json = 1; return 0;
  case 'r':
    if (strlen(arg) < 1 || strlen(arg) > 63 || strspn(arg, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") != strlen(arg)) {
      cli_error(CMD, "--run-id: [A-Za-z0-9_.-]{1,63} (got '%s')", arg);
      return -1;
    }
    snprintf(o->a.run_id, sizeof o->a.run_id, "%s", arg);
    return 0;
  case 'n':
    if (cli_parse_count(arg, &o->count) != 0) {
      cli_error(CMD, "--count: a positive integer (got '%s')", arg);
      return -1;
    }
    return 0;
  case 't':
    o->timeout = strtod(arg, &end);
    if (*end || !(o->timeout > 0)) {
      cli_error(CMD, "--timeout: seconds > 0 (got '%s')", arg);
      return -1;
    }
    return 0;
  case 'd':
    o->a.domain = (int)strtol(arg, &end, 10);
    if (*end || o->a.domain < 0 || o->a.domain > 232) {
      cli_error(CMD, "--domain: 0..232 (got '%s')", arg);
      return -1;
    }
    return 0;
  case 'c':
    if (access(arg, R_OK) != 0) {
      cli_error(CMD, "--dds-config %s: cannot read it", arg);
      return -1;
    }
    o->a.dds_config = arg;
    return 0;
  case 'h': return 1;
  default: return -1;
  }
}

/* a reader of the topic in the run's partition: state topics as their writers offer them
 * (reliable, durable, keep-last), data topics best-effort with a deep history. RunParams is in
 * "hexsim.<run_id>", every other topic in the launch's "hexsim.<run_id>.<instance>": the
 * wildcard "hexsim.<run_id>.*" matches it before the launch is known, so a reader made before
 * the run starts misses none of its samples */
static dds_entity_t echo_reader(const echo_opts *o, dds_entity_t pp, const echo_topic *t)
{
  char partition[96], name[64];
  if (strcmp(t->name, "RunParams") != 0)
    snprintf(partition, sizeof partition, "hexsim.%s.*", o->a.run_id);
  else
    snprintf(partition, sizeof partition, "hexsim.%s", o->a.run_id);
  snprintf(name, sizeof name, "hexsim_%s", t->name);
  dds_qos_t *pq = dds_create_qos(), *q = dds_create_qos();
  dds_qset_partition1(pq, partition);
  dds_entity_t sub = dds_create_subscriber(pp, pq, NULL);
  dds_entity_t topic = svc_topic(&o->a, pp, t->desc, name, t->state ? SVC_QOS_STATE : SVC_QOS_STREAM);
  if (t->state) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, ECHO_STATUS_DEPTH);
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1000);
  }
  dds_entity_t rd = sub < 0 ? sub : dds_create_reader(sub, topic, q, NULL);
  dds_delete_qos(pq);
  dds_delete_qos(q);
  return SVC_CHECK(CMD, rd, "dds_create_reader");
}

/* print every sample waiting on rd, up to the line limit */
static void echo_take(dds_entity_t rd, const echo_opts *o, line_out *out)
{
  void *ptr[16] = {NULL};
  dds_sample_info_t info[16];
  int n;
  while (ln_more(out) && (n = dds_take(rd, ptr, info, 16, 16)) > 0) {
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && ln_more(out))
        o->topic->print(out, o->topic->name, ptr[i]);
    dds_return_loan(rd, ptr, n);
    memset(ptr, 0, sizeof ptr);
  }
  fflush(stdout);
}

/* 1 once the run's RunStatus says completed or aborted (the reader keeps the last samples;
 * reading leaves them there) */
static int run_over(dds_entity_t rd_status)
{
  void *ptr[ECHO_STATUS_DEPTH] = {NULL};
  dds_sample_info_t info[ECHO_STATUS_DEPTH];
  int n = dds_read(rd_status, ptr, info, ECHO_STATUS_DEPTH, ECHO_STATUS_DEPTH), over = 0;
  for (int i = 0; i < n; i++)
    if (info[i].valid_data) {
      const hexsim_RunStatus *s = ptr[i];
      over |= s->state == hexsim_RUN_COMPLETED || s->state == hexsim_RUN_ABORTED;
    }
  if (n > 0)
    dds_return_loan(rd_status, ptr, n);
  return over;
}

int cli_echo_main(int argc, char **argv)
{
  static const struct option longopts[] = {
    {"json", no_argument, NULL, 'j'},          {"run-id", required_argument, NULL, 'r'},
    {"count", required_argument, NULL, 'n'},   {"timeout", required_argument, NULL, 't'},
    {"domain", required_argument, NULL, 'd'},  {"dds-config", required_argument, NULL, 'c'},
    {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0}};
  echo_opts o;
  memset(&o, 0, sizeof o);
  o.timeout = 30;
  o.a.prog = "hexsim echo";
  const char *topic = NULL;
  int rc = cli_getopt(CMD, argc, argv, longopts, echo_option, &o, 1, &topic);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  if (!(o.topic = find_topic(topic))) {
    cli_error(CMD, "unknown topic '%s' (`hexsim echo --help` lists them)", topic);
    return CLI_EXIT_USAGE;
  }
  if (!o.a.run_id[0]) {
    cli_error(CMD, "--run-id ID is required: the run to watch");
    return CLI_EXIT_USAGE;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = echo_on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGPIPE, &sa, NULL);
  dds_entity_t pp = svc_participant(&o.a, "launcher");
  dds_entity_t rd = echo_reader(&o, pp, o.topic);
  const echo_topic *status = find_topic("RunStatus");
  dds_entity_t rd_status = echo_reader(&o, pp, status);
  line_out out = {o.json, 0, 0, o.count};
  double t_start = cli_now(), t_over = 0;
  while (!echo_stop_flag) {
    /* the run's end first, so that the samples that came before it are all printed */
    if (!t_over && run_over(rd_status))
      t_over = cli_now();
    echo_take(rd, &o, &out);
    if (!ln_more(&out) || (t_over && (o.topic == status || cli_now() - t_over > ECHO_DRAIN)))
      break;
    if (!out.lines && cli_now() - t_start > o.timeout) {
      cli_error(CMD, "no %s sample of run %s on domain %d within %g s (is it running?)",
                o.topic->name, o.a.run_id, o.a.domain, o.timeout);
      svc_participant_delete(pp);
      return CLI_EXIT_INPUT;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  svc_participant_delete(pp);
  return CLI_EXIT_OK;
}
