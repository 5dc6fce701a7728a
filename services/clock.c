/* hexsim-clock: owns a run. Publishes the run parameters (the flattened
 * scenario), waits for every gating participant to be ready (bounded, naming
 * who is missing), grants steps a window W ahead of the slowest
 * acknowledgement, and ends the run: completed when everyone acknowledged the
 * last step; aborted when a participant fails, leaves or loses liveliness, or
 * when nobody advances within the step deadline. docs/protocol.md. */
#include "svc_dds.h"
#include "svc_mem.h"
#include "svc_peer.h"
#include "svc_val.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CLK_STATUS_PERIOD 0.25   /* s, RunStatus is republished this often while running */
#define CLK_ABORT_LINGER 1.0     /* s, the clock stays after an abort, for services still starting */

typedef struct {
  const svc_args *args;         /* command line */
  dds_entity_t pp;              /* participant */
  dds_entity_t wr_params;       /* RunParams writer (partition hexsim.<run_id>) */
  dds_entity_t rd_params;       /* RunParams reader there: another launch's clock */
  dds_entity_t wr_status;       /* RunStatus writer */
  dds_entity_t wr_grant;        /* StepGrant writer */
  dds_entity_t rd_ack[SVC_MAX_PEERS]; /* StepAck reader of each participant (its own topic) */
  dds_entity_t ws;              /* main-loop waitset */
  dds_entity_t guard;           /* wakes the main loop */
  pthread_mutex_t lock;         /* guards everything below */

  int n;                        /* gating participants */
  char name[SVC_MAX_PEERS][32]; /* their names */
  int64_t acked[SVC_MAX_PEERS]; /* last step each acknowledged; -2 = not ready */
  int gone[SVC_MAX_PEERS];      /* 1 once its StepAck instance has no writer */
  int heard[SVC_MAX_PEERS];     /* 1 once any StepAck of it came (present, ready, ...) */
  char waiting[SVC_MAX_PEERS][32]; /* whom it said it waits for, from its last StepAck ("" = nobody) */
  char detail[SVC_MAX_PEERS][128]; /* why it is stuck, from its last StepAck ("" = not said) */
  svc_pin pin[SVC_MAX_PEERS];   /* the StepAck writer of each, once heard: any other is a stranger */
  uint64_t rejected[SVC_MAX_PEERS][HX_VAL_N]; /* its counts, from its last StepAck ([0] accepted) */
  hx_val_counts val;            /* the clock's own verdicts on the StepAck samples it took */

  int64_t steps;                /* N */
  double dt;                    /* s */
  int window;                   /* W */
  int64_t grant;                /* highest step granted */
  int64_t min_ack;              /* slowest acknowledgement */
  int state;                    /* hexsim_RunState */
  char reason[256];             /* abort reason */
  char culprit[32];             /* participant the abort names */
  double t_open;                /* s, monotonic, parameters published */
  double t_start;               /* s, monotonic, step 0 granted */
  double last_progress;         /* s, monotonic, min_ack last advanced */
} clk;

/* write the run status as it is now (lock held) */
static void clk_status(clk *c)
{
  hexsim_RunStatus st;
  memset(&st, 0, sizeof(st));
  strcpy(st.run_id, c->args->run_id);
  st.step = c->min_ack + 1;
  st.state = (hexsim_RunState)c->state;
  snprintf(st.reason, sizeof(st.reason), "%s", c->reason);
  snprintf(st.culprit, sizeof(st.culprit), "%s", c->culprit);
  st.sim_time = (double)st.step * c->dt;
  st.wall_time = c->t_start > 0 ? svc_now() - c->t_start : 0.0;
  _Static_assert(sizeof(st.rejected) == sizeof(c->rejected), "counts of every participant");
  memcpy(st.rejected, c->rejected, sizeof(st.rejected));
  memcpy(st.clock_rejected, c->val.rejected, sizeof(st.clock_rejected));
  st.clock_rejected[HX_VAL_OK] = c->val.accepted;
  if (dds_write(c->wr_status, &st) < 0)
    svc_log(c->args->prog, "error: writing RunStatus failed");
}

