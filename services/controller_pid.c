/* hexsim-controller-pid: the paper's four PIDs over DDS.
 *
 * A thin adapter over common/ctl/hx_ctlsim (docs/protocol.md). The plant sends
 * VehicleState only at the steps a command starts, and only once they are
 * granted, so every state this service gets is one it answers at once: it
 * writes the ActuatorCommand k that holds for its period P (the scenario's
 * controller.period). Between its updates it has nothing to do, and says so
 * in its acknowledgements. Any program that writes the same ActuatorCommand
 * as participant "controller" can replace it, with a period of its own (the
 * command carries its hold). */
#include "svc_ctl.h"

#include <stdlib.h>

#include "hx_ctlsim.h"

/* the law: the paper's four loops on the state at t_k (lock held); 0, or -1 with the reason */
static int pid_law(svc_ctl *c, const hx_vehicle_msg *st, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  return hx_ctlsim_update(&c->peer.sc, c->law_state, st, cmd, err, errlen);
}

int main(int argc, char **argv)
{
  svc_args a;
  svc_ctl *c;
  hx_ctlsim *sim;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim PID controller: the paper's four loops at the scenario's\n"
                         "ctrl_period, answering VehicleState with ActuatorCommand.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  sim = calloc(1, sizeof(*sim));
  svc_ctl_init(c, &a, pid_law, sim);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else {
    hx_ctlsim_init(&c->peer.sc, sim);
    r = svc_ctl_run(c);
  }
  svc_peer_fini(&c->peer);
  free(sim);
  free(c);
  return r;
}
