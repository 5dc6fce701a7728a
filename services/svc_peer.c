/* svc_peer: a gating participant's side of the step protocol (docs/protocol.md). */
#include "svc_peer.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hexsim.h"
#include "svc_mem.h"
#include "svc_val.h"

#define SVC_LINGER 2           /* s, how long a failed service waits for the clock to get its reason */
#define SVC_LEAVE_MS 500       /* ms, how long a leaving service waits for the clock to see it go */
#define SVC_NOTE_AGE 0.25      /* s, stuck this long, a service tells the clock what it waits for */

/* the protocol's bookkeeping of a peer: endpoints, the lock, what was acknowledged and seen */
struct svc_peer_books {
  dds_entity_t rd_params;     /* RunParams reader */
  dds_entity_t rd_status;     /* RunStatus reader */
  dds_entity_t rd_grant;      /* StepGrant reader (0 unless SVC_PEER_GRANTS) */
  dds_entity_t wr_ack;        /* StepAck writer */
  dds_entity_t ws;            /* waitset of the main loop */
  dds_entity_t guard;         /* wakes the main loop */
  pthread_mutex_t lock;       /* guards the peer, these books and the service's own state */
  svc_args args;              /* the command line, with the launch's instance once known */
  svc_pump_fn pump;           /* the service's step function */
  void *svc;                  /* its context */

  double timeout;             /* s, without progress before giving up */
  int n_peers;                /* gating participants in the run */
  char peers[SVC_MAX_PEERS][32]; /* their names */

