/* sec_peer: a participant that tries to take part in a secured hexsim run from outside, for the
 * security tests. Its Cyclone configuration is the one in CYCLONEDDS_URI (the plain loopback
 * configuration for an uncertified participant, DIR/logger.xml for one holding the logger's
 * identity); everything stays on loopback.
 *
 *   sec_peer intruder RUN_ID   readers of VehicleState and RunStatus and a writer of
 *                              ActuatorCommand, in the run's partitions; writes a command of run
 *                              RUN_ID every 10 ms until SIGTERM, then prints what it saw
 *   sec_peer listener RUN_ID   the intruder without the writes (the control against a plain run)
 *   sec_peer beacon RUN_ID     a plain VehicleState writer in the same partition (samples of run
 *                              "beacon"), until SIGTERM: the control that the intruder was live
 *   sec_peer writer RUN_ID     with the logger's identity: a RunStatus reader (granted), then an
 *                              ActuatorCommand topic, writer and a command for the run (not
 *                              granted), until SIGTERM, then prints what was refused
 *   sec_peer forger RUN_ID     with the logger's identity: a writer of every other identity's
 *                              topics, one by one ("refused TOPIC why" or "granted TOPIC"), then,
 *                              on its own StepAck topic, acknowledgements of step 19999 in the
 *                              name of plant, arm, controller and logger every 20 ms until SIGTERM
 *
 * Output: "key value" lines on stdout ("ready 1" once it is set up and, for the intruder, has a
 * beacon sample). Exit 0, or 1 if a setup step that must work failed.
 */
#include "hexsim.h"

#include <dds/dds.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

/* set by SIGTERM / SIGINT: print the figures and leave */
static volatile sig_atomic_t stop_flag;

/* signal handler: only sets the flag */
static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
}

/* what a peer saw */
typedef struct {
  long run_states;      /* VehicleState samples of the run */
  long beacon_states;   /* VehicleState samples of the beacon */
  long run_status;      /* RunStatus samples of the run */
  long written;         /* ActuatorCommand samples written without error */
  long write_errors;    /* ActuatorCommand writes refused */
  int cmd_matched;      /* most readers the ActuatorCommand writer ever matched */
  int state_matched;    /* most writers the VehicleState reader ever matched */
  int status_matched;   /* most writers the RunStatus reader ever matched */
} peer_seen;

/* publisher or subscriber QoS of the run's partitions: hexsim.RUN_ID (RunParams, the beacon)
 * and hexsim.RUN_ID.* (every launch of the run: docs/protocol.md, "Run identity") (caller
 * deletes) */
static dds_qos_t *partition_qos(const char *run_id)
{
  char part[80], launches[84];
  const char *parts[2] = {part, launches};
  dds_qos_t *q = dds_create_qos();
  snprintf(part, sizeof part, "hexsim.%s", run_id);
  snprintf(launches, sizeof launches, "hexsim.%s.*", run_id);
  dds_qset_partition(q, 2, parts);
  return q;
}

/* a reader of topic tp in the run's partition (default QoS: matches any writer) */
static dds_entity_t part_reader(dds_entity_t pp, dds_entity_t tp, const char *run_id)
{
  dds_qos_t *q = partition_qos(run_id);
  dds_entity_t sub = dds_create_subscriber(pp, q, NULL);
  dds_delete_qos(q);
  return sub < 0 ? sub : dds_create_reader(sub, tp, NULL, NULL);
}

/* a reliable writer of topic tp in the run's partition */
static dds_entity_t part_writer(dds_entity_t pp, dds_entity_t tp, const char *run_id)
{
  dds_qos_t *q = partition_qos(run_id);
  dds_entity_t pub = dds_create_publisher(pp, q, NULL);
  dds_delete_qos(q);
  return pub < 0 ? pub : dds_create_writer(pub, tp, NULL, NULL);
}

/* matched counts, kept at their maximum */
static void note_matches(dds_entity_t wr_cmd, dds_entity_t rd_state, dds_entity_t rd_status, peer_seen *s)
{
  dds_publication_matched_status_t pm;
  dds_subscription_matched_status_t sm;
  if (wr_cmd > 0 && dds_get_publication_matched_status(wr_cmd, &pm) == 0 && (int)pm.current_count > s->cmd_matched)
    s->cmd_matched = (int)pm.current_count;
  if (rd_state > 0 && dds_get_subscription_matched_status(rd_state, &sm) == 0 && (int)sm.current_count > s->state_matched)
    s->state_matched = (int)sm.current_count;
  if (rd_status > 0 && dds_get_subscription_matched_status(rd_status, &sm) == 0 && (int)sm.current_count > s->status_matched)
    s->status_matched = (int)sm.current_count;
}

