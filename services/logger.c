/* hexsim-logger: a run's records to files.
 *
 * A thin adapter over common/sim/hx_records (docs/protocol.md): state.csv and
 * command.csv from the plant's records (PlantRecords: the logged steps and the
 * final state), arm.csv from the arm's (ArmStates: the logged steps), one row
 * every log_every steps, each header naming the column and its unit; rows
 * are built whole and written in whole-row blocks, so a file never holds a
 * partial line, whatever happens to any process. Each file has one source
 * topic, read in step order, so no join is needed. At the end, summary.json:
 * status, abort reason, steps, times and the step-response figures. */
#include "svc_peer.h"
#include "svc_val.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_records.h"

typedef struct {
  svc_peer peer;                   /* protocol side */
  dds_entity_t rd_rec, rd_arm;     /* PlantRecords and ArmStates readers */
  hx_records rec;                  /* the files and the step-response trackers */
  int64_t rec_next;                /* next PlantRecord step expected (N + 1 after the last) */
  int64_t arm_next;                /* next ArmState step expected (N after the last) */
  int64_t rec_last, arm_last;      /* steps of the last PlantRecord and ArmState taken, -1 before */
  svc_pin pin_rec, pin_arm;        /* the plant's PlantRecords and the arm's ArmStates writers */
  hx_plant_record recs[hexsim_MAX_BATCH]; /* one PlantRecords batch as taken */
  hx_arm_msg arms[hexsim_MAX_BATCH];      /* one ArmStates batch as taken */
  int draining;                    /* 1 after an early end: still take records, acknowledge nothing */
  int write_failed;                /* 1 once a row could not be written: take nothing more */
} logger;

#define LG_DRAIN_QUIET 0.15  /* s without a new record that ends the drain after an early end */
#define LG_DRAIN_MAX 0.5     /* s, longest drain */

/* acknowledge whatever is now complete in every file: done through k when every row of a step
 * <= k is in its file's buffer (and, for k = N - 1, the final state) (lock held) */
static void lg_progress(void *arg)
{
  logger *lg = arg;
  int64_t n = lg->peer.steps;
  int64_t d = lg->rec_next > n ? n - 1 : (lg->rec_next - 1 < n - 2 ? lg->rec_next - 1 : n - 2);
  const char *by = "plant", *topic = "PlantRecords";
  int64_t want = lg->rec_next;
  if (lg->arm_next - 1 < d) {
    d = lg->arm_next - 1;
    by = "arm";
    topic = "ArmStates";
    want = lg->arm_next;
  }
  if (d > lg->peer.done)
    svc_peer_done(&lg->peer, d);
  /* whose records the logger waits for */
  if (d < n - 1)
    svc_peer_wait_for(&lg->peer, by, topic, want);
  else
    svc_peer_wait(&lg->peer, NULL);
}

/* a row of step k could not be written: the run aborts at once, naming the file and the step;
 * the file keeps its whole rows (lock held) */
static void lg_write_failed(logger *lg, int64_t k)
{
  char why[128];
  if (hx_records_error(&lg->rec, why, sizeof(why)) < 0)
    snprintf(why, sizeof(why), "a write failed");
  lg->write_failed = 1;
  svc_peer_fail(&lg->peer, "%s at step %lld", why, (long long)k);
}

/* one PlantRecords batch, rows only once the whole batch is valid: each record the next one
 * expected (lock held) */
static void lg_take_records(logger *lg, const void *sample, const dds_sample_info_t *info)
{
  const hexsim_PlantRecords *b = sample;
  uint32_t n;
  if (!svc_take_records(&lg->peer, &lg->pin_rec, b, info, lg->rec_next, lg->rec_last, lg->recs, &n))
    return;
  for (uint32_t j = 0; j < n; j++) {
    if (hx_records_plant(&lg->peer.sc, &lg->rec, &lg->recs[j]) < 0) {
      lg_write_failed(lg, lg->recs[j].step);
      return;
    }
    lg->rec_last = lg->recs[j].step;
    lg->rec_next = hx_msg_record_next(&lg->peer.sc, lg->rec_last + 1);
  }
}

