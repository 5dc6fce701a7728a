/* hexsim-arm: the arm as a disturbance generator over DDS.
 *
 * A thin adapter over common/sim/hx_armsim (docs/protocol.md). The arm's motion
 * is prescribed, so it computes the joints' motion over every granted step
 * (angles, rates, accelerations at both ends) ahead of the plant and sends
 * it in batches (ArmMotion: one sample for all the steps a grant opens, at
 * most MAX_BATCH); the plant evaluates the mass properties from it. For each batch of the
 * plant's records (PlantRecords: they carry the vehicle's motion at the logged
 * steps) it answers with one batch of its own records (ArmStates): joints,
 * mass properties and the disturbance wrench at each logged step, which only
 * the logger reads. */
#include "svc_msg.h"
#include "svc_peer.h"
#include "svc_val.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t rd_rec;           /* PlantRecords reader */
  dds_entity_t wr_mp;            /* ArmMotion writer */
  dds_entity_t wr_arm;           /* ArmStates writer */
  int64_t mp_next;               /* next step whose motion is to be sent */
  hx_arm_motion motion;          /* the motion of step mp_next - 1 (the next one starts at its end) */
  int64_t rec_next;              /* next PlantRecord step expected */
  int64_t rec_last;              /* step of the last PlantRecord taken, -1 before */
  svc_pin pin_rec;               /* the plant's PlantRecords writer */
  hx_plant_record recs[hexsim_MAX_BATCH];   /* one PlantRecords batch as taken */
  hexsim_JointMotion batch[hexsim_MAX_BATCH]; /* the sequence buffer of one ArmMotion sample */
  hexsim_ArmState states[hexsim_MAX_BATCH];  /* the sequence buffer of one ArmStates sample */
} armsvc;

/* compute and write the motion of steps mp_next..last in one sample (lock held); 0 or -1 */
static int arm_write_batch(armsvc *s, int64_t last)
{
  hexsim_ArmMotion b;
  dds_return_t rc;
  uint32_t n = (uint32_t)(last - s->mp_next + 1);
  memset(&b, 0, sizeof(b));
  snprintf(b.run_id, sizeof(b.run_id), "%s", s->peer.args->run_id);
  b.step = s->mp_next;
  hx_arm_motion m = s->motion;
  for (uint32_t j = 0; j < n; j++) {
    int64_t k = s->mp_next + (int64_t)j;
    hx_arm_motion prev = m;
    if (k > 0)
      hx_armsim_motion_next(&s->peer.sc, k, &prev, &m);
    else
      hx_armsim_motion(&s->peer.sc, k, &m);
    svc_motion_to(&m, &s->batch[j]);
  }
  b.motion._buffer = s->batch;
  b.motion._length = b.motion._maximum = n;
  b.motion._release = false;
  if ((rc = dds_write(s->wr_mp, &b)) < 0) {
    svc_peer_fail(&s->peer, "writing ArmMotion %lld: %s", (long long)b.step, dds_strretcode(-rc));
    return -1;
  }
  s->mp_next += n;
  s->motion = m;
  return 0;
}

/* the arm's states of the logged steps in one PlantRecords batch (a valid one: a rejected
 * batch is counted and dropped), as one ArmStates sample (lock held); 0 or -1 */