  int reads_grants;           /* 1: SVC_PEER_GRANTS */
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

void svc_ack_topic(const char *participant, char *buf, size_t len)
{
  snprintf(buf, len, "hexsim_StepAck_%s", participant);
}

/* wake the main loop */
static void svc_peer_wake(svc_peer *p)
{
  svc_peer_books *b = p->books;
  dds_set_guardcondition(b->guard, true);
}

/* why the service is stuck, if samples it took since its last step were rejected: "step K: no
 * valid TOPIC (2 rejected: 1 nonfinite, 1 range)", else "" (lock held) */
static void svc_peer_detail(const svc_peer *p, char *buf, size_t len)
{
  const svc_peer_books *b = p->books;
  char counts[64];
  buf[0] = 0;
  if (!b->wait_topic[0] || hx_val_rejected_total(&b->val_wait) == 0)
    return;
  hx_val_format(&b->val_wait, counts, sizeof(counts));
  snprintf(buf, len, "step %lld: no valid %.20s (%s)", (long long)b->wait_step, b->wait_topic, counts);
}

/* write one acknowledgement; the error text may be empty (lock held) */
static void svc_peer_ack(svc_peer *p, int64_t step, const char *error)
{
  svc_peer_books *b = p->books;
  hexsim_StepAck ack;
  dds_return_t rc;
  memset(&ack, 0, sizeof(ack));
  _Static_assert(sizeof(ack.rejected) == sizeof(b->val.rejected), "ValCounts = hx_val_counts");
  memcpy(ack.rejected, b->val.rejected, sizeof(ack.rejected));
  ack.rejected[HX_VAL_OK] = b->val.accepted;
  strcpy(ack.run_id, p->args->run_id);
  snprintf(ack.participant, sizeof(ack.participant), "%s", p->name);
  ack.step = step;
  snprintf(ack.error, sizeof(ack.error), "%s", error);
  /* a step acknowledged means progress: the note goes out only once the service is stuck */
  snprintf(ack.waiting_on, sizeof(ack.waiting_on), "%s", step == b->acked ? b->note : "");
  snprintf(b->note_sent, sizeof(b->note_sent), "%s", ack.waiting_on);
  if (step == b->acked)
    svc_peer_detail(p, ack.detail, sizeof(ack.detail));
  snprintf(b->detail_sent, sizeof(b->detail_sent), "%s", ack.detail);
  if ((rc = dds_write(b->wr_ack, &ack)) < 0 && !b->failed) {
    b->failed = 1;
    snprintf(b->reason, sizeof(b->reason), "writing StepAck: %s", dds_strretcode(-rc));
  }
  b->acked = step;
}

void svc_peer_lock(svc_peer *p)
{
  svc_peer_books *b = p->books;
  pthread_mutex_lock(&b->lock);
}

void svc_peer_unlock(svc_peer *p)
{
  svc_peer_books *b = p->books;
  pthread_mutex_unlock(&b->lock);
}

/* 1 once the run is over for this service before it even started: the clock aborted it or
 * went away (takes the lock) */
static int svc_peer_ended(svc_peer *p)
{
  svc_peer_books *b = p->books;
  int ended;
  svc_peer_lock(p);
  ended = b->state == hexsim_RUN_ABORTED || b->clock_gone;
  svc_peer_unlock(p);
  return ended;
}

int svc_peer_exit_setup(svc_peer *p)
{
  if (svc_stopping())
    return SVC_EXIT_SIGNAL;
  return svc_peer_ended(p) ? SVC_EXIT_ABORT : SVC_EXIT_SETUP;
}

int svc_peer_live(const svc_peer *p)
{
  const svc_peer_books *b = p->books;
  return !b->failed && b->state != hexsim_RUN_COMPLETED && b->state != hexsim_RUN_ABORTED;
}

int svc_peer_count(svc_peer *p, const char *topic, int64_t step, hx_val_reason r, int waited)
{
  svc_peer_books *b = p->books;
  return svc_val_verdict(p->args->prog, &b->val, waited ? &b->val_wait : NULL, topic, step, r);
}

int svc_peer_rejected_since_done(const svc_peer *p)
{
  return hx_val_rejected_total(&p->books->val_wait) > 0;
}

const char *svc_peer_reason(const svc_peer *p)
{
  return p->books->reason;
}

double svc_peer_run_time(const svc_peer *p)
{
  const svc_peer_books *b = p->books;
  return b->wall_time > 0 ? b->wall_time : (b->t_first > 0 ? svc_now() - b->t_first : 0);
}

/* counts as a StepAck or RunStatus carries them (accepted in slot HX_VAL_OK) into c */
static void svc_peer_counts_of(const uint64_t *v, hx_val_counts *c)
{
  c->accepted = v[HX_VAL_OK];
  memcpy(c->rejected, v, sizeof(c->rejected));
  c->rejected[HX_VAL_OK] = 0;
}

int svc_peer_verdicts(const svc_peer *p, const char **names, hx_val_counts *counts, int max)
{
  const svc_peer_books *b = p->books;
  int n = 0;
  for (int i = 0; i < b->n_peers && n < max - 1; i++, n++) {
    names[n] = b->peers[i];
    if (strcmp(b->peers[i], p->name) == 0)
      counts[n] = b->val;
    else
      svc_peer_counts_of(b->run_rejected[i], &counts[n]);
  }
  if (n < max) {
    names[n] = "clock";
    svc_peer_counts_of(b->clock_rejected, &counts[n++]);
  }
  return n;
}

void svc_peer_fail(svc_peer *p, const char *fmt, ...)
{
  svc_peer_books *b = p->books;
  va_list ap;
  if (b->failed)
    return;
  va_start(ap, fmt);
  vsnprintf(b->reason, sizeof(b->reason), fmt, ap);
  va_end(ap);
  svc_log(p->args->prog, "error: %s", b->reason);
  svc_peer_ack(p, p->done, b->reason);
  b->failed = 1;
  svc_peer_wake(p);
}

void svc_peer_wait(svc_peer *p, const char *role)
{
  svc_peer_wait_for(p, role, NULL, 0);
}

void svc_peer_wait_for(svc_peer *p, const char *role, const char *topic, int64_t step)
{
  svc_peer_books *b = p->books;
  snprintf(b->note, sizeof(b->note), "%s", role ? role : "");
  snprintf(b->wait_topic, sizeof(b->wait_topic), "%s", topic ? topic : "");
  b->wait_step = step;
}

void svc_peer_done(svc_peer *p, int64_t k)
{
  svc_peer_books *b = p->books;
  double now = svc_now();
  p->done = k;
  b->last_progress = now;
  b->t_step = now;
  b->note[0] = 0;
  b->wait_topic[0] = 0;
  memset(&b->val_wait, 0, sizeof(b->val_wait));
  if (b->t_first == 0)
    b->t_first = now;
  if (k >= p->steps - 1)
    b->finished = 1;
  /* after the clock was told whom this service waits for, the first progress clears it at once */
  if (k - b->acked >= p->ack_every || (b->reads_grants && k >= p->grant) || b->finished ||
      b->note_sent[0])
    svc_peer_ack(p, k, "");
}

/* stuck for SVC_NOTE_AGE and the note (or the rejections behind it) changed: republish the
 * acknowledgement (same step) with whom this service waits for and why, so that a step
 * deadline names the right one (lock held) */
static void svc_peer_note(svc_peer *p)
{
  svc_peer_books *b = p->books;
  char detail[128];
  svc_peer_detail(p, detail, sizeof(detail));
  if (b->acked < -1 || !svc_peer_live(p) || b->finished ||
      (strcmp(b->note, b->note_sent) == 0 && strcmp(detail, b->detail_sent) == 0) ||
      svc_now() - b->t_step < SVC_NOTE_AGE)
    return;
  svc_peer_ack(p, b->acked, "");
}

/* a sample that is not valid data on one of the clock's topics: the run fails as "the clock is
 * gone" if its instance of this run has no writer left, or it was disposed, not by a stranger
 * (deleting a writer disposes its instances, and so does Cyclone when its lease runs out). Before
 * the run starts, a writer that lost its liveliness may come back (a lease run out on a loaded
 * host while every process discovers every other): its return, a new writer, is accepted, and
 * the start-up bounds end a clock that does not come back (an abort says so first) (lock held) */
static void svc_peer_clock_left(svc_peer *p, const char *run_id, size_t cap, svc_pin *pin,
                                const dds_sample_info_t *info, const char *topic)
{
  svc_peer_books *b = p->books;
  if (info->instance_state == DDS_IST_ALIVE || !svc_peer_live(p) ||
      hx_validate_run_id(run_id, cap, p->args->run_id) != HX_VAL_OK)
    return;
  if (info->instance_state != DDS_IST_NOT_ALIVE_NO_WRITERS && svc_pin_stranger(pin, info))
    return;   /* disposed by a stranger: not the clock's doing */
  if (b->state == hexsim_RUN_WAITING) {
    pin->writer = 0;
    if (!p->args->quiet)
      svc_log(p->args->prog, "run %s: the clock's %s writer lost its DDS liveliness before the run "
              "started: waiting for it within the start-up bound", p->args->run_id, topic);
    return;
  }
  b->clock_gone = 1;
  svc_peer_fail(p, "the clock is gone (its %s writer left or lost liveliness)", topic);
}

/* call the service's pump once it is running (lock held) */
static void svc_peer_pump(svc_peer *p)
{
  svc_peer_books *b = p->books;
  if (b->acked >= -1 && svc_peer_live(p))
    b->pump(b->svc);
}

/* listener: the clock granted more steps */
static void svc_peer_on_grant(dds_entity_t rd, void *arg)
{
  svc_peer *p = arg;
  svc_peer_books *b = p->books;
  hexsim_StepGrant buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(p);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0) {
    for (int i = 0; i < n; i++) {
      hx_val_reason r;
      if (!info[i].valid_data) {
        svc_peer_clock_left(p, buf[i].run_id, sizeof(buf[i].run_id), &b->pin_grant, &info[i], "StepGrant");
        continue;
      }
      if (!svc_peer_live(p))
        continue;
      r = hx_validate_run_id(buf[i].run_id, sizeof(buf[i].run_id), p->args->run_id);
      if (r == HX_VAL_OK && (buf[i].step < -1 || buf[i].step >= p->steps))
        r = HX_VAL_RANGE;
      if (r == HX_VAL_OK && buf[i].step < p->grant)
        r = HX_VAL_STALE;   /* grants only grow */
      if (!svc_peer_verdict(p, &b->pin_grant, &info[i], "StepGrant", buf[i].step, r, 0))
        continue;
      if (buf[i].step > p->grant) {
        p->grant = buf[i].step;
        b->last_progress = svc_now();
      }
    }
  }
  svc_peer_pump(p);
  svc_peer_unlock(p);
}

