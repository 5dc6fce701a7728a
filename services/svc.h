/* svc: the layer every co-simulation service shares, over Cyclone DDS.
 *
 * - svc_args: the common command line (--run-id, --domain, --dds-config, --secure, ...).
 * - svc_dds: one check pattern for DDS calls, the domain configuration, the
 *   QoS of each topic class (docs/topics.md), topics, readers and writers.
 * - svc_peer: a gating participant's side of the step protocol
 *   (docs/protocol.md): run parameters, grants, batched acknowledgements,
 *   run status, the start-up match barrier and a bounded main loop.
 * - svc_msg: copies between the IDL samples and the plain C payloads of
 *   common/sim/hx_msg.h, which the participants' step logic in common/ works on.
 * - svc_val: every sample taken checked (common/sim/hx_validate), its writer
 *   pinned, rejections counted and logged (docs/protocol.md, Validation).
 *
 * A service is a thin adapter: it takes samples, validates them (svc_val),
 * calls its participant's functions in common/ (hx_plantsim, hx_armsim,
 * hx_ctl, hx_records) and writes what they return.
 *
 * All the state of a service sits in its own context struct, handed to the
 * Cyclone listeners by argument; the only global is the signal flag. Step
 * work runs in the listeners (on Cyclone's receive thread) under the peer's
 * lock; the main thread only waits, watches the clock and handles signals.
 */
#ifndef SVC_H
#define SVC_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <dds/dds.h>
#include "hexsim.h"
#include "hx_metrics.h"
#include "hx_msg.h"
#include "hx_scenario.h"
#include "hx_validate.h"

#define SVC_RING 1024          /* per-step ring buffers; the window is at most SVC_RING / 2 */
#define SVC_WINDOW_MAX (SVC_RING / 2)
#define SVC_TAKE_MAX 16        /* samples taken per dds_take in a listener */
#define SVC_MAX_SETS 64        /* --set options */
#define SVC_MAX_PEERS 8        /* = hexsim_MAX_PARTICIPANTS */
#define SVC_LINGER 2           /* s, how long a failed service waits for the clock to get its reason */
#define SVC_LEAVE_MS 500       /* ms, how long a leaving service waits for the clock to see it go */
#define SVC_NOTE_AGE 0.25      /* s, stuck this long, a service tells the clock what it waits for */
#define SVC_REJECT_LOG 3       /* rejected samples of each reason logged in full; the rest are only counted */
#define SVC_TRIM_STEPS 10000   /* steps between two releases of free heap memory (svc_mem_trim) */

/* exit codes of every service */
enum { SVC_EXIT_OK = 0, SVC_EXIT_SETUP = 1, SVC_EXIT_ABORT = 2, SVC_EXIT_SIGNAL = 3 };

/* options a service accepts besides the common ones */
enum { SVC_OPT_SCENARIO = 1u, SVC_OPT_OUT = 2u, SVC_OPT_CLOCK = 4u };

typedef struct {
  const char *prog;                 /* program name, for messages */
  char run_id[64];                  /* run id: [A-Za-z0-9_.-], 1..63 characters */
  int domain;                       /* DDS domain id */
  const char *dds_config;           /* --dds-config file, or NULL */
  const char *secure;               /* --secure DIR (a `hexsim security init` set), or NULL */
  const char *scenario;             /* --scenario file (clock), or NULL */
  const char *sets[SVC_MAX_SETS];   /* --set KEY=VALUE (clock) */
  int nsets;                        /* number of sets */
  const char *out_dir;              /* --out directory (logger) */
  int window;                       /* W, steps granted ahead (clock) */
  int ack_every;                    /* steps between acknowledgements, 0 = W/2 (clock) */
  double deadline;                  /* s, step deadline: no progress this long aborts (clock) */
  double startup_timeout;           /* s, bound of every start-up wait */
  double timeout;                   /* s, a service gives up after this long without progress (clock) */
  const char *participants;         /* comma-separated gating participants (clock) */
  int quiet;                        /* 1: no progress lines */
} svc_args;

/* parse the command line; returns 0 to run, 1 after --help (exit 0), -1 after an error message */
int svc_args_parse(svc_args *a, int argc, char **argv, unsigned which, const char *what);

