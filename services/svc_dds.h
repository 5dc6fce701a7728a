/* svc_dds: one check pattern for DDS calls, the domain configuration (plain or secured), the
 * QoS of each topic class (docs/topics.md), topics, readers and writers in the run's
 * partition, and taking samples. */
#ifndef SVC_DDS_H
#define SVC_DDS_H

#include <stddef.h>
#include <dds/dds.h>
#include "svc_args.h"

#define SVC_TAKE_MAX 16        /* samples taken per dds_take in a listener */

/* the check pattern: a negative DDS return code is fatal at setup, naming the call */
#define SVC_CHECK(prog, rc, what) svc_check_rc((prog), (rc), (what), __FILE__, __LINE__)
/* exit with a message naming the call and dds_strretcode if rc < 0; returns rc otherwise */
dds_entity_t svc_check_rc(const char *prog, dds_entity_t rc, const char *what, const char *file,
                          int line);

/* topic classes: which QoS a topic gets (docs/topics.md) */
typedef enum {
  SVC_QOS_STATE,    /* durable state: reliable, transient-local, keep-last 1 per instance */
  SVC_QOS_STREAM    /* per-step data: reliable, volatile, keep-all */
} svc_qos_class;

/* exit with SVC_EXIT_SETUP after a fatal setup error (stdio flushed, no exit handlers) */
void svc_exit_setup(void) __attribute__((noreturn));
/* delete a participant of svc_participant and its domain, so that no DDS thread outlives it */
void svc_participant_delete(dds_entity_t pp);
/* the participant of a service on its domain with the chosen configuration; with --secure, that
 * of identity `role` (DIR/<role>.xml: clock, plant, arm, controller, logger, launcher) */
dds_entity_t svc_participant(const svc_args *a, const char *role);
/* topic of the given type and class */
dds_entity_t svc_topic(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                       const char *name, svc_qos_class cls);
/* the user data of the endpoints of a participant speaking for `role`: SVC_ROLE_TAG + role */
#define SVC_ROLE_TAG "hexsim:"
/* the role's tag ("hexsim:plant") into buf */
void svc_role_tag(const char *role, char *buf, size_t len);
/* reader in the run's partition, tagged with a->role if set; listener may be NULL */
dds_entity_t svc_reader(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        const dds_listener_t *listener);
/* writer in the run's partition, tagged with a->role if set; a stream writer keeps the last `depth` samples (SVC_DEPTH) */
dds_entity_t svc_writer(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        int depth);
/* reader of topic `name` (type desc, class cls) in the run's partition, calling fn(reader, arg)
 * when data arrive (fn NULL: no listener) */
dds_entity_t svc_reader_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, dds_on_data_available_fn fn,
                           void *arg);
/* writer of topic `name` (type desc, class cls) in the run's partition, depth as svc_writer */
dds_entity_t svc_writer_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, int depth);
/* history depth of a stream writer in a run of window W: more than a reader can ever lag */
#define SVC_DEPTH(window) ((window) + 8)
/* listener calling fn(reader, arg) on data available (caller deletes it) */
dds_listener_t *svc_data_listener(dds_on_data_available_fn fn, void *arg);
/* take up to max samples into buf (elements of elem_size bytes, fixed-size types only). A
 * listener may stop once a take returned fewer than max: Cyclone calls a reader's data-available
 * listener once for every sample it stores, after storing it, and one call at a time, so a
 * sample stored after that take calls the listener again */
int svc_take(dds_entity_t rd, void *buf, size_t elem_size, int max, dds_sample_info_t *info);
/* take up to SVC_TAKE_MAX samples on loan into ptr (types with sequences); hand them back with
 * dds_return_loan(rd, ptr, n) */
int svc_take_loan(dds_entity_t rd, void **ptr, dds_sample_info_t *info);

#endif
