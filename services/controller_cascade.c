/* hexsim-controller-cascade: the cascade controller (common/hx_cascade) over DDS.
 *
 * Same contract as hexsim-controller-pid (docs/controllers.md): it answers each VehicleState k
 * (k = 0, P, 2P, ...; P = controller.period) with ActuatorCommand k held for P steps, and reads
 * no StepGrant. Gains: hx_cascade_defaults from the scenario. Reference: O holds the horizontal
 * position it had at step 0 and the scenario's altitude reference (with its rate and
 * acceleration as feed-forward); heading from the yaw reference.
 *
 * --massprops turns use_massprops on, with the arm's mass properties of step k computed here by
 * hx_armsim_massprops, the very function the arm calls for its ArmMassProps samples (the arm's
 * motion is prescribed by the scenario), rather than read from that topic: the start-up
 * barrier makes only the arm's writer match the plant (docs/controllers.md, "Mass properties"). */
#include "svc.h"

#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_cascade.h"
#include "hx_ctlsim.h"

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t wr_cmd;           /* ActuatorCommand writer */
  hx_cascade_cfg cfg;            /* gains, from the scenario */
  hx_cascade_state st;           /* integrators, filters, the held command */
  int hold;                      /* P, base steps each command holds for */
  int64_t next;                  /* step of the next state expected (a multiple of P) */
  double xy0[2];                 /* m, horizontal position of O at step 0: the reference */
} ctl;

/* the reference at t: hold O's start position horizontally, follow the altitude reference */
static void ctl_ref(const ctl *c, double t, hx_cascade_ref *ref)
{
  const hx_scenario *sc = &c->peer.sc;
  double alt, alt_d, alt_dd;
  memset(ref, 0, sizeof(*ref));
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], t, &alt, &alt_d, &alt_dd);
  hx_traj_eval(&sc->ref[HX_LOOP_YAW], t, &ref->yaw, NULL, NULL);
  ref->pos[0] = c->xy0[0];
  ref->pos[1] = c->xy0[1];
  ref->pos[2] = -alt;
  ref->vel[2] = -alt_d;
  ref->acc[2] = -alt_dd;
}

/* answer state st with its command and write it (lock held); 0 or -1 */
static int ctl_answer(ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd = {0};
  hx_cascade_meas meas;
  hx_cascade_ref ref;
  hx_cascade_out out;
  hx_massprops mp;
  if (st->step == 0)
    memcpy(c->xy0, st->pos_o, sizeof(c->xy0));
  memcpy(meas.pos, st->pos_o, sizeof(meas.pos));
  memcpy(meas.vel, st->vel_o, sizeof(meas.vel));
  memcpy(meas.q, st->quat, sizeof(meas.q));
  memcpy(meas.rate, st->rates, sizeof(meas.rate));
  ctl_ref(c, st->t, &ref);
  if (c->cfg.use_massprops)
    hx_armsim_massprops(&c->peer.sc, st->step, &mp);
  hx_cascade_update(&c->cfg, &c->st, &meas, &ref, c->cfg.use_massprops ? &mp : NULL,
                    c->hold * c->peer.dt, &out);
  cmd.step = st->step;
  cmd.t = st->t;
  cmd.hold_steps = c->hold;
  cmd.n_rotors = out.n;
  memcpy(cmd.omega, out.omega, sizeof(cmd.omega));
  memcpy(cmd.u, out.u, sizeof(cmd.u));
  cmd.clamped = out.clamped;
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if (dds_write(c->wr_cmd, &s) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld", (long long)s.step);
    return -1;
  }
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

/* listener: VehicleState samples, exactly the steps the controller answers */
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
      if (svc_peer_check(&c->peer, buf[i].run_id, buf[i].step, c->next, "VehicleState") < 0)
        break;
      svc_vehicle_from(&buf[i], &st);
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
  dds_listener_t *l = svc_data_listener(ctl_on_state, c);
  svc_match m[2];
  c->wr_cmd = svc_writer(a, pp, svc_topic(a, pp, &hexsim_ActuatorCommand_desc,
                                          "hexsim_ActuatorCommand", SVC_QOS_STREAM),
                         SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
  rd = svc_reader(a, pp, svc_topic(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                                   SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

/* take this service's own option --massprops out of argv; returns 1 if it was there */
static int take_massprops(int *argc, char **argv)
{
  int found = 0, j = 1;
  for (int i = 1; i < *argc; i++) {
    if (strcmp(argv[i], "--massprops") == 0)
      found = 1;
    else
      argv[j++] = argv[i];
  }
  *argc = j;
  argv[j] = NULL;
  return found;
}

int main(int argc, char **argv)
{
  svc_args a;
  ctl *c;
  int massprops = take_massprops(&argc, argv);
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The cascade controller (position, attitude, rate, allocation), gains\n"
                         "from the scenario's vehicle. --massprops: feed the arm's mass properties\n"
                         "forward (use_massprops).");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  svc_peer_init(&c->peer, &a, "controller", 0, ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else if (hx_cascade_defaults(&c->peer.sc, &c->cfg) < 0) {
    svc_peer_lock(&c->peer);
    svc_peer_fail(&c->peer, "the cascade cannot hover this vehicle (hx_cascade_defaults)");
    svc_peer_unlock(&c->peer);
    r = svc_peer_exit_setup(&c->peer);
  } else {
    c->cfg.use_massprops = massprops;
    c->hold = hx_ctlsim_hold(&c->peer.sc);
    hx_cascade_reset(&c->cfg, &c->st);
    r = ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}