/* install SIGINT/SIGTERM handlers that set the stop flag */
void svc_signals_install(void);
/* 1 once SIGINT or SIGTERM arrived */
int svc_stopping(void);
/* monotonic time, s */
double svc_now(void);
/* print "prog: message" to stderr */
void svc_log(const char *prog, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- svc_dds ---- */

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
/* reader in the run's partition; listener may be NULL */
dds_entity_t svc_reader(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        const dds_listener_t *listener);
/* writer in the run's partition; a stream writer keeps the last `depth` samples (SVC_DEPTH) */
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
/* take up to max samples into buf (elements of elem_size bytes, fixed-size types only) */
int svc_take(dds_entity_t rd, void *buf, size_t elem_size, int max, dds_sample_info_t *info);
/* take up to SVC_TAKE_MAX samples on loan into ptr (types with sequences); hand them back with
 * dds_return_loan(rd, ptr, n) */
int svc_take_loan(dds_entity_t rd, void **ptr, dds_sample_info_t *info);

/* ---- svc_mem ---- */

/* at step `step`, release the heap's free pages to the system if SVC_TRIM_STEPS have passed since
 * *trimmed (the step of the last release, updated; start it at 0) */
void svc_mem_trim(int64_t step, int64_t *trimmed);

/* ---- svc_peer ---- */

/* the one writer a reader follows, the writer of the first sample it accepted: samples of any
 * other are rejected (HX_VAL_SOURCE). Pinned by the first valid sample, not by the match at
 * "ready": the start-up barrier counts matches, and a stranger's endpoint counts too */
typedef struct {
  dds_instance_handle_t writer;  /* its publication handle; 0 until known */
} svc_pin;

/* what a service waits for before it says "ready": an endpoint and the peers it must match */
typedef struct {
  dds_entity_t entity;      /* reader or writer */
  int is_writer;            /* 1: count matched readers; 0: count matched writers */
  const char *roles[4];     /* peers on the other side (NULL-terminated); only those in the run count */
  const char *what;         /* topic, for messages */
} svc_match;

typedef struct svc_peer svc_peer;
/* the service's step function: do every step it can now (called with the peer's lock held) */
typedef void (*svc_pump_fn)(void *svc);

struct svc_peer {
  const svc_args *args;       /* the command line */
  const char *name;           /* participant name in the run ("plant", ...) */
  dds_entity_t pp;            /* participant */
  dds_entity_t rd_params;     /* RunParams reader */
  dds_entity_t rd_status;     /* RunStatus reader */
  dds_entity_t rd_grant;      /* StepGrant reader (0 unless SVC_PEER_GRANTS) */
  dds_entity_t wr_ack;        /* StepAck writer */
  dds_entity_t ws;            /* waitset of the main loop */
  dds_entity_t guard;         /* wakes the main loop */
  pthread_mutex_t lock;       /* guards everything below and the service's own state */
  svc_pump_fn pump;           /* the service's step function */
  void *svc;                  /* its context */

  hx_scenario sc;             /* the run's scenario, from RunParams */
  int64_t steps;              /* N */
  double dt;                  /* s, base step */
  int window;                 /* W */
  int ack_every;              /* steps between acknowledgements */
  double timeout;             /* s, without progress before giving up */
  int n_peers;                /* gating participants in the run */
  char peers[SVC_MAX_PEERS][32]; /* their names */

  int reads_grants;           /* 1: SVC_PEER_GRANTS */
  int64_t grant;              /* highest step granted, -1 = none (only with SVC_PEER_GRANTS) */
  int64_t done;               /* every step <= done is finished by this service */
  int64_t acked;              /* last step acknowledged (-2 before "ready") */
  int state;                  /* hexsim_RunState as last seen */
  char reason[256];           /* abort reason seen or made */
  int failed;                 /* 1: this service gave up (reason says why) */
  int clock_gone;             /* 1: the clock's writers left or lost liveliness */
  int was_ready;              /* 1 once this service acknowledged "ready" */
  int finished;               /* 1: this service has done every step */
  double last_progress;       /* monotonic s of the last step done or grant seen */
  double t_first;             /* monotonic s of the first step done, 0 before */
  double wall_time;           /* s, run time as the clock last reported it */
  int64_t run_step;           /* steps every participant has acknowledged, as RunStatus last said */
  char note[32];              /* whom this service waits for now ("" = nobody): svc_peer_wait */
  char note_sent[32];         /* the waiting_on of the last StepAck written */
  double t_step;              /* monotonic s of the last step done (or "ready") */

  hx_val_counts val;          /* verdicts on every sample this service took */
  hx_val_counts val_wait;     /* the rejections among them since the last step done */
  char wait_topic[32];        /* topic of the sample it waits for ("" = none): svc_peer_wait_for */
  int64_t wait_step;          /* the step of that sample */
  char detail_sent[128];      /* the detail of the last StepAck written */
  svc_pin pin_grant;          /* the clock's StepGrant writer, once heard */
  svc_pin pin_status;         /* the clock's RunStatus writer, once heard */
  uint64_t run_rejected[SVC_MAX_PEERS][HX_VAL_N]; /* each participant's counts (peers[] order), as
                                                    * RunStatus last said */
  uint64_t clock_rejected[HX_VAL_N]; /* the clock's counts, as RunStatus last said */
};

/* svc_peer_init flags */
enum {
  SVC_PEER_GRANTS = 1u   /* the service reads StepGrant: it starts steps on its own (plant, arm);
                          * without it, a service works only on the data it gets, which already
                          * follows the grant (controller, logger), and the clock sends it nothing */
};

/* participant, run-control endpoints and listeners; exits on DDS setup errors */
void svc_peer_init(svc_peer *p, const svc_args *a, const char *name, unsigned flags,
                   svc_pump_fn pump, void *svc);
/* wait (bounded) for the run parameters and load their scenario; 0, or -1 with a message */
int svc_peer_params(svc_peer *p);
/* 1 if `role` takes part in the run */
int svc_peer_has(const svc_peer *p, const char *role);
/* wait (bounded) until every endpoint matched its peers, then acknowledge "ready"; 0 or -1 */
int svc_peer_ready(svc_peer *p, const svc_match *m, int n);
/* lock / unlock the peer (and so the service's state) */
void svc_peer_lock(svc_peer *p);
void svc_peer_unlock(svc_peer *p);
/* record that every step <= k is done, acknowledge when due (lock held) */
void svc_peer_done(svc_peer *p, int64_t k);
/* note whom the service waits for: the role whose input is missing, NULL or "" = nobody (the
 * clock, or nothing to wait for). Cleared by svc_peer_done; the main loop tells the clock once
 * the service has been stuck for SVC_NOTE_AGE (lock held) */
void svc_peer_wait(svc_peer *p, const char *role);
/* svc_peer_wait, and the sample missing: its topic and step, so that a stuck service whose
 * samples were rejected says "step K: no valid TOPIC (2 rejected: ...)" (lock held) */
void svc_peer_wait_for(svc_peer *p, const char *role, const char *topic, int64_t step);
/* give up: say why to the clock and stop (lock held) */
void svc_peer_fail(svc_peer *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* 1 while the run goes on (not completed, aborted or failed) (lock held) */
int svc_peer_live(const svc_peer *p);
/* the exit code after a start-up step failed: aborted (2) if the clock aborted the run or went
 * away meanwhile, interrupted (3) after a signal, else a setup error (1) */
int svc_peer_exit_setup(svc_peer *p);
/* main loop until the run ends (it also calls the pump about every 100 ms); returns the exit code */
int svc_peer_run(svc_peer *p);
/* delete everything (participant cascade); after a failure, first wait (bounded) until the
 * clock has the StepAck that says why, so that the run aborts with that reason at once */
void svc_peer_fini(svc_peer *p);

/* ---- svc_val ---- */

/* count a verdict on a sample of topic at step in all (and a rejection in wait, if not NULL); a
 * rejection is logged, the first SVC_REJECT_LOG of each reason in full; 1 if accepted */
int svc_val_verdict(const char *prog, hx_val_counts *all, hx_val_counts *wait, const char *topic,
                    int64_t step, hx_val_reason r);
/* log the totals of c ("samples taken: ..."), if anything was rejected */
void svc_val_report(const char *prog, const hx_val_counts *c);
/* HX_VAL_OK if the sample comes from the pinned writer (or none is pinned yet), else HX_VAL_SOURCE */
hx_val_reason svc_pin_check(const svc_pin *pin, const dds_sample_info_t *info);
/* 1 if a sample (valid or not) surely comes from another writer than the pinned one: an instance
 * state change with no writer named is not a stranger's */
int svc_pin_stranger(const svc_pin *pin, const dds_sample_info_t *info);
/* the verdict r on a sample of topic at step, if r is HX_VAL_OK checked last against its writer
 * (pin, or NULL); counted in the peer's counts (and, if `waited`, among the rejections behind
 * what the service waits for: data, not run control) and logged; an accepted sample pins its
 * writer if none was; 1 if accepted (lock held) */
int svc_peer_verdict(svc_peer *p, svc_pin *pin, const dds_sample_info_t *info, const char *topic,
                     int64_t step, hx_val_reason r, int waited);

/* The svc_take_* functions check one sample in this order: run id, its numbers (finite, within
 * the scenario's limits), its step (expect: the step wanted next; last: the last one taken),
 * its writer (pin: rejected if another writer's; an accepted sample pins its writer if none
 * was). They copy it out (into out[0..*n-1] for batches), count the verdict and return 1 if
 * it is accepted, 0 if not; nothing of a rejected sample may be used (lock held). */

/* a VehicleState */
int svc_take_vehicle(svc_peer *p, svc_pin *pin, const hexsim_VehicleState *s,
                     const dds_sample_info_t *info, int64_t expect, int64_t last, hx_vehicle_msg *st);
/* an ActuatorCommand */
int svc_take_cmd(svc_peer *p, svc_pin *pin, const hexsim_ActuatorCommand *s,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_cmd_msg *cmd);
/* an ArmMotion batch: steps expect.. in order; out holds MAX_BATCH */
int svc_take_motion(svc_peer *p, svc_pin *pin, const hexsim_ArmMotion *b,
                    const dds_sample_info_t *info, int64_t expect, hx_arm_motion *out, uint32_t *n);
/* a PlantRecords batch: the record steps from expect on (hx_msg_record_next); out holds MAX_BATCH */
int svc_take_records(svc_peer *p, svc_pin *pin, const hexsim_PlantRecords *b,
                     const dds_sample_info_t *info, int64_t expect, int64_t last,
                     hx_plant_record *out, uint32_t *n);
/* an ArmStates batch: the arm steps from expect on (hx_msg_arm_next); out holds MAX_BATCH */
int svc_take_arm(svc_peer *p, svc_pin *pin, const hexsim_ArmStates *b,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_arm_msg *out,
                 uint32_t *n);

/* ---- svc_msg ---- */

/* VehicleState sample of run run_id from a state */
void svc_vehicle_to(const char *run_id, const hx_vehicle_msg *m, hexsim_VehicleState *s);
/* state from a VehicleState sample */
void svc_vehicle_from(const hexsim_VehicleState *s, hx_vehicle_msg *m);
/* ActuatorCommand sample from a command */
void svc_cmd_to(const char *run_id, const hx_cmd_msg *m, hexsim_ActuatorCommand *s);
/* command from an ActuatorCommand sample */
void svc_cmd_from(const hexsim_ActuatorCommand *s, hx_cmd_msg *m);
/* PlantRecord (an element of PlantRecords) from a plant record; run_id goes into its state and command */
void svc_record_to(const char *run_id, const hx_plant_record *m, hexsim_PlantRecord *s);
/* plant record from a PlantRecord element */
void svc_record_from(const hexsim_PlantRecord *s, hx_plant_record *m);
/* MassProps (IDL) from mass properties */
void svc_mp_to(const hx_massprops *m, hexsim_MassProps *s);
/* mass properties from MassProps (IDL) */
void svc_mp_from(const hexsim_MassProps *s, hx_massprops *m);
/* JointMotion (an element of ArmMotion) from a step's joint motion */
void svc_motion_to(const hx_arm_motion *m, hexsim_JointMotion *s);
/* a step's joint motion from a JointMotion element */
void svc_motion_from(const hexsim_JointMotion *s, hx_arm_motion *m);
/* ArmState (an element of ArmStates) from an arm record */
void svc_arm_to(const hx_arm_msg *m, hexsim_ArmState *s);
/* arm record from an ArmState element */
void svc_arm_from(const hexsim_ArmState *s, hx_arm_msg *m);

#endif