/* one ArmStates batch, the same way: each state the next logged step expected (lock held) */
static void lg_take_arm(logger *lg, const void *sample, const dds_sample_info_t *info)
{
  const hexsim_ArmStates *b = sample;
  uint32_t n;
  if (!svc_take_arm(&lg->peer, &lg->pin_arm, b, info, lg->arm_next, lg->arm_last, lg->arms, &n))
    return;
  for (uint32_t j = 0; j < n; j++) {
    if (hx_records_arm(&lg->peer.sc, &lg->rec, &lg->arms[j]) < 0) {
      lg_write_failed(lg, lg->arms[j].step);
      return;
    }
    lg->arm_last = lg->arms[j].step;
    lg->arm_next = hx_msg_arm_next(&lg->peer.sc, lg->arm_last + 1);
  }
}

/* take every batch waiting on rd with take (under the peer's lock), then
 * acknowledge what is complete; after an early end only the drain takes, nothing is acked */
static void lg_on_batches(dds_entity_t rd, logger *lg,
                          void (*take)(logger *, const void *, const dds_sample_info_t *))
{
  void *ptr[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&lg->peer);
  while ((n = svc_take_loan(rd, ptr, info)) > 0) {
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && !lg->write_failed && (svc_peer_live(&lg->peer) || lg->draining))
        take(lg, ptr[i], &info[i]);
    dds_return_loan(rd, ptr, n);
  }
  if (svc_peer_live(&lg->peer))
    lg_progress(lg);
  svc_peer_unlock(&lg->peer);
}

/* listener: PlantRecords batches */
static void lg_on_rec(dds_entity_t rd, void *arg)
{
  lg_on_batches(rd, arg, lg_take_records);
}

/* listener: ArmStates batches */
static void lg_on_arm(dds_entity_t rd, void *arg)
{
  lg_on_batches(rd, arg, lg_take_arm);
}

/* data endpoints and what they must match before "ready" */
static int lg_endpoints(logger *lg)
{
  const svc_args *a = lg->peer.args;
  dds_entity_t pp = lg->peer.pp;
  svc_match m[2];
  lg->rd_rec = svc_reader_of(a, pp, &hexsim_PlantRecords_desc, "hexsim_PlantRecords",
                             SVC_QOS_STREAM, lg_on_rec, lg);
  lg->rd_arm = svc_reader_of(a, pp, &hexsim_ArmStates_desc, "hexsim_ArmStates",
                             SVC_QOS_STREAM, lg_on_arm, lg);
  m[0] = (svc_match){lg->rd_rec, 0, {"plant", NULL}, "PlantRecords"};
  m[1] = (svc_match){lg->rd_arm, 0, {"arm", NULL}, "ArmStates"};
  return svc_peer_ready(&lg->peer, m, 2);
}

/* the files for the run's scenario; 0, or -1 after telling the clock why */
static int lg_setup(logger *lg)
{
  char err[512];
  if (hx_records_open(&lg->peer.sc, &lg->rec, lg->peer.args->out_dir, err, sizeof(err)) < 0) {
    svc_peer_lock(&lg->peer);
    svc_peer_fail(&lg->peer, "--out: %s", err);
    svc_peer_unlock(&lg->peer);
    return -1;
  }
  lg->arm_next = hx_msg_arm_next(&lg->peer.sc, 0);
  return 0;
}

/* counts as RunStatus carries them ([0] accepted) */
/* every service's rejections for the summary: the others' as the clock last reported them
 * (each from its last StepAck), the logger's own as they are now (lock held) */
static void lg_rejected(const logger *lg, hx_run_summary *sum)
{
  const char *names[HX_SUM_SERVICES];
  hx_val_counts counts[HX_SUM_SERVICES];
  sum->n_services = svc_peer_verdicts(&lg->peer, names, counts, HX_SUM_SERVICES);
  for (int i = 0; i < sum->n_services; i++) {
    sum->rejected[i].name = names[i];
    sum->rejected[i].counts = counts[i];
  }
}

