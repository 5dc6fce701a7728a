/* hx_ctl_cascade: the cascade controller (common/laws/hx_cascade) as the table's entry "cascade".
 *
 * Gains: hx_cascade_from_scenario from the scenario's vehicle, then its `cascade:` section laid
 * over them (hx_cascade_apply_scenario). Reference: O follows the scenario's north, east
 * (default: the initial position) and altitude references, each with its rate and
 * acceleration as feed-forward; heading from the yaw reference. With `cascade.use_massprops`
 * the arm's mass properties of the state's step are fed forward; without, the arm is a
 * disturbance its integrators absorb. */
#include <stdio.h>
#include <string.h>

#include "hx_cascade.h"
#include "hx_cascade_scen.h"
#include "hx_ctl.h"

/* the cascade's gains and its memory */
typedef struct {
  hx_cascade_cfg cfg;            /* gains, from the scenario */
  hx_cascade_state st;           /* integrators, filters, the held command */
} cascade_state;

/* gains from the scenario's vehicle with its `cascade:` section over them; state reset */
static int cascade_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  cascade_state *c = state;
  if (hx_cascade_from_scenario(sc, &c->cfg) < 0) {
    snprintf(err, errlen, "the cascade cannot hover this vehicle (hx_cascade_defaults)");
    return -1;
  }
  if (hx_cascade_apply_scenario(sc, &c->cfg, err, errlen) < 0)
    return -1;
  hx_cascade_reset(&c->cfg, &c->st);
  return 0;
}

/* the reference at t: the north, east and altitude references (NED: down = -altitude), with
 * their rates and accelerations as feed-forward */
static void cascade_ref(const hx_scenario *sc, double t, hx_cascade_ref *ref)
{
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

/* one update of the cascade on the state at t_k; 0 */
static int cascade_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                        const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  cascade_state *c = state;
  hx_cascade_meas meas;
  hx_cascade_ref ref;
  hx_cascade_out out;
  (void)err, (void)errlen;
  memcpy(meas.pos, s->pos_o, sizeof(meas.pos));
  memcpy(meas.vel, s->vel_o, sizeof(meas.vel));
  memcpy(meas.q, s->quat, sizeof(meas.q));
  memcpy(meas.rate, s->rates, sizeof(meas.rate));
  cascade_ref(sc, s->t, &ref);
  hx_cascade_update(&c->cfg, &c->st, &meas, &ref, c->cfg.use_massprops ? mp : NULL,
                    cmd->hold_steps * sc->dt, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  memcpy(cmd->u, out.u, sizeof(cmd->u));
  cmd->clamped = out.clamped;
  return 0;
}

const hx_ctl_entry hx_ctl_cascade = {
  .name = "cascade",
  .summary = "position, attitude, rate, allocation (cascade: section)",
  .state_size = sizeof(cascade_state),
  .init = cascade_init,
  .step = cascade_step,
};