/* listener: the run's status changed */
static void svc_peer_on_status(dds_entity_t rd, void *arg)
{
  svc_peer *p = arg;
  svc_peer_books *b = p->books;
  hexsim_RunStatus buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(p);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0) {
    for (int i = 0; i < n; i++) {
      hx_val_reason r;
      if (!info[i].valid_data) {
        svc_peer_clock_left(p, buf[i].run_id, sizeof(buf[i].run_id), &b->pin_status, &info[i], "RunStatus");
        continue;
      }
      if (!svc_peer_live(p))
        continue;
      r = hx_validate_run_id(buf[i].run_id, sizeof(buf[i].run_id), p->args->run_id);
      if (r == HX_VAL_OK && (buf[i].state < hexsim_RUN_WAITING || buf[i].state > hexsim_RUN_ABORTED ||
                             !memchr(buf[i].reason, 0, sizeof(buf[i].reason))))
        r = HX_VAL_RANGE;
      if (!svc_peer_verdict(p, &b->pin_status, &info[i], "RunStatus", buf[i].step, r, 0))
        continue;
      _Static_assert(sizeof(b->run_rejected) == sizeof(buf[i].rejected), "counts of every participant");
      memcpy(b->run_rejected, buf[i].rejected, sizeof(b->run_rejected));
      memcpy(b->clock_rejected, buf[i].clock_rejected, sizeof(b->clock_rejected));
      b->state = (int)buf[i].state;
      b->wall_time = buf[i].wall_time;
      /* the run moving on counts as progress: a service that reads no grants may have nothing
       * of its own to do for longer than the timeout (a long controller or log period) */
      if (buf[i].step > b->run_step) {
        b->run_step = buf[i].step;
        b->last_progress = svc_now();
      }
      if (b->state == hexsim_RUN_ABORTED)
        snprintf(b->reason, sizeof(b->reason), "%s", buf[i].reason);
      if (b->state == hexsim_RUN_COMPLETED || b->state == hexsim_RUN_ABORTED)
        svc_peer_wake(p);
    }
  }
  svc_peer_unlock(p);
}

