/* svc_peer: a gating participant's side of the step protocol (docs/protocol.md): run
 * parameters, grants, batched acknowledgements, run status, the start-up match barrier and a
 * bounded main loop.
 *
 * The struct holds what a service reads of the run (its parameters, the grant, its own
 * progress); the protocol's bookkeeping (endpoints, lock, acknowledgement and status state,
 * verdict counts) is private to svc_peer.c and reached through the functions below.
 */
#ifndef SVC_PEER_H
#define SVC_PEER_H

#include <stdint.h>
#include "hx_scenario.h"
#include "hx_validate.h"
#include "svc_dds.h"

#define SVC_MAX_PEERS 8        /* = hexsim_MAX_PARTICIPANTS */

/* what a service waits for before it says "ready": an endpoint and the peers it must match */
typedef struct {
  dds_entity_t entity;      /* reader or writer */
  int is_writer;            /* 1: count matched readers; 0: count matched writers */
  const char *roles[4];     /* peers on the other side (NULL-terminated); only those in the run count */
  const char *what;         /* topic, for messages */
} svc_match;

/* the service's step function: do every step it can now (called with the peer's lock held) */
typedef void (*svc_pump_fn)(void *svc);

/* the protocol's bookkeeping, private to svc_peer.c */
typedef struct svc_peer_books svc_peer_books;

/* the fields are set by svc_peer_* only; a service reads them with the lock held */
typedef struct {
  const svc_args *args;       /* the command line */
  const char *name;           /* participant name in the run ("plant", ...) */
  dds_entity_t pp;            /* participant */
  hx_scenario sc;             /* the run's scenario, from RunParams */
  int64_t steps;              /* N */
  double dt;                  /* s, base step */
  int window;                 /* W */
  int ack_every;              /* steps between acknowledgements */
  int64_t grant;              /* highest step granted, -1 = none (only with SVC_PEER_GRANTS) */
  int64_t done;               /* every step <= done is finished by this service */
  svc_peer_books *books;      /* the rest of the protocol's state (svc_peer.c) */
} svc_peer;

/* the StepAck topic of a participant, "hexsim_StepAck_<participant>": each has its own, so that
 * under DDS Security only its identity may write it (docs/security.md) */
void svc_ack_topic(const char *participant, char *buf, size_t len);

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
/* count a verdict r on a sample of topic at step among this service's (and, if `waited`, among
 * the rejections behind what it waits for: data, not run control), logged; 1 if accepted (lock
 * held) */
int svc_peer_count(svc_peer *p, const char *topic, int64_t step, hx_val_reason r, int waited);
/* 1 if samples this service took since its last step done were rejected (lock held) */
int svc_peer_rejected_since_done(const svc_peer *p);
/* the abort reason seen or made, "" while there is none (lock held) */
const char *svc_peer_reason(const svc_peer *p);
/* s, the run's time: as the clock last reported it, else since this service's first step done,
 * 0 before (lock held) */
double svc_peer_run_time(const svc_peer *p);
/* every service's verdicts as this one knows them: the run's participants in their order (this
 * service's own counts as they are now, the others' as RunStatus last said), then the clock
 * ("clock"), into names[] and counts[]; at most max entries, the clock's always among them;
 * returns how many (lock held) */
int svc_peer_verdicts(const svc_peer *p, const char **names, hx_val_counts *counts, int max);
/* the exit code after a start-up step failed: aborted (2) if the clock aborted the run or went
 * away meanwhile, interrupted (3) after a signal, else a setup error (1) */
int svc_peer_exit_setup(svc_peer *p);
/* main loop until the run ends (it also calls the pump about every 100 ms); returns the exit code */
int svc_peer_run(svc_peer *p);
/* delete everything (participant cascade); after a failure, first wait (bounded) until the
 * clock has the StepAck that says why, so that the run aborts with that reason at once */
void svc_peer_fini(svc_peer *p);

#endif
