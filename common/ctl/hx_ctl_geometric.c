/* hx_ctl_geometric: geometric tracking control on SE(3) (common/laws/hx_geometric) as the table's
 * entry "geometric".
 *
 * Gains from the scenario's vehicle at the arm's pose of step 0 and its controller period
 * (hx_geometric_defaults); the arm's mass properties of the state's step (M, J_c, the CG, its
 * relative acceleration and the coupling torque); the reference of O with its derivatives up
 * to the snap (hx_ctl_flat_ref). */
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_ctl.h"
#include "hx_ctl_flat.h"
#include "hx_geometric.h"

/* the law's gains and memory */
typedef struct {
  hx_geometric_cfg cfg;
  hx_geometric_state st;
} geometric_state;

static int geometric_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  geometric_state *c = state;
  hx_massprops mp0;
  hx_armsim_massprops(sc, 0, &mp0);
  if (hx_geometric_defaults(&sc->plant.rotor, sc->plant.gravity, &mp0, hx_scenario_hold(sc) * sc->dt,
                       &c->cfg) < 0) {
    snprintf(err, errlen, "the geometric controller cannot hover this vehicle (hx_geometric_defaults)");
    return -1;
  }
  hx_geometric_reset(&c->cfg, &c->st);
  return 0;
}

static int geometric_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                     const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  geometric_state *c = state;
  hx_law_meas m;
  hx_law_ref ref;
  hx_geometric_out out;
  (void)err, (void)errlen;
  hx_ctl_flat_meas(s, &m);
  hx_ctl_flat_ref(sc, s->t, &ref);
  hx_geometric_update(&c->cfg, &c->st, &m, &ref, mp, cmd->hold_steps * sc->dt, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  memcpy(cmd->u, out.u, sizeof(cmd->u));
  cmd->clamped = out.clamped;
  return 0;
}

const hx_ctl_entry hx_ctl_geometric = {
  .name = "geometric",
  .summary = "geometric tracking on SE(3), flat feed-forward",
  .state_size = sizeof(geometric_state),
  .init = geometric_init,
  .step = geometric_step,
};