/* the run-control topics and endpoints */
/* the run-control endpoints of this launch of the run, once RunParams named it (partition
 * hexsim.<run_id>.<instance>) */
static void svc_peer_endpoints(svc_peer *p)
{
  svc_peer_books *b = p->books;
  const svc_args *a = p->args;
  dds_entity_t t_status = svc_topic(a, p->pp, &hexsim_RunStatus_desc, "hexsim_RunStatus", SVC_QOS_STATE);
  char ack_topic[64];
  svc_ack_topic(p->name, ack_topic, sizeof(ack_topic));
  dds_entity_t t_ack = svc_topic(a, p->pp, &hexsim_StepAck_desc, ack_topic, SVC_QOS_STATE);
  dds_listener_t *l;
  l = svc_data_listener(svc_peer_on_status, p);
  b->rd_status = svc_reader(a, p->pp, t_status, SVC_QOS_STATE, l);
  dds_delete_listener(l);
  /* a topic only where it is read or written: under DDS Security a participant may create only
   * the topics its permissions grant (docs/security.md), and the controller and the logger have
   * no grant for StepGrant */
  if (b->reads_grants) {
    dds_entity_t t_grant = svc_topic(a, p->pp, &hexsim_StepGrant_desc, "hexsim_StepGrant", SVC_QOS_STATE);
    l = svc_data_listener(svc_peer_on_grant, p);
    b->rd_grant = svc_reader(a, p->pp, t_grant, SVC_QOS_STATE, l);
    dds_delete_listener(l);
  }
  b->wr_ack = svc_writer(a, p->pp, t_ack, SVC_QOS_STATE, 0);
}

void svc_peer_init(svc_peer *p, const svc_args *a, const char *name, unsigned flags,
                   svc_pump_fn pump, void *svc)
{
  svc_peer_books *b = calloc(1, sizeof(*b));
  if (!b) {
    svc_log(a->prog, "fatal: out of memory");
    svc_exit_setup();
  }
  memset(p, 0, sizeof(*p));
  p->books = b;
  b->args = *a;   /* the peer's own copy: svc_peer_params adds the launch's instance */
  b->args.instance = 0;
  b->args.role = name;   /* its endpoints say whose they are: svc_matched_role */
  p->args = &b->args;
  p->name = name;
  b->reads_grants = (flags & SVC_PEER_GRANTS) != 0;
  b->pump = pump;
  b->svc = svc;
  p->grant = -1;
  p->done = -1;
  b->acked = -2;
  p->steps = 1;
  p->ack_every = 1;
  b->state = hexsim_RUN_WAITING;
  b->timeout = a->timeout;
  pthread_mutex_init(&b->lock, NULL);
  p->pp = svc_participant(a, name);
  b->ws = SVC_CHECK(a->prog, dds_create_waitset(p->pp), "dds_create_waitset");
  b->guard = SVC_CHECK(a->prog, dds_create_guardcondition(p->pp), "dds_create_guardcondition");
  SVC_CHECK(a->prog, dds_waitset_attach(b->ws, b->guard, 0), "dds_waitset_attach");
  /* RunParams alone in hexsim.<run_id>: the rest once it names the launch (svc_peer_params) */
  b->rd_params = svc_reader_of(a, p->pp, &hexsim_RunParams_desc, "hexsim_RunParams", SVC_QOS_STATE,
                               NULL, NULL);
}

