/* hx_ctl_template: the smallest controller, the one to copy and start your own from.
 *
 * A controller is one entry of the table in hx_ctl.c: a name, the size of its state, an init
 * from the scenario, a step and (if init takes anything) a free. Each step answers the state
 * at t_k (k = 0, P, 2P, ...; P = the scenario's controller.period) with the command that holds
 * for steps k..k+P-1; the table keeps that schedule and fills the command's step, time, hold and
 * rotor count, so a step only sets the rotor speeds (clamped to the rotor limits), the virtual
 * inputs (for the log) and the count of clamped rotors. The arm's mass properties of step k come
 * with the state. Every runner then runs it: `hexsim run --controller NAME` in separate
 * processes (its thin main over services/svc_ctl) or `--inprocess`.
 *
 * This one holds the hover trim of the vehicle at t = 0 and adds a tiny altitude PD loop on the
 * collective, towards the scenario's altitude reference. To make your own (docs/controllers.md):
 * copy this file to hx_ctl_NAME.c, rename the entry and its functions, add the entry to the
 * table in hx_ctl.c and its declaration in hx_ctl.h, the file to common/ctl/meson.build; copy
 * services/controller_template.c to controller_NAME.c with NAME in it and add it to
 * services/meson.build. Then replace template_step with your law. */
#include "hx_ctl.h"

#include <math.h>

#define ALT_KP 5.0   /* rad/s of u_T per m of altitude error */
#define ALT_KD 5.0   /* rad/s of u_T per m/s of climb rate */

/* what the controller keeps between its steps */
typedef struct {
  double u_trim[4];       /* rad/s, hover trim virtual inputs (u_T, u_p, u_r, u_y) */
} template_state;

/* from the scenario: the hover trim at step 0's arm pose; 0, or -1 with the reason */
static int template_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  template_state *c = state;
  double omega[HX_MAX_ROTORS];
  return hx_ctl_trim(sc, c->u_trim, omega, err, errlen);
}

/* the control law: the command for the state s (your code goes here); 0, or -1 with a reason */
static int template_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                         const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  const template_state *c = state;
  double alt_ref;
  (void)mp, (void)err, (void)errlen;
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], s->t, &alt_ref, NULL, NULL);
  for (int i = 0; i < 4; i++)
    cmd->u[i] = c->u_trim[i];
  /* saturated at the rotor speed range: a far-off state (any finite number passes validation)
   * must not overflow the command to inf or NaN (fmin/fmax also turn a NaN from inf - inf into
   * the limit) */
  double du = ALT_KP * (alt_ref - s->altitude) - ALT_KD * (-s->vel_o[2]);
  double lim = sc->plant.rotor.omega_max;
  cmd->u[0] += fmax(-lim, fmin(lim, du));
  hx_mix(&sc->plant.rotor, cmd->u, cmd->omega);
  cmd->clamped = hx_rotor_clamp(&sc->plant.rotor, cmd->omega);
  return 0;
}

const hx_ctl_entry hx_ctl_template = {
  .name = "template",
  .summary = "the one to copy: hover trim plus an altitude PD loop",
  .state_size = sizeof(template_state),
  .init = template_init,
  .step = template_step,
};