/* after an early end (abort, signal): take the last batches the plant and the arm write as they
 * stop, until none has come for LG_DRAIN_QUIET s (at most LG_DRAIN_MAX s), so that the files
 * keep every step that was computed */
static void lg_drain(logger *lg)
{
  double now = svc_now(), t_end = now + LG_DRAIN_MAX, t_quiet = now + LG_DRAIN_QUIET;
  int64_t rec = -2, arm = -2;
  svc_peer_lock(&lg->peer);
  lg->draining = 1;
  svc_peer_unlock(&lg->peer);
  while ((now = svc_now()) < t_end && now < t_quiet) {
    svc_peer_lock(&lg->peer);
    if (lg->rec_last != rec || lg->arm_last != arm) {
      rec = lg->rec_last;
      arm = lg->arm_last;
      t_quiet = now + LG_DRAIN_QUIET;
    }
    svc_peer_unlock(&lg->peer);
    dds_sleepfor(DDS_MSECS(10));
  }
}

/* flush the files and write the summary; returns the exit code */
static int lg_finish(logger *lg, int code)
{
  const svc_peer *p = &lg->peer;
  hx_run_summary sum;
  int completed = code == SVC_EXIT_OK;
  char why[128] = "the logger stopped";
  svc_peer_lock(&lg->peer);
  if (hx_records_close(&lg->rec) < 0) {
    if (hx_records_error(&lg->rec, why, sizeof(why)) < 0)
      snprintf(why, sizeof(why), "closing a file failed");
    svc_log(p->args->prog, "error: %s in %s", why, lg->rec.dir);
    code = SVC_EXIT_ABORT;
    completed = 0;
  }
  memset(&sum, 0, sizeof(sum));
  sum.run_id = p->args->run_id;
  sum.completed = completed;
  sum.reason = svc_peer_reason(p)[0] ? svc_peer_reason(p) : why;
  sum.steps = completed ? p->steps : p->done + 1;
  sum.wall_time = svc_peer_run_time(p);
  sum.window = p->window;
  lg_rejected(lg, &sum);
  if (hx_records_summary(&p->sc, &lg->rec, &sum) < 0) {
    svc_log(p->args->prog, "error: writing %s/summary.json failed", lg->rec.dir);
    code = SVC_EXIT_ABORT;
  }
  svc_peer_unlock(&lg->peer);
  return code;
}

/* check --out before anything else, so that a bad directory is a setup error before the run */
static int lg_check_out(const svc_args *a)
{
  char err[512];
  if (hx_records_mkdir(a->out_dir, err, sizeof(err)) < 0) {
    svc_log(a->prog, "fatal: --out %s", err);
    return -1;
  }
  return 0;
}

int main(int argc, char **argv)
{
  svc_args a;
  logger *lg;
  int r = svc_args_parse(&a, argc, argv, SVC_OPT_OUT,
                         "The hexsim logger: state.csv, arm.csv, command.csv and summary.json\n"
                         "of one run in --out DIR.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  if (lg_check_out(&a) < 0)
    return SVC_EXIT_SETUP;
  svc_signals_install();
  lg = calloc(1, sizeof(*lg));
  lg->rec.state.fd = lg->rec.arm.fd = lg->rec.cmd.fd = lg->rec.summary_fd = -1;
  lg->rec_last = lg->arm_last = -1;
  svc_peer_init(&lg->peer, &a, "logger", 0, lg_progress, lg);
  if (svc_peer_params(&lg->peer) < 0 || lg_setup(lg) < 0) {
    r = svc_peer_exit_setup(&lg->peer);
  } else {
    /* the files are open: from here on summary.json says how the run ended, also if it was
     * aborted during the start-up */
    r = lg_endpoints(lg) < 0 ? svc_peer_exit_setup(&lg->peer) : svc_peer_run(&lg->peer);
    if (r != SVC_EXIT_OK)
      lg_drain(lg);
    r = lg_finish(lg, r);
  }
  svc_peer_fini(&lg->peer);
  hx_records_release(&lg->rec);
  free(lg);
  return r;
}