int svc_peer_has(const svc_peer *p, const char *role)
{
  const svc_peer_books *b = p->books;
  for (int i = 0; i < b->n_peers; i++)
    if (strcmp(b->peers[i], role) == 0)
      return 1;
  return 0;
}

/* copy the run parameters out of a sample; 0, or -1 with the reason in err */
static int svc_peer_take_params(svc_peer *p, const hexsim_RunParams *rp, char *err, size_t errlen)
{
  svc_peer_books *b = p->books;
  char why[512];
  if (rp->protocol != hexsim_PROTOCOL_VERSION) {
    snprintf(err, errlen, "RunParams speak protocol %d, this service %d", (int)rp->protocol,
             (int)hexsim_PROTOCOL_VERSION);
    return -1;
  }
  if (rp->steps < 1 || rp->window < 1 || rp->window > SVC_WINDOW_MAX || rp->ack_every < 1) {
    snprintf(err, errlen, "RunParams out of range (steps %lld, window %d, ack_every %d)",
             (long long)rp->steps, (int)rp->window, (int)rp->ack_every);
    return -1;
  }
  if (hx_scenario_load_string(rp->scenario, strlen(rp->scenario), "RunParams.scenario", &p->sc, why,
                              sizeof(why)) < 0) {
    snprintf(err, errlen, "the run's scenario does not load: %s", why);
    return -1;
  }
  if (p->sc.steps != rp->steps || p->sc.dt != rp->dt) {
    snprintf(err, errlen, "RunParams say %lld steps of %g s, their scenario %ld of %g s",
             (long long)rp->steps, rp->dt, p->sc.steps, p->sc.dt);
    return -1;
  }
  p->steps = rp->steps;
  p->dt = rp->dt;
  p->window = (int)rp->window;
  p->ack_every = (int)rp->ack_every;
  b->timeout = rp->timeout;
  b->n_peers = 0;
  for (uint32_t i = 0; i < rp->participants._length && i < SVC_MAX_PEERS; i++)
    snprintf(b->peers[b->n_peers++], sizeof(b->peers[0]), "%s", rp->participants._buffer[i]);
  return 0;
}

int svc_peer_params(svc_peer *p)
{
  svc_peer_books *b = p->books;
  const svc_args *a = p->args;
  dds_entity_t ws = SVC_CHECK(a->prog, dds_create_waitset(p->pp), "dds_create_waitset");
  dds_entity_t rc = SVC_CHECK(a->prog, dds_create_readcondition(b->rd_params, DDS_ANY_STATE),
                              "dds_create_readcondition");
  double t_begin = svc_now(), t_end = t_begin + a->startup_timeout;
  int res = -1, got = 0;
  SVC_CHECK(a->prog, dds_waitset_attach(ws, rc, 0), "dds_waitset_attach");
  while (!got && !svc_stopping() && !svc_peer_ended(p) && svc_now() < t_end) {
    void *ptr[1] = {NULL};
    dds_sample_info_t info;
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100));
    if (dds_take(b->rd_params, ptr, &info, 1, 1) > 0) {
      const hexsim_RunParams *rp = ptr[0];
      if (info.valid_data && strcmp(rp->run_id, a->run_id) == 0 && rp->instance != 0) {
        char err[640];
        got = 1;
        p->books->args.instance = rp->instance;
        svc_peer_endpoints(p);
        res = svc_peer_take_params(p, rp, err, sizeof(err));
        if (res < 0) {
          /* the clock is there and waits for us: tell it why at once, so that the run aborts
           * with this reason rather than at the start-up timeout */
          svc_peer_lock(p);
          svc_peer_fail(p, "%s", err);
          svc_peer_unlock(p);
        } else if (!a->quiet) {
          svc_log(a->prog, "run %s: scenario %s, %lld steps of %g s, window %d", a->run_id,
                  rp->scenario_name, (long long)rp->steps, rp->dt, (int)rp->window);
        }
      }
      dds_return_loan(b->rd_params, ptr, 1);
    }
  }
  if (!got && svc_peer_ended(p))
    svc_log(a->prog, "run %s aborted before it started: %s", a->run_id, b->reason);
  else if (!got)
    svc_log(a->prog, "fatal: %s: no run parameters for run \"%s\" on domain %d after %.1f s (is the clock running with --run-id %s?)",
            svc_stopping() ? "interrupted" : "start-up", a->run_id, a->domain, svc_now() - t_begin,
            a->run_id);
  dds_delete(ws);
  dds_delete(rc);
  return res;
}

