/* hx_ctl_openloop: scripted inputs (common/laws/hx_openloop) as the table's entry "openloop".
 *
 * The scenario's `openloop.kind` says what is scripted: rotor (the n rotor speeds, rad/s),
 * virtual (the paper's virtual inputs u_T u_p u_r u_y, rad/s, mixed) or wrench (thrust N up
 * along -z_B and the moment about O, N m in B, allocated). The script's base is the hover trim
 * at step 0's arm pose in that kind (hx_ctl_trim), held with nothing else given;
 * `openloop.table` adds a table of deviations from it (rows "t v_1 .. v_n" in the kind's units,
 * held between rows and outside them; hx_openloop_parse_table). The state is ignored. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_ctl.h"
#include "hx_openloop.h"
#include "hx_yoverlay.h"

/* the script */
typedef struct {
  hx_openloop_cfg cfg;           /* channels, base and table */
} openloop_state;

/* the hover trim in the script's kind: rotor speeds, virtual inputs, or the wrench they make
 * (thrust N up along -z_B, moment about O) */
static void trim_base(hx_openloop_cfg *cfg, const hx_rotor_cfg *rotor, const double u[4],
                      const double *omega)
{
  static const double origin[3] = {0, 0, 0};
  double force[3], moment[3];
  if (cfg->kind == HX_OL_VIRTUAL) {
    memcpy(cfg->base, u, 4 * sizeof(double));
  } else if (cfg->kind == HX_OL_WRENCH) {
    hx_rotor_wrench(rotor, omega, origin, force, moment);
    cfg->base[0] = -force[2];
    memcpy(&cfg->base[1], moment, sizeof moment);
  } else {
    memcpy(cfg->base, omega, (size_t)rotor->n * sizeof(double));
  }
}

/* the table of deviations named by the scenario; 0, or -1 with "FILE:LINE: message" */
static int load_table(const char *path, hx_openloop_cfg *cfg, char *err, size_t errlen)
{
  size_t len;
  char why[160];
  char *text = hx_yread_text(path, &len, why, sizeof why);
  int rc;
  if (!text) {
    snprintf(err, errlen, "openloop.table %s: %s", path, why[0] ? why : strerror(errno));
    return -1;
  }
  rc = hx_openloop_parse_table(cfg, text, len, path, err, errlen);
  free(text);
  return rc;
}

/* the script: channels of the scenario's kind, base the hover trim, plus its table if any */
static int openloop_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  openloop_state *o = state;
  double u[4], omega[HX_MAX_ROTORS];
  hx_openloop_init(&o->cfg, &sc->plant.rotor, sc->openloop_kind);
  if (hx_ctl_trim(sc, u, omega, err, errlen) < 0)
    return -1;
  trim_base(&o->cfg, &sc->plant.rotor, u, omega);
  return sc->openloop_table[0] ? load_table(sc->openloop_table, &o->cfg, err, errlen) : 0;
}

/* the script's inputs at t_k, whatever the state; 0 */
static int openloop_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                         const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  openloop_state *o = state;
  hx_openloop_out out;
  (void)sc, (void)mp, (void)err, (void)errlen;
  hx_openloop_eval(&o->cfg, s->t, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  memcpy(cmd->u, out.u, sizeof(cmd->u));
  cmd->clamped = out.clamped;
  return 0;
}

const hx_ctl_entry hx_ctl_openloop = {
  .name = "openloop",
  .summary = "the hover trim plus deviations (openloop: section)",
  .state_size = sizeof(openloop_state),
  .init = openloop_init,
  .step = openloop_step,
};