/* write a grant through step g (lock held) */
static void clk_grant(clk *c, int64_t g)
{
  hexsim_StepGrant gr;
  dds_return_t rc;
  memset(&gr, 0, sizeof(gr));
  strcpy(gr.run_id, c->args->run_id);
  gr.step = g;
  if ((rc = dds_write(c->wr_grant, &gr)) < 0)
    svc_log(c->args->prog, "error: writing StepGrant: %s", dds_strretcode(-rc));
  c->grant = g;
}

/* whom a participant's failure names (below, with the waiting chain) */
static int clk_blamed(const clk *c, int i);

/* abort the run naming a participant (lock held) */
static void clk_abort(clk *c, const char *culprit, const char *reason)
{
  if (c->state == hexsim_RUN_COMPLETED || c->state == hexsim_RUN_ABORTED)
    return;
  c->state = hexsim_RUN_ABORTED;
  snprintf(c->culprit, sizeof(c->culprit), "%s", culprit);
  snprintf(c->reason, sizeof(c->reason), "%s", reason);
  svc_log(c->args->prog, "run %s aborted at step %lld: %s", c->args->run_id,
          (long long)(c->min_ack + 1), reason);
  clk_status(c);
  dds_set_guardcondition(c->guard, true);
}

/* index of a participant by name, or -1 */
static int clk_find(const clk *c, const char *name)
{
  for (int i = 0; i < c->n; i++)
    if (strcmp(c->name[i], name) == 0)
      return i;
  return -1;
}

/* every participant ready: open the window (lock held) */
static void clk_start(clk *c)
{
  c->state = hexsim_RUN_RUNNING;
  c->t_start = svc_now();
  c->last_progress = c->t_start;
  clk_status(c);
  clk_grant(c, c->window - 1 < c->steps - 1 ? c->window - 1 : c->steps - 1);
  if (!c->args->quiet)
    svc_log(c->args->prog, "run %s: every participant ready after %.2f s; running", c->args->run_id,
            c->t_start - c->t_open);
}

/* the slowest acknowledgement moved: grant further, or complete (lock held) */
static void clk_advance(clk *c)
{
  int64_t m = c->acked[0], g;
  for (int i = 1; i < c->n; i++)
    if (c->acked[i] < m)
      m = c->acked[i];
  if (c->state == hexsim_RUN_WAITING && m >= -1)
    clk_start(c);
  if (c->state != hexsim_RUN_RUNNING || m <= c->min_ack)
    return;
  c->min_ack = m;
  c->last_progress = svc_now();
  if (m >= c->steps - 1) {
    c->state = hexsim_RUN_COMPLETED;
    clk_status(c);
    dds_set_guardcondition(c->guard, true);
    return;
  }
  g = m + c->window < c->steps - 1 ? m + c->window : c->steps - 1;
  if (g > c->grant)
    clk_grant(c, g);
}

/* the verdict on a StepAck of participant i (-1: not one of the run): of this run, its strings
 * terminated, its step not behind the last one taken, from the writer first heard under that
 * name; counted; 1 if accepted (lock held) */
static int clk_take_ack(clk *c, int i, const hexsim_StepAck *a, const dds_sample_info_t *info,
                        hx_val_reason r)
{
  if (r == HX_VAL_OK && i < 0)
    r = HX_VAL_SOURCE;
  if (r == HX_VAL_OK && (!memchr(a->error, 0, sizeof(a->error)) ||
                         !memchr(a->waiting_on, 0, sizeof(a->waiting_on)) ||
                         !memchr(a->detail, 0, sizeof(a->detail))))
    r = HX_VAL_RANGE;
  if (r == HX_VAL_OK && a->step < c->acked[i])
    r = HX_VAL_STALE;
  if (r == HX_VAL_OK)
    r = svc_pin_check(&c->pin[i], info);
  if (r == HX_VAL_SOURCE && i >= 0 && c->state == hexsim_RUN_WAITING) {
    char msg[256];
    snprintf(msg, sizeof(msg), "two participants \"%s\" in run %s before it started (another "
             "launch with the same run id?): refused", c->name[i], c->args->run_id);
    clk_abort(c, "", msg);
  }
  if (!svc_val_verdict(c->args->prog, &c->val, NULL, "StepAck", a->step, r))
    return 0;
  if (c->pin[i].writer == 0)
    c->pin[i].writer = info->publication_handle;
  memcpy(c->rejected[i], a->rejected, sizeof(c->rejected[i]));
  snprintf(c->detail[i], sizeof(c->detail[i]), "%s", a->detail);
  return 1;
}