/* endpoints an endpoint has matched, whoever they are */
static int svc_matched_any(const svc_match *m)
{
  if (m->is_writer) {
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(m->entity, &st) < 0 ? -1 : (int)st.current_count;
  } else {
    dds_subscription_matched_status_t st;
    return dds_get_subscription_matched_status(m->entity, &st) < 0 ? -1 : (int)st.current_count;
  }
}

#define SVC_MATCH_MAX 64   /* matched endpoints looked at per endpoint */

/* 1 if a matched endpoint's user data names participant role (SVC_ROLE_TAG) */
static int svc_endpoint_of(const dds_builtintopic_endpoint_t *ep, const char *role)
{
  char want[64];
  void *ud = NULL;
  size_t n = 0;
  int is;
  if (!ep || !ep->qos || !dds_qget_userdata(ep->qos, &ud, &n))
    return 0;
  svc_role_tag(role, want, sizeof(want));
  is = ud && n == strlen(want) && memcmp(ud, want, n) == 0;
  dds_free(ud);
  return is;
}

/* 1 if the endpoint has matched an endpoint of participant role. The count alone is not enough:
 * any reader in the partition (a monitoring tool, a stranger) counts in a writer's matches, and a
 * writer that took it for its peer's would be "ready" before it knows the peer's reader; the
 * sample it writes then is never sent to that reader (volatile), and the run stalls at step 0 */
static int svc_matched_role(const svc_match *m, const char *role)
{
  dds_instance_handle_t h[SVC_MATCH_MAX];
  dds_return_t n = m->is_writer ? dds_get_matched_subscriptions(m->entity, h, SVC_MATCH_MAX)
                                : dds_get_matched_publications(m->entity, h, SVC_MATCH_MAX);
  int found = 0;
  if (n > SVC_MATCH_MAX)
    n = SVC_MATCH_MAX;
  for (int i = 0; i < n && !found; i++) {
    dds_builtintopic_endpoint_t *ep = m->is_writer ? dds_get_matched_subscription_data(m->entity, h[i])
                                                   : dds_get_matched_publication_data(m->entity, h[i]);
    found = svc_endpoint_of(ep, role);
    if (ep)
      dds_builtintopic_free_endpoint(ep);
  }
  return found;
}

/* how many of an endpoint's peers that take part in the run it has matched */
static int svc_matched(const svc_peer *p, const svc_match *m)
{
  int got = 0;
  for (int i = 0; i < 4 && m->roles[i]; i++)
    got += svc_peer_has(p, m->roles[i]) && svc_matched_role(m, m->roles[i]);
  return got;
}

/* how many of an endpoint's peers are in the run */
static int svc_match_need(const svc_peer *p, const svc_match *m)
{
  int need = 0;
  for (int i = 0; i < 4 && m->roles[i]; i++)
    need += svc_peer_has(p, m->roles[i]);
  return need;
}

/* the names of an endpoint's peers that take part in the run, comma-separated, into buf: a
 * failed match names whom it waited for */
static void svc_match_roles(const svc_peer *p, const svc_match *m, char *buf, size_t len)
{
  buf[0] = 0;
  for (int i = 0; i < 4 && m->roles[i]; i++)
    if (svc_peer_has(p, m->roles[i]))
      snprintf(buf + strlen(buf), len - strlen(buf), "%s%s", buf[0] ? ", " : "", m->roles[i]);
}