static int arm_answer_batch(armsvc *s, const hexsim_PlantRecords *b, const dds_sample_info_t *info)
{
  hexsim_ArmStates out;
  dds_return_t rc;
  uint32_t n = 0, nrec;
  if (!svc_take_records(&s->peer, &s->pin_rec, b, info, s->rec_next, s->rec_last, s->recs, &nrec))
    return 0;
  for (uint32_t j = 0; j < nrec; j++) {
    const hx_plant_record *pr = &s->recs[j];
    hx_arm_msg am;
    s->rec_last = pr->step;
    s->rec_next = hx_msg_record_next(&s->peer.sc, pr->step + 1);
    if (pr->step >= s->peer.steps)
      continue;
    hx_armsim_record(&s->peer.sc, pr->step, &pr->state, &am);
    svc_arm_to(&am, &s->states[n++]);
  }
  if (n == 0)
    return 0;
  memset(&out, 0, sizeof(out));
  snprintf(out.run_id, sizeof(out.run_id), "%s", s->peer.args->run_id);
  out.step = s->states[0].step;
  out.states._buffer = s->states;
  out.states._length = out.states._maximum = n;
  out.states._release = false;
  if ((rc = dds_write(s->wr_arm, &out)) < 0) {
    svc_peer_fail(&s->peer, "writing ArmStates %lld: %s", (long long)out.step, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* acknowledge: done through k when the motion through k is out and so is the record
 * of every logged step <= k (lock held) */
static void arm_progress(armsvc *s)
{
  int64_t d = s->mp_next - 1, r = hx_msg_arm_next(&s->peer.sc, s->rec_next) - 1;
  int by_records = r < d;
  if (r < d)
    d = r;
  if (d > s->peer.done)
    svc_peer_done(&s->peer, d);
  /* held back by the plant's records (the motion only waits for the clock's grant) */
  if (by_records && d < s->peer.steps - 1)
    svc_peer_wait_for(&s->peer, "plant", "PlantRecords", s->rec_next);
  else
    svc_peer_wait(&s->peer, NULL);
}

/* pump: the motion as far as granted, in batches (lock held) */
static void arm_pump(void *arg)
{
  armsvc *s = arg;
  int64_t end = s->peer.grant < s->peer.steps - 1 ? s->peer.grant : s->peer.steps - 1;
  while (s->mp_next <= end && svc_peer_live(&s->peer)) {
    int64_t last = s->mp_next + hexsim_MAX_BATCH - 1;
    if (arm_write_batch(s, last < end ? last : end) < 0)
      return;
  }
  if (svc_peer_live(&s->peer))
    arm_progress(s);
}

/* listener: PlantRecords batches (logged steps and the final state, in step order) */
static void arm_on_rec(dds_entity_t rd, void *arg)
{
  armsvc *s = arg;
  void *ptr[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&s->peer);
  while ((n = svc_take_loan(rd, ptr, info)) > 0) {
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && svc_peer_live(&s->peer) && arm_answer_batch(s, ptr[i], &info[i]) < 0)
        break;
    dds_return_loan(rd, ptr, n);
  }
  arm_pump(s);
  svc_peer_unlock(&s->peer);
}

/* data endpoints and what they must match before "ready" */
static int arm_endpoints(armsvc *s)
{
  const svc_args *a = s->peer.args;
  dds_entity_t pp = s->peer.pp;
  int depth = SVC_DEPTH(s->peer.window);
  svc_match m[3];
  s->wr_mp = svc_writer_of(a, pp, &hexsim_ArmMotion_desc, "hexsim_ArmMotion",
                           SVC_QOS_STREAM, depth);
  s->wr_arm = svc_writer_of(a, pp, &hexsim_ArmStates_desc, "hexsim_ArmStates",
                            SVC_QOS_STREAM, depth);
  s->rd_rec = svc_reader_of(a, pp, &hexsim_PlantRecords_desc, "hexsim_PlantRecords",
                            SVC_QOS_STREAM, arm_on_rec, s);
  m[0] = (svc_match){s->wr_mp, 1, {"plant", NULL}, "ArmMotion"};
  m[1] = (svc_match){s->wr_arm, 1, {"logger", NULL}, "ArmStates"};
  m[2] = (svc_match){s->rd_rec, 0, {"plant", NULL}, "PlantRecords"};
  return svc_peer_ready(&s->peer, m, 3);
}

int main(int argc, char **argv)
{
  svc_args a;
  armsvc *s;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim arm: joint trajectories, their motion over each step\n"
                         "(ArmMotion, ahead of the plant) and the logged ArmStates with the\n"
                         "disturbance wrench.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  s = calloc(1, sizeof(*s));
  s->rec_last = -1;
  svc_peer_init(&s->peer, &a, "arm", SVC_PEER_GRANTS, arm_pump, s);
  if (svc_peer_params(&s->peer) < 0 || arm_endpoints(s) < 0) {
    r = svc_peer_exit_setup(&s->peer);
  } else {
    r = svc_peer_run(&s->peer);
  }
  svc_peer_fini(&s->peer);
  free(s);
  return r;
}