/* one acknowledgement sample, from the StepAck topic of participant `from` (lock held) */
static void clk_on_one_ack(clk *c, int from, const hexsim_StepAck *a, const dds_sample_info_t *info)
{
  char msg[256];
  hx_val_reason r = hx_validate_run_id(a->run_id, sizeof(a->run_id), c->args->run_id);
  int i = r == HX_VAL_OK && memchr(a->participant, 0, sizeof(a->participant)) ?
          clk_find(c, a->participant) : -1;
  /* each participant speaks only on its own topic, which under DDS Security only its identity
   * may write: an acknowledgement naming another participant is forged */
  if (i >= 0 && i != from) {
    if (info->valid_data)
      clk_take_ack(c, -1, a, info, HX_VAL_SOURCE);
    return;
  }
  if (!info->valid_data) {
    /* gone: no writer left, or disposed by its own (a stranger's dispose is ignored) */
    if (i < 0 || info->instance_state == DDS_IST_ALIVE || c->gone[i] ||
        (info->instance_state == DDS_IST_NOT_ALIVE_DISPOSED && svc_pin_stranger(&c->pin[i], info)))
      return;
    c->gone[i] = 1;
    if (c->acked[i] >= c->steps - 1)
      return;
    if (c->acked[i] < -1 && c->state == hexsim_RUN_WAITING) {
      /* before the run starts only the start-up barrier's few samples renew its lease, and on a
       * loaded host a live participant's lease can run out while every process discovers every
       * other (Cyclone then disposes its instance, as when its process ends): it comes back
       * with a new writer, or the barrier's bound names it (a failure says so first) */
      c->pin[i].writer = 0;
      if (!c->args->quiet)
        svc_log(c->args->prog, "run %s: participant \"%s\" lost its DDS liveliness before it was "
                "ready: waiting for it within the start-up bound", c->args->run_id, c->name[i]);
      return;
    }
    if (c->acked[i] < -1)
      snprintf(msg, sizeof(msg), "participant \"%s\" is gone before it was ready: its process ended "
               "or stopped answering (DDS liveliness lost)", c->name[i]);
    else
      snprintf(msg, sizeof(msg), "participant \"%s\" is gone after step %lld: its process ended or "
               "stopped answering (DDS liveliness lost)", c->name[i], (long long)c->acked[i]);
    clk_abort(c, c->name[i], msg);
    return;
  }
  if (!clk_take_ack(c, i, a, info, r))
    return;
  c->heard[i] = 1;
  c->gone[i] = 0;   /* back after a lost liveliness before the run started */
  if (a->waiting_on[0] || !a->error[0])   /* a failure keeps whom it last said it waits for */
    snprintf(c->waiting[i], sizeof(c->waiting[i]), "%s", a->waiting_on);
  if (a->error[0]) {
    snprintf(msg, sizeof(msg), "participant \"%s\" failed: %s", c->name[i], a->error);
    clk_abort(c, c->name[clk_blamed(c, i)], msg);
    return;
  }
  if (a->step > c->acked[i])
    c->acked[i] = a->step;
}

/* the participant whose StepAck topic reader rd reads, -1 if none (by the topic's name: the
 * listener may run before the reader's handle is stored) */
static int clk_ack_source(const clk *c, dds_entity_t rd)
{
  char got[64], want[64];
  if (dds_get_name(dds_get_topic(rd), got, sizeof(got)) < 0)
    return -1;
  for (int i = 0; i < c->n; i++) {
    svc_ack_topic(c->name[i], want, sizeof(want));
    if (strcmp(got, want) == 0)
      return i;
  }
  return -1;
}

/* listener: acknowledgements */
static void clk_on_ack(dds_entity_t rd, void *arg)
{
  clk *c = arg;
  hexsim_StepAck buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n, from = clk_ack_source(c, rd);
  pthread_mutex_lock(&c->lock);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++)
      clk_on_one_ack(c, from, &buf[i], &info[i]);
  clk_advance(c);
  pthread_mutex_unlock(&c->lock);
}