/* the run's peers some endpoint still has to match, comma-separated in the run's order, into
 * buf */
static void svc_unmatched(const svc_peer *p, const svc_match *m, int n, char *buf, size_t len)
{
  const svc_peer_books *b = p->books;
  buf[0] = 0;
  for (int r = 0; r < b->n_peers; r++) {
    int short_of = 0;
    for (int i = 0; i < n && !short_of; i++)
      for (int j = 0; j < 4 && m[i].roles[j] && !short_of; j++)
        short_of = strcmp(m[i].roles[j], b->peers[r]) == 0 && !svc_matched_role(&m[i], b->peers[r]);
    if (short_of)
      snprintf(buf + strlen(buf), len - strlen(buf), "%s%s", buf[0] ? "," : "", b->peers[r]);
  }
}

/* the "present" acknowledgement: this service has the run parameters and is matching its peers
 * (those in waiting); written at once, then when the list changes, at most every SVC_NOTE_AGE */
static void svc_peer_present(svc_peer *p, const char *waiting, double *t_sent)
{
  svc_peer_books *b = p->books;
  double now = svc_now();
  svc_peer_lock(p);
  if (*t_sent == 0 || (strcmp(waiting, b->note_sent) != 0 && now - *t_sent >= SVC_NOTE_AGE)) {
    svc_peer_wait(p, waiting);
    svc_peer_ack(p, hexsim_ACK_PRESENT, "");
    *t_sent = now;
  }
  svc_peer_unlock(p);
}

int svc_peer_ready(svc_peer *p, const svc_match *m, int n)
{
  svc_peer_books *b = p->books;
  double t_begin = svc_now(), t_end = t_begin + p->args->startup_timeout, t_sent = 0;
  int missing = -1;
  while (!svc_stopping() && !svc_peer_ended(p)) {
    char waiting[128];
    missing = -1;
    for (int i = 0; i < n && missing < 0; i++)
      if (svc_matched(p, &m[i]) < svc_match_need(p, &m[i]))
        missing = i;
    if (missing < 0 || svc_now() > t_end)
      break;
    svc_unmatched(p, m, n, waiting, sizeof(waiting));
    svc_peer_present(p, waiting, &t_sent);
    dds_sleepfor(DDS_MSECS(2));
  }
  if (svc_peer_ended(p)) {
    svc_log(p->args->prog, "run %s aborted before it started: %s", p->args->run_id, b->reason);
    return -1;
  }
  if (missing >= 0) {
    char roles[128];
    svc_peer_lock(p);
    svc_match_roles(p, &m[missing], roles, sizeof(roles));
    /* a signal ends the wait too (the launcher stopping the run): not a start-up timeout */
    svc_peer_fail(p, "%s: %s %s matched %d of %d peers (%s) after %.1f s",
                  svc_stopping() ? "interrupted" : "start-up", m[missing].what,
                  m[missing].is_writer ? "writer" : "reader", svc_matched(p, &m[missing]),
                  svc_match_need(p, &m[missing]), roles, svc_now() - t_begin);
    svc_peer_unlock(p);
    return -1;
  }
  svc_peer_lock(p);
  b->last_progress = b->t_step = svc_now();
  b->was_ready = 1;
  svc_peer_wait(p, NULL);
  svc_peer_ack(p, -1, "");
  svc_peer_pump(p);
  svc_peer_unlock(p);
  return 0;
}

/* how long without progress a service gives up: the run's timeout, but while the clock has not
 * started granting at least its start-up bound and a second more, so that the clock, which knows
 * who never became ready, ends a stuck start-up and names the culprit (lock held) */
static double svc_peer_progress_limit(const svc_peer *p)
{
  const svc_peer_books *b = p->books;
  double startup = p->args->startup_timeout + 1.0;
  if (b->state == hexsim_RUN_WAITING && startup > b->timeout)
    return startup;
  return b->timeout;
}

