/* lurker: a passive extra reader in every hexsim run of a domain, for startup-stall.sh and
 * tests/bench/startup.
 *
 *   lurker [--domain N] [--dds-config FILE] [--writers] --run-id PREFIX
 *
 * Readers (reliable and best-effort, volatile) of every stream topic, in the partitions of
 * every run whose id starts with PREFIX, every launch of it ("hexsim.PREFIX*"): it matches each service's stream writers before the run's
 * own readers do, as a monitoring tool would. It writes nothing. It prints "ready" once its
 * readers exist and then takes (and counts) what comes until SIGTERM or SIGINT, printing
 * "samples N" at exit. A start-up barrier that counted its readers as the run's peers would
 * declare a writer ready before the real peer's reader had matched, and the sample written
 * then would be lost (a step-0 stall).
 *
 * With --writers it also has a writer (reliable, volatile) of every stream topic, as a bridge or
 * a replay tool has, and never writes to it: it matches each service's stream readers too, so
 * that a barrier counting matches has both sides of an endpoint pair "matched" with no peer.
 */
#include <stdio.h>
#include <string.h>

#include "hexsim.h"
#include "svc_dds.h"

/* QoS with the partitions of every run of the prefix, every launch of it */
static dds_qos_t *lurk_partition(const svc_args *a)
{
  dds_qos_t *pq = dds_create_qos();
  char part[96];
  snprintf(part, sizeof(part), "hexsim.%s*", a->run_id);
  dds_qset_partition1(pq, part);
  return pq;
}

/* a reader of topic name in the partitions of every run of the prefix; reliable or best-effort */
static dds_entity_t lurk_reader(const svc_args *a, dds_entity_t pp,
                                const dds_topic_descriptor_t *desc, const char *name, int reliable)
{
  dds_qos_t *pq = lurk_partition(a), *q = dds_create_qos();
  dds_entity_t sub, tp, rd;
  sub = SVC_CHECK(a->prog, dds_create_subscriber(pp, pq, NULL), "dds_create_subscriber");
  tp = svc_topic(a, pp, desc, name, SVC_QOS_STREAM);
  if (reliable)
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  else
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  rd = SVC_CHECK(a->prog, dds_create_reader(sub, tp, q, NULL), name);
  dds_delete_qos(pq);
  dds_delete_qos(q);
  return rd;
}

/* a writer of topic name in the partitions of every run of the prefix (reliable), never written */
static void lurk_writer(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                        const char *name)
{
  dds_qos_t *pq = lurk_partition(a), *q = dds_create_qos();
  dds_entity_t pub = SVC_CHECK(a->prog, dds_create_publisher(pp, pq, NULL), "dds_create_publisher");
  dds_entity_t tp = svc_topic(a, pp, desc, name, SVC_QOS_STREAM);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  SVC_CHECK(a->prog, dds_create_writer(pub, tp, q, NULL), name);
  dds_delete_qos(pq);
  dds_delete_qos(q);
}

/* take --writers out of argv (the rest are the common options); 1 if it was there */
static int lurk_writers_take(int *argc, char **argv)
{
  int out = 1, found = 0;
  for (int i = 1; i < *argc; i++) {
    if (strcmp(argv[i], "--writers") == 0)
      found = 1;
    else
      argv[out++] = argv[i];
  }
  *argc = out;
  return found;
}

int main(int argc, char **argv)
{
  svc_args a;
  const dds_topic_descriptor_t *desc[] = {&hexsim_VehicleState_desc, &hexsim_ActuatorCommand_desc,
                                          &hexsim_ArmMotion_desc, &hexsim_PlantRecords_desc,
                                          &hexsim_ArmStates_desc};
  const char *names[] = {"hexsim_VehicleState", "hexsim_ActuatorCommand", "hexsim_ArmMotion",
                         "hexsim_PlantRecords", "hexsim_ArmStates"};
  enum { N_TOPICS = sizeof(names) / sizeof(names[0]) };
  dds_entity_t rd[2 * N_TOPICS], pp;
  unsigned long long samples = 0;
  int writers = lurk_writers_take(&argc, argv);
  int r = svc_args_parse(&a, argc, argv, 0, "A passive reader of every stream topic of every run "
                         "(tests only); --writers: also a writer of each, never written.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  pp = svc_participant(&a, "lurker");
  for (int i = 0; i < N_TOPICS; i++) {
    rd[2 * i] = lurk_reader(&a, pp, desc[i], names[i], 1);
    rd[2 * i + 1] = lurk_reader(&a, pp, desc[i], names[i], 0);
    if (writers)
      lurk_writer(&a, pp, desc[i], names[i]);
  }
  printf("ready\n");
  fflush(stdout);
  while (!svc_stopping()) {
    dds_sleepfor(DDS_MSECS(50));
    for (int i = 0; i < 2 * N_TOPICS; i++) {
      void *ptr[16] = {NULL};
      dds_sample_info_t info[16];
      int n = dds_take(rd[i], ptr, info, 16, 16);
      if (n > 0) {
        samples += (unsigned long long)n;
        dds_return_loan(rd[i], ptr, n);
      }
    }
  }
  printf("samples %llu\n", samples);
  fflush(stdout);
  svc_participant_delete(pp);
  return SVC_EXIT_OK;
}
