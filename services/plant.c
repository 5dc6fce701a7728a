/* hexsim-plant: the vehicle's equations of motion over DDS.
 *
 * A thin adapter over common/sim/hx_plantsim (docs/protocol.md). Step k needs
 * the grant, the arm's joint motion over step k (ArmMotion, batched) and,
 * where the held command runs out, the ActuatorCommand that starts at k; it
 * integrates [t_k, t_k+1] and writes what hx_plantsim says is due: the state
 * at t_k+1 for the controller (VehicleState, only where the next command
 * starts, and only once that step is granted: the plant answers a command
 * with the next state the controller needs), and the log records of the
 * logged steps and of the final state (PlantRecords, in batches). The start
 * (initial state, hover trim) waits for step 0's grant and motion. */
#include "svc_msg.h"
#include "svc_peer.h"
#include "svc_val.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_plantsim.h"

#define PLANT_FLUSH_AGE 0.05   /* s, records never wait longer than this while the plant waits */

/* why the plant stopped stepping */
typedef enum {
  PLANT_STEPPED = 0,   /* it did a step: go on */
  PLANT_NO_COMMAND,    /* the step needs a command that has not come yet */
  PLANT_NO_WINDOW,     /* the step is not granted, or its motion has not come */
  PLANT_STOPPED        /* the run is over, or the plant failed */
} plant_wait;

typedef struct {
  svc_peer peer;                       /* protocol side */
  dds_entity_t rd_mp;                  /* ArmMotion reader */
  dds_entity_t rd_cmd;                 /* ActuatorCommand reader */
  dds_entity_t wr_state;               /* VehicleState writer (to the controller) */
  dds_entity_t wr_rec;                 /* PlantRecords writer (to the arm and the logger) */
  hx_plantsim sim;                     /* the plant's state and integrator */
  svc_pin pin_mp;                      /* the arm's ArmMotion writer */
  svc_pin pin_cmd;                     /* the controller's ActuatorCommand writer */
  int64_t mp_next;                     /* next step whose motion is expected */
  hx_arm_motion mp[SVC_RING];          /* the arm's motion by step (ring) */
  hx_arm_motion mp_in[hexsim_MAX_BATCH]; /* one batch as taken, before it is accepted */
  int64_t cmd_next;                    /* step the next command received must start at */
  int64_t cmd_last;                    /* step of the last command accepted, -1 before */
  hx_cmd_msg cmd[SVC_RING];            /* commands by the step they start at (ring), accepted only */
  int have_cmd[SVC_RING];              /* 1 where cmd[] holds a command not yet used */
  hx_vehicle_msg held;                 /* a state for the controller whose step is not yet granted */
  int have_held;                       /* 1 while `held` waits for its grant */
  int n_pend;                          /* records waiting in pend[] */
  double pend_since;                   /* monotonic s when the oldest of them was queued */
  hexsim_PlantRecord pend[hexsim_MAX_BATCH]; /* the next PlantRecords batch */
} plant;

/* write the state for the controller: only once its step is granted, since the controller
 * starts that step as soon as it has the state and reads no grants (lock held); 0 or -1 */