/* one look at the run from the main loop; returns an exit code, or -1 to go on (lock held) */
static int svc_peer_check_loop(svc_peer *p)
{
  svc_peer_books *b = p->books;
  if (svc_stopping()) {
    svc_peer_fail(p, "interrupted by a signal");
    return SVC_EXIT_SIGNAL;
  }
  if (b->failed)
    return SVC_EXIT_ABORT;
  if (b->state == hexsim_RUN_ABORTED) {
    svc_log(p->args->prog, "run %s aborted: %s", p->args->run_id, b->reason);
    return SVC_EXIT_ABORT;
  }
  if (b->state == hexsim_RUN_COMPLETED)
    return b->finished ? SVC_EXIT_OK : SVC_EXIT_ABORT;
  double limit = svc_peer_progress_limit(p);
  if (svc_now() - b->last_progress > limit) {
    char detail[128];
    svc_peer_detail(p, detail, sizeof(detail));
    svc_peer_fail(p, "no progress for %g s (done through step %lld, waiting for data%s)%s%s",
                  limit, (long long)p->done, b->reads_grants ? " or a grant" : "",
                  detail[0] ? ": " : "", detail);
    return SVC_EXIT_ABORT;
  }
  return -1;
}

int svc_peer_run(svc_peer *p)
{
  svc_peer_books *b = p->books;
  int code = -1;
  int64_t trimmed = 0;
  while (code < 0) {
    dds_waitset_wait(b->ws, NULL, 0, DDS_MSECS(100));
    dds_set_guardcondition(b->guard, false);
    svc_peer_lock(p);
    code = svc_peer_check_loop(p);
    /* a pump now and then lets a service act on time alone (the plant's waiting records) */
    if (code < 0) {
      svc_peer_pump(p);
      svc_peer_note(p);
    }
    int64_t done = p->done;
    svc_peer_unlock(p);
    svc_mem_trim(done, &trimmed);   /* off the lock: the listeners go on meanwhile */
  }
  return code;
}

/* after a failure: wait (bounded) until the clock has the StepAck that says why, so that deleting
 * the participant cannot lose it. Not needed once the clock has ended the run or is gone; and a
 * service that never said "ready" may fail before the clock's StepAck reader has even matched
 * its writer, so only then is the match waited for */
static void svc_peer_linger(svc_peer *p)
{
  svc_peer_books *b = p->books;
  svc_match m = {b->wr_ack, 1, {NULL}, "StepAck"};
  double t_end = svc_now() + SVC_LINGER;
  int needed, was_ready;
  svc_peer_lock(p);
  needed = b->failed && !b->clock_gone && b->wr_ack > 0 && b->state != hexsim_RUN_ABORTED &&
           b->state != hexsim_RUN_COMPLETED;
  was_ready = b->was_ready;
  svc_peer_unlock(p);
  if (!needed)
    return;
  while (!was_ready && svc_matched_any(&m) < 1 && svc_now() < t_end)
    dds_sleepfor(DDS_MSECS(5));
  if (svc_matched_any(&m) >= 1)
    dds_wait_for_acks(b->wr_ack, DDS_SECS(SVC_LINGER));
}

/* say goodbye: unregister this service's StepAck instance and wait (bounded) until the clock
 * has it. Deleting the participant alone is not always seen at once (the clock then notices
 * the departure only when the lease runs out, 2 s later), and the clock waits for everyone to
 * leave before it exits */
static void svc_peer_leave(svc_peer *p)
{
  svc_peer_books *b = p->books;
  hexsim_StepAck key;
  int gone;
  svc_peer_lock(p);
  gone = b->clock_gone;
  svc_peer_unlock(p);
  if (gone || b->wr_ack <= 0 || b->acked < -1)
    return;
  memset(&key, 0, sizeof(key));
  snprintf(key.run_id, sizeof(key.run_id), "%s", p->args->run_id);
  snprintf(key.participant, sizeof(key.participant), "%s", p->name);
  if (dds_unregister_instance(b->wr_ack, &key) == 0)
    dds_wait_for_acks(b->wr_ack, DDS_MSECS(SVC_LEAVE_MS));
}

void svc_peer_fini(svc_peer *p)
{
  svc_peer_books *b = p->books;
  svc_val_report(p->args->prog, &b->val);
  svc_peer_linger(p);
  svc_peer_leave(p);
  svc_participant_delete(p->pp);
  pthread_mutex_destroy(&b->lock);
  free(b);
  p->books = NULL;
}