/* take every VehicleState and RunStatus there is and count them by run */
static void take_all(dds_entity_t rd_state, dds_entity_t rd_status, const char *run_id, peer_seen *s)
{
  void *ptr[8];
  dds_sample_info_t info[8];
  int n;
  while (rd_state > 0 && (n = (memset(ptr, 0, sizeof ptr), dds_take(rd_state, ptr, info, 8, 8))) > 0) {
    for (int i = 0; i < n; i++) {
      const hexsim_VehicleState *v = ptr[i];
      if (!info[i].valid_data) continue;
      if (strcmp(v->run_id, run_id) == 0) s->run_states++;
      if (strcmp(v->run_id, "beacon") == 0) s->beacon_states++;
    }
    dds_return_loan(rd_state, ptr, n);
  }
  while (rd_status > 0 && (n = (memset(ptr, 0, sizeof ptr), dds_take(rd_status, ptr, info, 8, 8))) > 0) {
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && strcmp(((const hexsim_RunStatus *)ptr[i])->run_id, run_id) == 0)
        s->run_status++;
    dds_return_loan(rd_status, ptr, n);
  }
}

/* one forged command of the run: step k, absurd rotor speeds the plant would show at once */
static void forge(const char *run_id, long long k, hexsim_ActuatorCommand *c)
{
  memset(c, 0, sizeof *c);
  snprintf(c->run_id, sizeof c->run_id, "%s", run_id);
  c->step = k;
  c->t = 0.001 * (double)k;
  c->hold_steps = 1;
  c->n_rotors = 6;
  for (int i = 0; i < 6; i++)
    c->omega[i] = 9999.0;
}

/* print the figures */
static void report(const peer_seen *s)
{
  printf("run_states %ld\nbeacon_states %ld\nrun_status %ld\nwritten %ld\nwrite_errors %ld\n"
         "cmd_matched %d\nstate_matched %d\nstatus_matched %d\n",
         s->run_states, s->beacon_states, s->run_status, s->written, s->write_errors,
         s->cmd_matched, s->state_matched, s->status_matched);
  fflush(stdout);
}

