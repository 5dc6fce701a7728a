/* hexsim-controller-pid: the paper's four PIDs over DDS.
 *
 * A thin adapter over common/hx_ctlsim (docs/protocol.md). The plant sends
 * VehicleState only at the steps a command starts, and only once they are
 * granted, so every state this service gets is one it answers at once: it
 * writes the ActuatorCommand k that holds for its period P (the scenario's
 * controller.period). Between its updates it has nothing to do, and says so
 * in its acknowledgements. Any program that writes the same ActuatorCommand
 * as participant "controller" can replace it, with a period of its own (the
 * command carries its hold). */
#include "svc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_ctlsim.h"

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t rd_state;         /* VehicleState reader */
  dds_entity_t wr_cmd;           /* ActuatorCommand writer */
  hx_ctlsim sim;                 /* the four loops and the next update's step */
} ctl;

/* answer the state at t_k with the command for steps k..k+P-1 (lock held); 0 or -1 */
static int ctl_update(ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd;
  dds_return_t rc;
  char err[256];
  if (hx_ctlsim_update(&c->peer.sc, &c->sim, st, &cmd, err, sizeof(err)) < 0) {
    svc_peer_fail(&c->peer, "%s", err);
    return -1;
  }
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if ((rc = dds_write(c->wr_cmd, &s)) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld: %s", (long long)s.step, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* pump: every step before the next update is done, since there is nothing to do for them
 * until their state comes (lock held) */
static void ctl_pump(void *arg)
{
  ctl *c = arg;
  int64_t d = c->sim.next - 1 < c->peer.steps - 1 ? c->sim.next - 1 : c->peer.steps - 1;
  if (d > c->peer.done)
    svc_peer_done(&c->peer, d);
}

/* listener: VehicleState samples, exactly the steps the controller answers. The plant sends
 * state k only once step k is granted, so the controller needs no grants of its own. */
static void ctl_on_state(dds_entity_t rd, void *arg)
{
  ctl *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&c->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      hx_vehicle_msg st;
      if (!info[i].valid_data || !svc_peer_live(&c->peer))
        continue;
      if (svc_peer_check(&c->peer, buf[i].run_id, buf[i].step, c->sim.next, "VehicleState") < 0)
        break;
      svc_vehicle_from(&buf[i], &st);
      if (ctl_update(c, &st) < 0)
        break;
      ctl_pump(c);
    }
  svc_peer_unlock(&c->peer);
}

/* data endpoints and what they must match before "ready" */
static int ctl_endpoints(ctl *c)
{
  const svc_args *a = c->peer.args;
  dds_entity_t pp = c->peer.pp;
  dds_listener_t *l;
  svc_match m[2];
  c->wr_cmd = svc_writer(a, pp, svc_topic(a, pp, &hexsim_ActuatorCommand_desc,
                                          "hexsim_ActuatorCommand", SVC_QOS_STREAM), SVC_QOS_STREAM,
                         SVC_DEPTH(c->peer.window));
  l = svc_data_listener(ctl_on_state, c);
  c->rd_state = svc_reader(a, pp, svc_topic(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                                            SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){c->rd_state, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

int main(int argc, char **argv)
{
  svc_args a;
  ctl *c;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim PID controller: the paper's four loops at the scenario's\n"
                         "ctrl_period, answering VehicleState with ActuatorCommand.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  svc_peer_init(&c->peer, &a, "controller", 0, ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else {
    hx_ctlsim_init(&c->peer.sc, &c->sim);
    r = ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}