static int plant_write_state(plant *p)
{
  hexsim_VehicleState s;
  dds_return_t rc;
  if (!p->have_held || p->held.step > p->peer.grant)
    return 0;
  p->have_held = 0;
  svc_vehicle_to(p->peer.args->run_id, &p->held, &s);
  if ((rc = dds_write(p->wr_state, &s)) < 0) {
    svc_peer_fail(&p->peer, "writing VehicleState %lld: %s", (long long)s.step, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* write the records waiting as one PlantRecords sample (lock held); 0 or -1 */
static int plant_flush(plant *p)
{
  hexsim_PlantRecords b;
  dds_return_t rc;
  if (p->n_pend == 0)
    return 0;
  memset(&b, 0, sizeof(b));
  snprintf(b.run_id, sizeof(b.run_id), "%s", p->peer.args->run_id);
  b.step = p->pend[0].step;
  b.records._buffer = p->pend;
  b.records._length = b.records._maximum = (uint32_t)p->n_pend;
  b.records._release = false;
  p->n_pend = 0;
  if ((rc = dds_write(p->wr_rec, &b)) < 0) {
    svc_peer_fail(&p->peer, "writing PlantRecords %lld: %s", (long long)b.step, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* queue the records a step made; write the batch once its oldest record is ack_every steps old
 * (the logger and the arm then keep up with the acknowledgements), when it is full, and with
 * the final state (lock held); 0 or -1 */
static int plant_queue(plant *p, const hx_plantsim_out *out)
{
  int last = 0;
  for (int i = 0; i < out->n_records; i++) {
    if (p->n_pend == hexsim_MAX_BATCH && plant_flush(p) < 0)
      return -1;
    if (p->n_pend == 0)
      p->pend_since = svc_now();
    svc_record_to(p->peer.args->run_id, &out->record[i], &p->pend[p->n_pend++]);
    last |= out->record[i].step == p->peer.steps;
  }
  if (p->n_pend > 0 && (last || p->n_pend == hexsim_MAX_BATCH ||
                        p->sim.next - p->pend[0].step >= p->peer.ack_every))
    return plant_flush(p);
  return 0;
}

/* write what a start or step made: the controller's state first, it is on the critical path
 * (lock held); 0 or -1 */
static int plant_write(plant *p, const hx_plantsim_out *out)
{
  if (out->send_state) {
    p->held = out->state;
    p->have_held = 1;
    if (plant_write_state(p) < 0)
      return -1;
  }
  return plant_queue(p, out);
}

/* initial state from step 0's motion; VehicleState 0 out (lock held) */
static void plant_start(plant *p)
{
  hx_plantsim_out out;
  char err[256];
  if (hx_plantsim_start(&p->peer.sc, &p->sim, &p->mp[0], &out, err, sizeof(err)) < 0) {
    svc_peer_fail(&p->peer, "%s", err);
    return;
  }
  plant_write(p, &out);
}

/* integrate step k = sim.next if the grant and the data allow (lock held) */
static plant_wait plant_step(plant *p)
{
  int64_t k = p->sim.next;
  int i = (int)(k % SVC_RING);
  const hx_cmd_msg *cmd = NULL;
  hx_plantsim_out out;
  char err[256];
  if (k < 0 || k >= p->peer.steps || !svc_peer_live(&p->peer))
    return PLANT_STOPPED;
  if (k > p->peer.grant || k >= p->mp_next)
    return PLANT_NO_WINDOW;
  if (hx_plantsim_needs_command(&p->sim)) {
    if (!p->have_cmd[i] || p->cmd[i].step != k)
      return PLANT_NO_COMMAND;
    cmd = &p->cmd[i];
    p->have_cmd[i] = 0;
  }
  if (hx_plantsim_step(&p->peer.sc, &p->sim, cmd, &p->mp[i], &out, err, sizeof(err)) < 0) {
    svc_peer_fail(&p->peer, "%s", err);
    return PLANT_STOPPED;
  }
  if (plant_write(p, &out) < 0)
    return PLANT_STOPPED;
  svc_peer_done(&p->peer, k);
  return PLANT_STEPPED;
}

/* pump: do every step the data and the grant allow (lock held). Records still waiting go out
 * when the plant has to wait for the window: the acknowledgements that open it may need them.
 * A wait for the controller's command is normally short and does not depend on them; if it
 * lasts (the main loop pumps every 100 ms), they go out too, so that the logger's and the arm's
 * acknowledgements do not make them look like the ones holding the run back */
static void plant_pump(void *arg)
{
  plant *p = arg;
  plant_wait w;
  if (p->sim.next < 0 && p->peer.grant >= 0 && p->mp_next > 0)
    plant_start(p);
  if (plant_write_state(p) < 0)
    return;
  while ((w = plant_step(p)) == PLANT_STEPPED)
    ;
  /* the state is out: while the controller answers, do what the next step can do without
   * its command */
  if (w == PLANT_NO_COMMAND && p->sim.next < p->mp_next)
    hx_plantsim_prepare(&p->peer.sc, &p->sim, &p->mp[p->sim.next % SVC_RING]);
  /* whom the plant waits for, should it stay stuck: the controller's command, or the arm's
   * motion (a missing grant is the clock's to know) */
  if (w == PLANT_NO_COMMAND)
    svc_peer_wait_for(&p->peer, "controller", "ActuatorCommand", p->sim.next);
  else if (w == PLANT_NO_WINDOW && p->sim.next >= 0 && p->sim.next <= p->peer.grant &&
           p->sim.next >= p->mp_next)
    svc_peer_wait_for(&p->peer, "arm", "ArmMotion", p->mp_next);
  else if (p->sim.next < 0 && p->peer.grant >= 0 && p->mp_next == 0)
    svc_peer_wait_for(&p->peer, "arm", "ArmMotion", 0);
  else
    svc_peer_wait(&p->peer, NULL);
  if (svc_peer_live(&p->peer) && p->n_pend > 0 &&
      (w == PLANT_NO_WINDOW || svc_now() - p->pend_since > PLANT_FLUSH_AGE))
    plant_flush(p);
}

/* one ArmMotion batch: steps step..step+n-1, in order after the last one; stored only once
 * the whole batch is valid (lock held) */
static void plant_take_batch(plant *p, const hexsim_ArmMotion *b, const dds_sample_info_t *info)
{
  uint32_t n;
  if (!svc_take_motion(&p->peer, &p->pin_mp, b, info, p->mp_next, p->mp_in, &n))
    return;
  for (uint32_t j = 0; j < n; j++)
    p->mp[(b->step + (int64_t)j) % SVC_RING] = p->mp_in[j];
  p->mp_next += n;
}

/* listener: ArmMotion batches (a sequence, so taken on loan) */
static void plant_on_mp(dds_entity_t rd, void *arg)
{
  plant *p = arg;
  void *ptr[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&p->peer);
  while ((n = svc_take_loan(rd, ptr, info)) > 0) {
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && svc_peer_live(&p->peer))
        plant_take_batch(p, ptr[i], &info[i]);
    dds_return_loan(rd, ptr, n);
  }
  plant_pump(p);
  svc_peer_unlock(&p->peer);
}

/* listener: ActuatorCommand samples, each starting where the last one's hold ends. A command is
 * stored (and can reach the integrator) only once accepted: validated in full, from the
 * controller's writer */
static void plant_on_cmd(dds_entity_t rd, void *arg)
{
  plant *p = arg;
  hexsim_ActuatorCommand buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n = SVC_TAKE_MAX;
  svc_peer_lock(&p->peer);
  /* a take that returned fewer than it could emptied the reader: no second, empty one on the
   * step's critical path (a sample stored after it calls this listener again, svc_dds.h) */
  while (n == SVC_TAKE_MAX && (n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      hx_cmd_msg cmd;
      int slot;
      if (!info[i].valid_data || !svc_peer_live(&p->peer) ||
          !svc_take_cmd(&p->peer, &p->pin_cmd, &buf[i], &info[i], p->cmd_next, p->cmd_last, &cmd))
        continue;
      slot = (int)(cmd.step % SVC_RING);
      p->cmd[slot] = cmd;
      p->have_cmd[slot] = 1;
      p->cmd_last = cmd.step;
      p->cmd_next = cmd.step + cmd.hold_steps;
    }
  plant_pump(p);
  svc_peer_unlock(&p->peer);
}

/* data endpoints and what they must match before "ready" */
static int plant_endpoints(plant *p)
{
  const svc_args *a = p->peer.args;
  dds_entity_t pp = p->peer.pp;
  int depth = SVC_DEPTH(p->peer.window);
  svc_match m[4];
  p->wr_state = svc_writer_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                              SVC_QOS_STREAM, depth);
  p->wr_rec = svc_writer_of(a, pp, &hexsim_PlantRecords_desc, "hexsim_PlantRecords",
                            SVC_QOS_STREAM, depth);
  p->rd_mp = svc_reader_of(a, pp, &hexsim_ArmMotion_desc, "hexsim_ArmMotion",
                           SVC_QOS_STREAM, plant_on_mp, p);
  p->rd_cmd = svc_reader_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                            SVC_QOS_STREAM, plant_on_cmd, p);
  m[0] = (svc_match){p->wr_state, 1, {"controller", NULL}, "VehicleState"};
  m[1] = (svc_match){p->wr_rec, 1, {"arm", "logger", NULL}, "PlantRecords"};
  m[2] = (svc_match){p->rd_mp, 0, {"arm", NULL}, "ArmMotion"};
  m[3] = (svc_match){p->rd_cmd, 0, {"controller", NULL}, "ActuatorCommand"};
  return svc_peer_ready(&p->peer, m, 4);
}

/* the plant for the run's scenario (its integrator); 0, or -1 after telling the clock why */
static int plant_setup(plant *p)
{
  char err[256];
  if (hx_plantsim_init(&p->peer.sc, &p->sim, err, sizeof(err)) < 0) {
    svc_peer_lock(&p->peer);
    svc_peer_fail(&p->peer, "integrator: %s", err);
    svc_peer_unlock(&p->peer);
    return -1;
  }
  return 0;
}

/* the run ended early: still write the records waiting (at most ack_every steps of them), so
 * that the log keeps every step integrated; the logger drains them before it closes its files */
static void plant_flush_last(plant *p)
{
  svc_peer_lock(&p->peer);
  if (p->n_pend > 0) {
    int64_t last = p->pend[p->n_pend - 1].step;
    if (plant_flush(p) == 0 && !p->peer.args->quiet)
      svc_log(p->peer.args->prog, "run %s ended early: records through step %lld written",
              p->peer.args->run_id, (long long)last);
  }
  svc_peer_unlock(&p->peer);
}

int main(int argc, char **argv)
{
  svc_args a;
  plant *p;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim plant: integrates the vehicle (scenario from the clock's\n"
                         "RunParams), answers each ActuatorCommand with the next VehicleState.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  p = calloc(1, sizeof(*p));
  p->sim.next = -1;
  p->cmd_last = -1;
  svc_peer_init(&p->peer, &a, "plant", SVC_PEER_GRANTS, plant_pump, p);
  if (svc_peer_params(&p->peer) < 0 || plant_setup(p) < 0 || plant_endpoints(p) < 0)
    r = svc_peer_exit_setup(&p->peer);
  else if ((r = svc_peer_run(&p->peer)) != SVC_EXIT_OK)
    plant_flush_last(p);
  svc_peer_fini(&p->peer);
  hx_plantsim_free(&p->sim);
  free(p);
  return r;
}
