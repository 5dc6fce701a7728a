/* hexsim-controller-template: the smallest controller, to copy and start your own from.
 *
 * The contract (docs/controllers.md): the plant sends VehicleState k only at the steps a
 * command starts (k = 0, P, 2P, ...; P = the scenario's controller.period) and only once
 * step k is granted; the controller answers each one at once with ActuatorCommand k, which
 * holds for hold_steps = P base steps. So a controller reads no StepGrant: it only answers
 * the states it gets. This one holds the hover trim speeds of the vehicle at t = 0 and adds
 * a tiny altitude PD loop on the collective, towards the scenario's altitude reference.
 * Replace ctl_law with your own law; keep the rest. */
#include "svc_msg.h"
#include "svc_peer.h"
#include "svc_val.h"

#include <stdlib.h>

#include "hx_armsim.h"
#include "hx_ctlsim.h"
#include "hx_dyn.h"

#define ALT_KP 5.0   /* rad/s of u_T per m of altitude error */
#define ALT_KD 5.0   /* rad/s of u_T per m/s of climb rate */

typedef struct {
  svc_peer peer;          /* protocol side: params, acknowledgements, run status */
  dds_entity_t wr_cmd;    /* ActuatorCommand writer */
  int hold;               /* P, base steps each command holds for */
  int64_t next;           /* step of the next state expected (a multiple of P) */
  int64_t last;           /* step of the last state answered, -1 before */
  svc_pin pin_state;      /* the plant's VehicleState writer: states from any other are rejected */
  double u_trim[4];       /* rad/s, hover trim virtual inputs (u_T, u_p, u_r, u_y) */
} ctl;

/* hover trim at step 0's arm pose, computed from the scenario; 0 or -1 */
static int ctl_trim(const hx_scenario *sc, double u[4])
{
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  double omega[HX_MAX_ROTORS];
  hx_massprops raw, mp;
  hx_armsim_joints(sc, 0, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  return hx_dyn_trim(&sc->plant, &mp, u, omega);
}

/* the control law: the command for the state st (your code goes here) */
static void ctl_law(const ctl *c, const hx_vehicle_msg *st, hx_cmd_msg *cmd)
{
  const hx_scenario *sc = &c->peer.sc;
  double alt_ref;
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], st->t, &alt_ref, NULL, NULL);
  for (int i = 0; i < 4; i++)
    cmd->u[i] = c->u_trim[i];
  cmd->u[0] += ALT_KP * (alt_ref - st->altitude) - ALT_KD * (-st->vel_o[2]);
  hx_mix(&sc->plant.rotor, cmd->u, cmd->omega);
  cmd->clamped = hx_rotor_clamp(&sc->plant.rotor, cmd->omega);
}

/* answer state k with command k, held for P steps, and write it (lock held); 0 or -1 */
static int ctl_answer(ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd = {0};
  cmd.step = st->step;
  cmd.t = st->t;
  cmd.hold_steps = c->hold;
  cmd.n_rotors = c->peer.sc.plant.rotor.n;
  ctl_law(c, st, &cmd);
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if (dds_write(c->wr_cmd, &s) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld", (long long)s.step);
    return -1;
  }
  c->last = st->step;
  c->next = st->step + c->hold;
  return 0;
}

/* pump: every step before the next state is done, there is nothing to do for them (lock held) */
static void ctl_pump(void *arg)
{
  ctl *c = arg;
  int64_t d = c->next - 1 < c->peer.steps - 1 ? c->next - 1 : c->peer.steps - 1;
  if (d > c->peer.done)
    svc_peer_done(&c->peer, d);
}

/* listener: each VehicleState is a state to answer, in order */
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
      /* validated (run, numbers, step, writer) and counted; a rejected state is not answered */
      if (!info[i].valid_data || !svc_peer_live(&c->peer) ||
          !svc_take_vehicle(&c->peer, &c->pin_state, &buf[i], &info[i], c->next, c->last, &st))
        continue;
      if (ctl_answer(c, &st) < 0)
        break;
      ctl_pump(c);
    }
  svc_peer_unlock(&c->peer);
}

/* the two data endpoints, matched with the plant before "ready"; 0 or -1 */
static int ctl_endpoints(ctl *c)
{
  const svc_args *a = c->peer.args;
  dds_entity_t pp = c->peer.pp, rd;
  svc_match m[2];
  c->wr_cmd = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                            SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
  rd = svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                     SVC_QOS_STREAM, ctl_on_state, c);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

int main(int argc, char **argv)
{
  svc_args a;
  ctl *c;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "A template controller: hover trim plus an altitude PD loop.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  c->last = -1;
  svc_peer_init(&c->peer, &a, "controller", 0, ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else if (ctl_trim(&c->peer.sc, c->u_trim) < 0) {
    svc_peer_lock(&c->peer);
    svc_peer_fail(&c->peer, "no hover trim within the rotor limits");
    svc_peer_unlock(&c->peer);
    r = svc_peer_exit_setup(&c->peer);
  } else {
    c->hold = hx_scenario_hold(&c->peer.sc);
    r = ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}
