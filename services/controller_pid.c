/* hexsim-controller-pid: the paper's four PIDs over DDS.
 *
 * At its own period P (scenario ctrl_period, in base steps) it answers
 * VehicleState k (k a multiple of P) with an ActuatorCommand that holds for
 * steps k..k+P-1: references from the scenario (hx_traj), the four loops
 * (hx_paperctl_update), the mixer (hx_mix) and the rotor limits
 * (hx_rotor_clamp). With init.trim the loops start preloaded at the hover
 * trim (hx_dyn_trim + hx_paperctl_start). Any program that writes the same
 * ActuatorCommand as participant "controller" can replace it. */
#include "svc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t rd_state;         /* VehicleState reader */
  dds_entity_t wr_cmd;           /* ActuatorCommand writer */
  int period;                    /* P, base steps per update */
  hx_paperctl_state pid;         /* the four loops */
  int64_t st_next;               /* next VehicleState expected */
  int64_t next;                  /* next step to handle */
  double meas[SVC_RING][4];      /* altitude m, roll, pitch, yaw rad, by step (ring) */
} ctl;

/* references at t: altitude m, roll, pitch, yaw rad */
static void ctl_refs(const hx_scenario *sc, double t, double ref[4])
{
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_traj_eval(&sc->ref[i], t, &ref[i], NULL, NULL);
}

/* trimmed start from the mass properties at t = 0 (lock held); 0 or -1 */
static int ctl_start(ctl *c, const double ref[4], const double meas[4])
{
  const hx_scenario *sc = &c->peer.sc;
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  double u[4], omega[HX_MAX_ROTORS];
  hx_massprops raw, mp;
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval(&sc->joint[j], 0.0, &q[j], &qd[j], &qdd[j]);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  if (hx_dyn_trim(&sc->plant, &mp, u, omega) < 0) {
    svc_peer_fail(&c->peer, "no hover trim within the rotor limits (init.trim)");
    return -1;
  }
  hx_paperctl_start(&sc->pid, &c->pid, u, ref, meas);
  return 0;
}

/* answer VehicleState k with a command (lock held); 0 or -1 */
static int ctl_update(ctl *c, int64_t k)
{
  const hx_scenario *sc = &c->peer.sc;
  const double *meas = c->meas[k % SVC_RING];
  hexsim_ActuatorCommand cmd;
  double ref[4];
  dds_return_t rc;
  memset(&cmd, 0, sizeof(cmd));
  strcpy(cmd.run_id, c->peer.args->run_id);
  cmd.step = k;
  cmd.t = (double)k * c->peer.dt;
  cmd.hold_steps = c->period;
  cmd.n_rotors = sc->plant.rotor.n;
  ctl_refs(sc, cmd.t, ref);
  if (k == 0 && sc->init_trim && ctl_start(c, ref, meas) < 0)
    return -1;
  hx_paperctl_update(&sc->pid, &c->pid, ref, meas, c->period * c->peer.dt, cmd.u);
  hx_mix(&sc->plant.rotor, cmd.u, cmd.omega);
  cmd.clamped = hx_rotor_clamp(&sc->plant.rotor, cmd.omega);
  if ((rc = dds_write(c->wr_cmd, &cmd)) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld: %s", (long long)k, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* pump: handle every granted step whose state is in (lock held) */
static void ctl_pump(void *arg)
{
  ctl *c = arg;
  while (c->next < c->peer.steps && c->next < c->st_next && c->next <= c->peer.grant &&
         svc_peer_live(&c->peer)) {
    if (c->next % c->period == 0 && ctl_update(c, c->next) < 0)
      return;
    svc_peer_done(&c->peer, c->next++);
  }
}

/* listener: VehicleState samples, in step order */
static void ctl_on_state(dds_entity_t rd, void *arg)
{
  ctl *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&c->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      double *m;
      if (!info[i].valid_data || !svc_peer_live(&c->peer))
        continue;
      if (svc_peer_check(&c->peer, buf[i].run_id, buf[i].step, c->st_next, "VehicleState") < 0)
        break;
      m = c->meas[c->st_next % SVC_RING];
      m[HX_LOOP_ALT] = buf[i].altitude;
      m[HX_LOOP_ROLL] = buf[i].euler[0];
      m[HX_LOOP_PITCH] = buf[i].euler[1];
      m[HX_LOOP_YAW] = buf[i].euler[2];
      c->st_next++;
    }
  ctl_pump(c);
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
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", "logger", NULL}, "ActuatorCommand"};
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
  svc_peer_init(&c->peer, &a, "controller", ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    svc_peer_fini(&c->peer);
    free(c);
    return SVC_EXIT_SETUP;
  }
  c->period = c->peer.sc.ctrl_period > 0 ? c->peer.sc.ctrl_period : 1;
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_pid_reset(&c->pid.loop[i]);
  if (ctl_endpoints(c) < 0) {
    svc_peer_fini(&c->peer);
    free(c);
    return SVC_EXIT_SETUP;
  }
  r = svc_peer_run(&c->peer);
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}
