/* hx_ctl_indi: incremental nonlinear dynamic inversion (common/laws/hx_indi) as the table's
 * entry "indi".
 *
 * Gains from the scenario's vehicle at the arm's pose of step 0 and its controller period
 * (hx_indi_defaults); the arm's mass properties of the state's step (M, J_c and the CG's
 * relative acceleration); the reference of O with its derivatives up to the snap
 * (hx_ctl_flat_ref); the measured angular acceleration, CG acceleration and rotor speeds of
 * the plant's sample. */
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_ctl.h"
#include "hx_ctl_flat.h"
#include "hx_indi.h"

/* the law's gains and memory */
typedef struct {
  hx_indi_cfg cfg;
  hx_indi_state st;
} indi_state;

static int indi_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  indi_state *c = state;
  hx_massprops mp0;
  hx_armsim_massprops(sc, 0, &mp0);
  if (hx_indi_defaults(&sc->plant.rotor, sc->plant.gravity, &mp0, hx_scenario_hold(sc) * sc->dt,
                       &c->cfg) < 0) {
    snprintf(err, errlen, "INDI cannot hover this vehicle (hx_indi_defaults)");
    return -1;
  }
  hx_indi_reset(&c->cfg, &c->st);
  return 0;
}

static int indi_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                     const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  indi_state *c = state;
  hx_law_meas m;
  hx_law_ref ref;
  hx_indi_out out;
  (void)err, (void)errlen;
  hx_ctl_flat_meas(s, &m);
  hx_ctl_flat_ref(sc, s->t, &ref);
  hx_indi_update(&c->cfg, &c->st, &m, &ref, mp, cmd->hold_steps * sc->dt, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  memcpy(cmd->u, out.u, sizeof(cmd->u));
  cmd->clamped = out.clamped;
  return 0;
}

const hx_ctl_entry hx_ctl_indi = {
  .name = "indi",
  .summary = "INDI: angular-acceleration feedback, rotor increments",
  .state_size = sizeof(indi_state),
  .init = indi_init,
  .step = indi_step,
};
