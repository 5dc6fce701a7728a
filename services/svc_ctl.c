/* svc_ctl: the DDS shell every controller process shares (svc_ctl.h). */
#include "svc_ctl.h"

#include <stdio.h>
#include <string.h>

#include "svc_msg.h"

/* answer state st with the law's command and write it (lock held); 0 or -1 */
static int svc_ctl_answer(svc_ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd = {0};
  char err[256];
  dds_return_t rc;
  if (c->law(c, st, &cmd, err, sizeof(err)) < 0) {
    svc_peer_fail(&c->peer, "%s", err);
    return -1;
  }
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if ((rc = dds_write(c->wr_cmd, &s)) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld: %s", (long long)s.step, dds_strretcode(-rc));
    return -1;
  }
  c->last = st->step;
  c->next = cmd.step + cmd.hold_steps;
  return 0;
}

/* pump: every step before the next state is done, since there is nothing to do for them
 * until their state comes (lock held). The controller notes whom it waits for only once it
 * rejected states meanwhile: then it is stuck on the plant's data, not just idle */
static void svc_ctl_pump(void *arg)
{
  svc_ctl *c = arg;
  int64_t d = c->next - 1 < c->peer.steps - 1 ? c->next - 1 : c->peer.steps - 1;
  if (d > c->peer.done)
    svc_peer_done(&c->peer, d);
  if (svc_peer_rejected_since_done(&c->peer) && c->next < c->peer.steps)
    svc_peer_wait_for(&c->peer, "plant", "VehicleState", c->next);
}

/* listener: VehicleState samples, exactly the steps the controller answers */
static void svc_ctl_on_state(dds_entity_t rd, void *arg)
{
  svc_ctl *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&c->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      hx_vehicle_msg st;
      if (!info[i].valid_data || !svc_peer_live(&c->peer) ||
          !svc_take_vehicle(&c->peer, &c->pin_state, &buf[i], &info[i], c->next, c->last, &st))
        continue;
      if (svc_ctl_answer(c, &st) < 0)
        break;
      svc_ctl_pump(c);
    }
  if (svc_peer_live(&c->peer))
    svc_ctl_pump(c);
  svc_peer_unlock(&c->peer);
}

void svc_ctl_init(svc_ctl *c, const svc_args *a, svc_ctl_law law, void *law_state)
{
  c->law = law;
  c->law_state = law_state;
  c->next = 0;
  c->last = -1;
  svc_peer_init(&c->peer, a, "controller", 0, svc_ctl_pump, c);
}

/* the two data endpoints, matched with the plant before "ready"; 0 or -1 */
static int svc_ctl_endpoints(svc_ctl *c)
{
  const svc_args *a = c->peer.args;
  dds_entity_t pp = c->peer.pp, rd;
  svc_match m[2];
  c->wr_cmd = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                            SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
  rd = svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                     SVC_QOS_STREAM, svc_ctl_on_state, c);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

int svc_ctl_run(svc_ctl *c)
{
  return svc_ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
}

void svc_ctl_command(const hx_vehicle_msg *st, int hold, int n, const double *omega,
                     const double u[4], int clamped, hx_cmd_msg *cmd)
{
  cmd->step = st->step;
  cmd->t = st->t;
  cmd->hold_steps = hold;
  cmd->n_rotors = n;
  memcpy(cmd->omega, omega, sizeof(cmd->omega));
  memcpy(cmd->u, u, sizeof(cmd->u));
  cmd->clamped = clamped;
}
