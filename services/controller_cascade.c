/* hexsim-controller-cascade: the cascade controller (common/laws/hx_cascade) over DDS.
 *
 * Same contract as hexsim-controller-pid (docs/controllers.md): it answers each VehicleState k
 * (k = 0, P, 2P, ...; P = controller.period) with ActuatorCommand k held for P steps, and reads
 * no StepGrant. Gains: hx_cascade_from_scenario from the scenario, then the scenario's `cascade:`
 * section laid over them (hx_cascade_apply_scenario). Reference: O follows the scenario's
 * north, east (default: the initial position) and altitude references, each with its rate and
 * acceleration as feed-forward; heading from the yaw reference.
 *
 * use_massprops (`cascade: {use_massprops: true}`, or --massprops, which overrides the
 * scenario) feeds the arm's mass properties forward, with the arm's mass properties of step k computed here by
 * hx_armsim_massprops (those at t_k of the motion the arm sends as ArmMotion; the arm's
 * motion is prescribed by the scenario), rather than read from that topic: the start-up
 * barrier makes only the arm's writer match the plant (docs/controllers.md, "Mass properties"). */
#include "svc_ctl.h"

#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_cascade.h"
#include "hx_cascade_scen.h"
#include "hx_ctlsim.h"

typedef struct {
  svc_ctl shell;                 /* the controller's DDS side (first: the law gets it back) */
  hx_cascade_cfg cfg;            /* gains, from the scenario */
  hx_cascade_state st;           /* integrators, filters, the held command */
  int hold;                      /* P, base steps each command holds for */
} ctl;

/* the reference at t: the north, east and altitude references (NED: down = -altitude), with
 * their rates and accelerations as feed-forward */
static void ctl_ref(const ctl *c, double t, hx_cascade_ref *ref)
{
  const hx_scenario *sc = &c->shell.peer.sc;
  double alt, alt_d, alt_dd;
  memset(ref, 0, sizeof(*ref));
  for (int i = 0; i < 2; i++)
    hx_traj_eval(&sc->ref_ne[i], t, &ref->pos[i], &ref->vel[i], &ref->acc[i]);
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], t, &alt, &alt_d, &alt_dd);
  hx_traj_eval(&sc->ref[HX_LOOP_YAW], t, &ref->yaw, NULL, NULL);
  ref->pos[2] = -alt;
  ref->vel[2] = -alt_d;
  ref->acc[2] = -alt_dd;
}

/* the law: the cascade's command answering state st (lock held); 0 */
static int cascade_law(svc_ctl *shell, const hx_vehicle_msg *st, hx_cmd_msg *cmd, char *err,
                       size_t errlen)
{
  ctl *c = shell->law_state;
  hx_cascade_meas meas;
  hx_cascade_ref ref;
  hx_cascade_out out;
  hx_massprops mp;
  (void)err;
  (void)errlen;
  memcpy(meas.pos, st->pos_o, sizeof(meas.pos));
  memcpy(meas.vel, st->vel_o, sizeof(meas.vel));
  memcpy(meas.q, st->quat, sizeof(meas.q));
  memcpy(meas.rate, st->rates, sizeof(meas.rate));
  ctl_ref(c, st->t, &ref);
  if (c->cfg.use_massprops)
    hx_armsim_massprops(&shell->peer.sc, st->step, &mp);
  hx_cascade_update(&c->cfg, &c->st, &meas, &ref, c->cfg.use_massprops ? &mp : NULL,
                    c->hold * shell->peer.dt, &out);
  svc_ctl_command(st, c->hold, out.n, out.omega, out.u, out.clamped, cmd);
  return 0;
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
  char err[1024];
  int massprops = take_massprops(&argc, argv);
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The cascade controller (position, attitude, rate, allocation), gains\n"
                         "from the scenario's vehicle and its `cascade:` section. --massprops: feed the\n"
                         "arm's mass properties forward (use_massprops), whatever the scenario says.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  svc_ctl_init(&c->shell, &a, cascade_law, c);
  svc_peer *peer = &c->shell.peer;
  if (svc_peer_params(peer) < 0) {
    r = svc_peer_exit_setup(peer);
  } else if (hx_cascade_from_scenario(&peer->sc, &c->cfg) < 0) {
    svc_peer_lock(peer);
    svc_peer_fail(peer, "the cascade cannot hover this vehicle (hx_cascade_defaults)");
    svc_peer_unlock(peer);
    r = svc_peer_exit_setup(peer);
  } else if (hx_cascade_apply_scenario(&peer->sc, &c->cfg, err, sizeof(err)) < 0) {
    svc_peer_lock(peer);
    svc_peer_fail(peer, "%s", err);
    svc_peer_unlock(peer);
    r = svc_peer_exit_setup(peer);
  } else {
    if (massprops)
      c->cfg.use_massprops = 1;
    c->hold = hx_scenario_hold(&peer->sc);
    hx_cascade_reset(&c->cfg, &c->st);
    r = svc_ctl_run(&c->shell);
  }
  svc_peer_fini(peer);
  free(c);
  return r;
}