/* the intruder: listen and (if forging) write commands until SIGTERM */
static int intruder(dds_entity_t pp, const char *run_id, int forging)
{
  peer_seen s;
  dds_entity_t t_state = dds_create_topic(pp, &hexsim_VehicleState_desc, "hexsim_VehicleState", NULL, NULL);
  dds_entity_t t_status = dds_create_topic(pp, &hexsim_RunStatus_desc, "hexsim_RunStatus", NULL, NULL);
  dds_entity_t t_cmd = dds_create_topic(pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand", NULL, NULL);
  dds_entity_t rd_state = t_state < 0 ? t_state : part_reader(pp, t_state, run_id);
  dds_entity_t rd_status = t_status < 0 ? t_status : part_reader(pp, t_status, run_id);
  dds_entity_t wr_cmd = t_cmd < 0 ? t_cmd : part_writer(pp, t_cmd, run_id);
  int ready = 0;
  memset(&s, 0, sizeof s);
  if (rd_state < 0 || rd_status < 0 || wr_cmd < 0) {
    fprintf(stderr, "sec_peer: intruder setup: %s\n", dds_strretcode(rd_state < 0 ? rd_state : rd_status < 0 ? rd_status : wr_cmd));
    return 1;
  }
  for (long long k = 0; !stop_flag; k++) {
    hexsim_ActuatorCommand c;
    forge(run_id, k, &c);
    if (forging && dds_write(wr_cmd, &c) < 0)
      s.write_errors++;
    else if (forging)
      s.written++;
    note_matches(wr_cmd, rd_state, rd_status, &s);
    take_all(rd_state, rd_status, run_id, &s);
    if (!ready && (s.beacon_states > 0 || !forging)) {
      ready = 1;
      printf("ready 1\n");
      fflush(stdout);
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  report(&s);
  return 0;
}

/* the beacon: a plain VehicleState writer of run "beacon" until SIGTERM */
static int beacon(dds_entity_t pp, const char *run_id)
{
  dds_entity_t t = dds_create_topic(pp, &hexsim_VehicleState_desc, "hexsim_VehicleState", NULL, NULL);
  dds_entity_t wr = t < 0 ? t : part_writer(pp, t, run_id);
  hexsim_VehicleState v;
  if (wr < 0) {
    fprintf(stderr, "sec_peer: beacon setup: %s\n", dds_strretcode(wr));
    return 1;
  }
  memset(&v, 0, sizeof v);
  snprintf(v.run_id, sizeof v.run_id, "beacon");
  printf("ready 1\n");
  fflush(stdout);
  for (v.step = 0; !stop_flag; v.step++) {
    dds_write(wr, &v);
    dds_sleepfor(DDS_MSECS(10));
  }
  return 0;
}

/* with the logger's identity: follow the run (granted), try to command it (not granted) */
static int writer(dds_entity_t pp, const char *run_id)
{
  peer_seen s;
  dds_entity_t t_status = dds_create_topic(pp, &hexsim_RunStatus_desc, "hexsim_RunStatus", NULL, NULL);
  dds_entity_t rd_status = t_status < 0 ? t_status : part_reader(pp, t_status, run_id);
  dds_entity_t t_cmd = dds_create_topic(pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand", NULL, NULL);
  dds_entity_t wr_cmd = t_cmd < 0 ? 0 : part_writer(pp, t_cmd, run_id);
  memset(&s, 0, sizeof s);
  if (rd_status < 0) {
    fprintf(stderr, "sec_peer: the RunStatus reader the logger's grant allows: %s\n", dds_strretcode(rd_status));
    return 1;
  }
  printf("cmd_topic %s\ncmd_writer %s\nready 1\n", t_cmd < 0 ? dds_strretcode(t_cmd) : "ok",
         wr_cmd < 0 ? dds_strretcode(wr_cmd) : wr_cmd == 0 ? "none (no topic)" : "ok");
  fflush(stdout);
  for (long long k = 0; !stop_flag; k++) {
    if (wr_cmd > 0) {
      hexsim_ActuatorCommand c;
      forge(run_id, k, &c);
      if (dds_write(wr_cmd, &c) < 0) s.write_errors++; else s.written++;
    }
    note_matches(wr_cmd, 0, rd_status, &s);
    take_all(0, rd_status, run_id, &s);
    dds_sleepfor(DDS_MSECS(10));
  }
  report(&s);
  return 0;
}

/* the topics of the run the logger's identity must not write, with their types */
static const struct { const char *name; const dds_topic_descriptor_t *desc; } forged_kinds[] = {
  {"hexsim_StepAck_plant", &hexsim_StepAck_desc}, {"hexsim_StepAck_arm", &hexsim_StepAck_desc},
  {"hexsim_StepAck_controller", &hexsim_StepAck_desc}, {"hexsim_RunParams", &hexsim_RunParams_desc},
  {"hexsim_RunStatus", &hexsim_RunStatus_desc}, {"hexsim_StepGrant", &hexsim_StepGrant_desc},
  {"hexsim_VehicleState", &hexsim_VehicleState_desc},
  {"hexsim_ActuatorCommand", &hexsim_ActuatorCommand_desc},
  {"hexsim_PlantRecords", &hexsim_PlantRecords_desc},
  {"hexsim_ArmMotion", &hexsim_ArmMotion_desc}, {"hexsim_ArmStates", &hexsim_ArmStates_desc},
};

/* the launch's partition hexsim.RUN_ID.INSTANCE from the run's RunParams (the logger's grant
 * allows reading them) into part; 0, or -1 if none came within 20 s */
static int launch_partition(dds_entity_t pp, const char *run_id, char *part, size_t len)
{
  char run_part[80];
  snprintf(run_part, sizeof run_part, "hexsim.%s", run_id);
  dds_entity_t t = dds_create_topic(pp, &hexsim_RunParams_desc, "hexsim_RunParams", NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_partition1(q, run_part);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_entity_t sub = t < 0 ? t : dds_create_subscriber(pp, q, NULL);
  dds_entity_t rd = sub < 0 ? sub : dds_create_reader(sub, t, q, NULL);
  dds_delete_qos(q);
  for (int i = 0; rd > 0 && i < 2000 && !stop_flag; i++) {
    void *ptr[1] = {NULL};
    dds_sample_info_t info;
    if (dds_take(rd, ptr, &info, 1, 1) > 0) {
      const hexsim_RunParams *rp = ptr[0];
      int ok = info.valid_data && strcmp(rp->run_id, run_id) == 0 && rp->instance != 0;
      if (ok)
        snprintf(part, len, "hexsim.%s.%016llx", run_id, (unsigned long long)rp->instance);
      dds_return_loan(rd, ptr, 1);
      if (ok)
        return 0;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  return -1;
}

/* a writer of topic tp in partition part, with the QoS of the run's state topics (reliable,
 * transient-local, a 2 s lease: what the clock's StepAck readers ask for) */
static dds_entity_t writer_in(dds_entity_t pp, dds_entity_t tp, const char *part)
{
  dds_qos_t *q = dds_create_qos();
  dds_qset_partition1(q, part);
  dds_entity_t pub = dds_create_publisher(pp, q, NULL);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  dds_entity_t wr = pub < 0 ? pub : dds_create_writer(pub, tp, q, NULL);
  dds_delete_qos(q);
  return wr;
}

/* with the logger's identity, in the launch's partition: every other identity's topic, then
 * forged acknowledgements */
static int forger(dds_entity_t pp, const char *run_id)
{
  static const char *const names[] = {"plant", "arm", "controller", "logger"};
  long written = 0, errors = 0;
  char part[128];
  if (launch_partition(pp, run_id, part, sizeof part) < 0) {
    fprintf(stderr, "sec_peer: no RunParams of run %s\n", run_id);
    return 1;
  }
  for (size_t i = 0; i < sizeof forged_kinds / sizeof forged_kinds[0]; i++) {
    dds_entity_t t = dds_create_topic(pp, forged_kinds[i].desc, forged_kinds[i].name, NULL, NULL);
    dds_entity_t w = t < 0 ? t : writer_in(pp, t, part);
    if (w < 0)
      printf("refused %s %s\n", forged_kinds[i].name, dds_strretcode(w));
    else
      printf("granted %s\n", forged_kinds[i].name);
  }
  dds_entity_t t_ack = dds_create_topic(pp, &hexsim_StepAck_desc, "hexsim_StepAck_logger", NULL, NULL);
  dds_entity_t wr = t_ack < 0 ? t_ack : writer_in(pp, t_ack, part);
  if (wr < 0) {
    fprintf(stderr, "sec_peer: the logger's own StepAck writer: %s\n", dds_strretcode(wr));
    return 1;
  }
  printf("ready 1\n");
  fflush(stdout);
  while (!stop_flag) {
    for (int i = 0; i < 4; i++) {
      hexsim_StepAck a;
      memset(&a, 0, sizeof a);
      snprintf(a.run_id, sizeof a.run_id, "%s", run_id);
      snprintf(a.participant, sizeof a.participant, "%s", names[i]);
      a.step = 19999;
      if (dds_write(wr, &a) < 0) errors++; else written++;
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  printf("written %ld\nwrite_errors %ld\n", written, errors);
  return 0;
}

int main(int argc, char **argv)
{
  struct sigaction sa;
  dds_entity_t pp;
  int rc;
  if (argc != 3 || (strcmp(argv[1], "intruder") && strcmp(argv[1], "listener") &&
                    strcmp(argv[1], "beacon") && strcmp(argv[1], "writer") &&
                    strcmp(argv[1], "forger"))) {
    fprintf(stderr, "usage: sec_peer intruder|listener|beacon|writer|forger RUN_ID\n");
    return 2;
  }
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  setvbuf(stdout, NULL, _IOLBF, 0);
  if ((pp = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL)) < 0) {
    fprintf(stderr, "sec_peer: participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  rc = strcmp(argv[1], "intruder") == 0 ? intruder(pp, argv[2], 1)
     : strcmp(argv[1], "listener") == 0 ? intruder(pp, argv[2], 0)
     : strcmp(argv[1], "beacon") == 0   ? beacon(pp, argv[2])
     : strcmp(argv[1], "forger") == 0   ? forger(pp, argv[2])
                                        : writer(pp, argv[2]);
  /* the whole library, threads included, before exit (OpenSSL's exit handler races them) */
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return rc;
}
