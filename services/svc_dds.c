/* svc_dds: the DDS helpers every service shares: the check pattern, participants with their
 * configuration (plain or secured), the QoS of each topic class, topics, readers and writers. */
#include "svc_dds.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef SVC_DEFAULT_DDS_CONFIG
#error "SVC_DEFAULT_DDS_CONFIG must name the shipped Cyclone configuration"
#endif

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
  char *res, *abs;
  if (a->secure)
    return svc_secure_config(a, role);
  if (!file && env && *env)
    return strdup(env);
  if (!file)
    file = SVC_DEFAULT_DDS_CONFIG;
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