/* split the participant list; 0 or -1 with a message */
static int clk_participants(clk *c, const char *list)
{
  char tmp[256], *save = NULL;
  snprintf(tmp, sizeof(tmp), "%s", list);
  for (char *tok = strtok_r(tmp, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    if (c->n == SVC_MAX_PEERS || strlen(tok) >= sizeof(c->name[0]) || clk_find(c, tok) >= 0) {
      svc_log(c->args->prog, "--participants: too many, too long or repeated: \"%s\"", tok);
      return -1;
    }
    snprintf(c->name[c->n], sizeof(c->name[0]), "%s", tok);
    c->acked[c->n++] = -2;
  }
  if (c->n == 0) {
    svc_log(c->args->prog, "--participants: empty");
    return -1;
  }
  return 0;
}

/* the run parameters sample: flattened scenario and protocol settings (fields malloc'd) */
static int clk_params(clk *c, hexsim_RunParams *rp)
{
  const svc_args *a = c->args;
  char err[512];
  hx_scenario *sc = calloc(1, sizeof(*sc));
  char *text = hx_scenario_flatten(a->scenario, a->sets, a->nsets, err, sizeof(err));
  if (!text || hx_scenario_load_string(text, strlen(text), a->scenario, sc, err, sizeof(err)) < 0) {
    svc_log(a->prog, "fatal: %s", err);
    free(text);
    free(sc);
    return -1;
  }
  memset(rp, 0, sizeof(*rp));
  strcpy(rp->run_id, a->run_id);
  rp->step = -1;
  rp->protocol = hexsim_PROTOCOL_VERSION;
  rp->instance = a->instance;
  rp->scenario = text;
  snprintf(rp->scenario_name, sizeof(rp->scenario_name), "%s", sc->name);
  rp->steps = sc->steps;
  rp->dt = sc->dt;
  rp->window = a->window;
  rp->ack_every = a->ack_every > 0 ? a->ack_every : (a->window / 2 > 0 ? a->window / 2 : 1);
  rp->timeout = a->timeout;
  rp->participants._length = rp->participants._maximum = (uint32_t)c->n;
  rp->participants._buffer = calloc((size_t)c->n, sizeof(hexsim_Name));
  rp->participants._release = false;
  for (int i = 0; i < c->n; i++)
    strcpy(rp->participants._buffer[i], c->name[i]);
  c->steps = sc->steps;
  c->dt = sc->dt;
  free(sc);
  return 0;
}

/* listener: RunParams of this run id, this clock's own and any other launch's: a second clock
 * on the run id aborts the run, before it starts or while it runs, so that neither launch
 * completes (lock held by nothing: takes it) */
static void clk_on_params(dds_entity_t rd, void *arg)
{
  clk *c = arg;
  void *ptr[1] = {NULL};
  dds_sample_info_t info;
  char msg[256];
  pthread_mutex_lock(&c->lock);
  while (dds_take(rd, ptr, &info, 1, 1) > 0) {
    const hexsim_RunParams *rp = ptr[0];
    if (info.valid_data && strcmp(rp->run_id, c->args->run_id) == 0 &&
        rp->instance != c->args->instance) {
      snprintf(msg, sizeof(msg), "run id %s is in use by another launch (a second clock, instance "
               "%016llx): two runs with the same run id are refused", c->args->run_id,
               (unsigned long long)rp->instance);
      clk_abort(c, "", msg);
    }
    dds_return_loan(rd, ptr, 1);
  }
  pthread_mutex_unlock(&c->lock);
}

/* the RunParams reader that hears another launch's clock: made once this clock's own RunParams
 * are out and the lock is free (its listener takes it, and a local write delivers at once) */
static void clk_watch_params(clk *c)
{
  svc_args run = *c->args;
  run.instance = 0;
  c->rd_params = svc_reader_of(&run, c->pp, &hexsim_RunParams_desc, "hexsim_RunParams",
                               SVC_QOS_STATE, clk_on_params, c);
}

/* participant, topics, endpoints */
static void clk_endpoints(clk *c)
{
  const svc_args *a = c->args;
  svc_args run = *a;   /* RunParams alone in the run id's partition, hexsim.<run_id> */
  run.instance = 0;
  c->pp = svc_participant(a, "clock");
  c->wr_params = svc_writer_of(&run, c->pp, &hexsim_RunParams_desc, "hexsim_RunParams",
                               SVC_QOS_STATE, 0);
  c->wr_status = svc_writer_of(a, c->pp, &hexsim_RunStatus_desc, "hexsim_RunStatus",
                               SVC_QOS_STATE, 0);
  c->wr_grant = svc_writer_of(a, c->pp, &hexsim_StepGrant_desc, "hexsim_StepGrant",
                              SVC_QOS_STATE, 0);
  for (int i = 0; i < c->n; i++) {
    char topic[64];
    svc_ack_topic(c->name[i], topic, sizeof(topic));
    c->rd_ack[i] = svc_reader_of(a, c->pp, &hexsim_StepAck_desc, topic, SVC_QOS_STATE, clk_on_ack, c);
  }
  c->ws = SVC_CHECK(a->prog, dds_create_waitset(c->pp), "dds_create_waitset");
  c->guard = SVC_CHECK(a->prog, dds_create_guardcondition(c->pp), "dds_create_guardcondition");
  SVC_CHECK(a->prog, dds_waitset_attach(c->ws, c->guard, 0), "dds_waitset_attach");
}

/* 1 if participant i said it waits for participant j (lock held) */
static int clk_waits_for(const clk *c, int i, int j)
{
  const char *w = c->waiting[i];
  size_t len = strlen(c->name[j]);
  while (*w) {
    size_t n = strcspn(w, ",");
    if (n == len && strncmp(w, c->name[j], n) == 0)
      return 1;
    w += n + (w[n] == ',');
  }
  return 0;
}

/* whom participant i's failure names. Before the run starts, the end of the chain of whom it
 * waits for: one that never appeared or is gone, or one that waits for nobody (a service's own
 * start-up or progress timeout can fire before the barrier's, and its failure is then a
 * consequence). Once running, or on a cycle, i itself (lock held) */
static int clk_blamed(const clk *c, int i)
{
  int at = i;
  if (c->state != hexsim_RUN_WAITING)
    return i;
  for (int hops = 0; hops < c->n; hops++) {
    int next = -1;
    for (int j = 0; j < c->n && next < 0; j++)
      if (j != at && clk_waits_for(c, at, j))
        next = j;
    if (next < 0)
      return at;
    if (!c->heard[next] || c->gone[next])
      return next;
    at = next;
  }
  return i;
}

/* the participant at the end of the waiting chain among those in `stuck` (1 = still owes
 * something): one that a stuck participant waits for and that itself waits for nobody, or never
 * appeared, or is gone; the first in the participants list on a tie; -1 if none (lock held) */
static int clk_chain_end(const clk *c, const int *stuck)
{
  for (int j = 0; j < c->n; j++) {
    int waited = 0;
    if (!stuck[j])
      continue;
    for (int i = 0; i < c->n && !waited; i++)
      waited = i != j && stuck[i] && clk_waits_for(c, i, j);
    if (waited && (!c->heard[j] || c->gone[j] || !c->waiting[j][0]))
      return j;
  }
  return -1;
}

/* "P: step K: no valid TOPIC (2 rejected: ...)" for every stuck participant that said why, "; "
 * between them (lock held) */
static void clk_details(const clk *c, const int *stuck, char *buf, size_t len)
{
  for (int i = 0; i < c->n; i++)
    if (stuck[i] && c->heard[i] && !c->gone[i] && c->detail[i][0])
      snprintf(buf + strlen(buf), len - strlen(buf), "%s%s: %s", buf[0] ? "; " : "", c->name[i],
               c->detail[i]);
}

/* "; P waits for X" for every stuck participant that said whom it waits for (lock held) */
static void clk_waits(const clk *c, const int *stuck, char *buf, size_t len)
{
  for (int i = 0; i < c->n; i++)
    if (stuck[i] && c->heard[i] && !c->gone[i] && c->waiting[i][0])
      snprintf(buf + strlen(buf), len - strlen(buf), "%s%s waits for %s", buf[0] ? "; " : "",
               c->name[i], c->waiting[i]);
}

/* the start-up barrier timed out: name who never appeared and whom the others wait for; the
 * culprit is the end of the waiting chain (lock held) */
static void clk_startup_expired(clk *c)
{
  char absent[160] = "", missing[160] = "", msg[256];
  int stuck[SVC_MAX_PEERS], j, first_absent = -1, first = -1;
  for (int i = 0; i < c->n; i++) {
    stuck[i] = c->acked[i] < -1;
    if (!stuck[i])
      continue;
    if (first < 0)
      first = i;
    snprintf(missing + strlen(missing), sizeof(missing) - strlen(missing), "%s%s",
             missing[0] ? ", " : "", c->name[i]);
    if (!c->heard[i]) {
      if (first_absent < 0)
        first_absent = i;
      snprintf(absent + strlen(absent), sizeof(absent) - strlen(absent), "%s%s",
               absent[0] ? ", " : "", c->name[i]);
    }
  }
  if ((j = clk_chain_end(c, stuck)) < 0)
    j = first_absent >= 0 ? first_absent : first;
  if (absent[0])
    snprintf(absent + strlen(absent), sizeof(absent) - strlen(absent), " never appeared");
  clk_waits(c, stuck, absent, sizeof(absent));
  snprintf(msg, sizeof(msg), "start-up: not ready after %.1f s: %s", svc_now() - c->t_open,
           absent[0] ? absent : missing);
  clk_abort(c, j >= 0 ? c->name[j] : "", msg);
}

/* the step deadline passed: name why a participant is stuck where samples were rejected, and
 * whom each participant waits for; the culprit is the end of the waiting chain, else (nobody
 * said) the first of the slowest (lock held) */
static void clk_deadline_expired(clk *c)
{
  char who[256] = "", msg[400];
  int stuck[SVC_MAX_PEERS], j, first = -1;
  for (int i = 0; i < c->n; i++) {
    stuck[i] = c->acked[i] < c->steps - 1;
    if (c->acked[i] == c->min_ack && first < 0)
      first = i;
  }
  clk_details(c, stuck, who, sizeof(who));
  clk_waits(c, stuck, who, sizeof(who));
  if ((j = clk_chain_end(c, stuck)) < 0)   /* nobody said, or a cycle */
    j = first;
  if (who[0]) {
    snprintf(msg, sizeof(msg), "step deadline: no progress for %g s at step %lld: %s",
             c->args->deadline, (long long)(c->min_ack + 1), who);
  } else {
    for (int i = 0; i < c->n; i++)
      if (c->acked[i] == c->min_ack)
        snprintf(who + strlen(who), sizeof(who) - strlen(who), "%s%s", who[0] ? ", " : "", c->name[i]);
    snprintf(msg, sizeof(msg), "step deadline: no progress for %g s; silent at step %lld: %s",
             c->args->deadline, (long long)(c->min_ack + 1), who);
  }
  clk_abort(c, j >= 0 ? c->name[j] : "", msg);
}

/* while running: RunStatus about every CLK_STATUS_PERIOD (the launcher's progress display),
 * a progress line on stderr about once a second (lock held) */
static void clk_progress(clk *c, double *t_status, double *t_line)
{
  double now = svc_now();
  if (now < *t_status || c->state != hexsim_RUN_RUNNING)
    return;
  *t_status = now + CLK_STATUS_PERIOD;
  clk_status(c);
  if (now < *t_line)
    return;
  *t_line = now + 1.0;
  if (!c->args->quiet)
    svc_log(c->args->prog, "run %s: step %lld of %lld, %.0f steps/s", c->args->run_id,
            (long long)(c->min_ack + 1), (long long)c->steps,
            (double)(c->min_ack + 1) / (now - c->t_start));
}

/* main loop until the run completes or aborts; returns the exit code */
static int clk_loop(clk *c)
{
  double t_status = svc_now() + CLK_STATUS_PERIOD, t_line = svc_now() + 1.0;
  int code = -1;
  int64_t trimmed = 0;
  while (code < 0) {
    dds_waitset_wait(c->ws, NULL, 0, DDS_MSECS(50));
    dds_set_guardcondition(c->guard, false);
    pthread_mutex_lock(&c->lock);
    if (svc_stopping())
      clk_abort(c, "clock", "interrupted: the clock got a signal");
    else if (c->state == hexsim_RUN_WAITING && svc_now() - c->t_open > c->args->startup_timeout)
      clk_startup_expired(c);
    else if (c->state == hexsim_RUN_RUNNING && svc_now() - c->last_progress > c->args->deadline)
      clk_deadline_expired(c);
    clk_progress(c, &t_status, &t_line);
    if (c->state == hexsim_RUN_COMPLETED)
      code = SVC_EXIT_OK;
    else if (c->state == hexsim_RUN_ABORTED)
      code = svc_stopping() ? SVC_EXIT_SIGNAL : SVC_EXIT_ABORT;
    int64_t done = c->min_ack;
    pthread_mutex_unlock(&c->lock);
    svc_mem_trim(done, &trimmed);
  }
  return code;
}

/* 1 once every participant has left: its StepAck instance is gone, or it never got ready.
 * After an abort during the start-up the wait lasts at least CLK_ABORT_LINGER, so that services
 * still starting get the ABORTED status (durable) from this clock rather than wait for their
 * own start-up timeout (lock held) */
static int clk_all_left(const clk *c, double since)
{
  int starting = 0;
  for (int i = 0; i < c->n; i++) {
    if (!c->gone[i] && c->acked[i] >= -1)
      return 0;
    starting |= !c->gone[i] && c->acked[i] < -1;
  }
  return !(starting && c->state == hexsim_RUN_ABORTED && svc_now() - since < CLK_ABORT_LINGER);
}

/* the final line on stdout, and a bounded wait for the participants to leave */
static void clk_finish(clk *c)
{
  double now = svc_now(), wall = now - c->t_start, t_end = now + 3.0;
  int64_t done = c->min_ack + 1;
  if (c->state == hexsim_RUN_COMPLETED)
    printf("run %s completed: %lld steps in %.3f s, %.1f steps/s, %.2f us/step\n", c->args->run_id,
           (long long)done, wall, (double)done / wall, 1e6 * wall / (double)(done > 0 ? done : 1));
  else
    printf("run %s aborted at step %lld: %s\n", c->args->run_id, (long long)done, c->reason);
  fflush(stdout);
  for (int left = 0; !left && svc_now() < t_end;) {
    dds_sleepfor(DDS_MSECS(20));
    pthread_mutex_lock(&c->lock);
    left = clk_all_left(c, now);
    pthread_mutex_unlock(&c->lock);
  }
}

int main(int argc, char **argv)
{
  svc_args a;
  clk c;
  hexsim_RunParams rp;
  int r = svc_args_parse(&a, argc, argv, SVC_OPT_SCENARIO | SVC_OPT_CLOCK,
                         "The lock-step clock of a hexsim run: publishes the scenario, waits for\n"
                         "every participant, grants steps, acknowledges the end or aborts.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  if (a.instance == 0)
    a.instance = svc_new_instance();
  memset(&c, 0, sizeof(c));
  c.args = &a;
  c.window = a.window;
  c.min_ack = -1;
  c.grant = -1;
  c.state = hexsim_RUN_WAITING;
  pthread_mutex_init(&c.lock, NULL);
  if (clk_participants(&c, a.participants) < 0 || clk_params(&c, &rp) < 0)
    return SVC_EXIT_SETUP;
  svc_signals_install();
  clk_endpoints(&c);
  pthread_mutex_lock(&c.lock);
  c.t_open = svc_now();
  clk_status(&c);
  clk_grant(&c, -1);
  SVC_CHECK(a.prog, dds_write(c.wr_params, &rp), "dds_write RunParams");
  if (!a.quiet)
    svc_log(a.prog, "run %s: %s, %lld steps, window %d, waiting for %s", a.run_id, rp.scenario_name,
            (long long)c.steps, c.window, a.participants);
  pthread_mutex_unlock(&c.lock);
  clk_watch_params(&c);
  r = clk_loop(&c);
  clk_finish(&c);
  svc_val_report(a.prog, &c.val);
  svc_participant_delete(c.pp);
  free(rp.scenario);
  free(rp.participants._buffer);
  pthread_mutex_destroy(&c.lock);
  return r;
}
