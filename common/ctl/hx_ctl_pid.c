/* hx_ctl_pid: the paper's four PIDs as the controller table's entry "pid".
 *
 * On the state at t_k: references from the scenario (hx_traj), the paper's
 * four loops (hx_paperctl_update, sample period P dt), the mixer (hx_mix)
 * and the rotor limits (hx_rotor_clamp). With init.trim the loops start
 * preloaded at the hover trim of step 0's mass properties (hx_ctl_trim), so
 * the first command is the trim (bumpless). No horizontal position loop: the
 * north and east references are ignored. */
#include <string.h>

#include "hx_ctl.h"
#include "hx_pid.h"

/* the four loops */
typedef struct {
  hx_paperctl_state loops;      /* integrators and filters of altitude, roll, pitch, yaw */
} pid_state;

/* loops zeroed */
static int pid_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  pid_state *p = state;
  (void)sc, (void)err, (void)errlen;
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_pid_reset(&p->loops.loop[i]);
  return 0;
}

/* references at t: altitude m, roll, pitch, yaw rad */
static void pid_refs(const hx_scenario *sc, double t, double ref[4])
{
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_traj_eval(&sc->ref[i], t, &ref[i], NULL, NULL);
}

/* the four loops on the state at t_k, the trimmed start first at k = 0 with init.trim */
static int pid_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                    const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  pid_state *p = state;
  double ref[4], meas[HX_NLOOPS], u_trim[4], omega[HX_MAX_ROTORS];
  (void)mp;
  meas[HX_LOOP_ALT] = s->altitude;
  meas[HX_LOOP_ROLL] = s->euler[0];
  meas[HX_LOOP_PITCH] = s->euler[1];
  meas[HX_LOOP_YAW] = s->euler[2];
  pid_refs(sc, cmd->t, ref);
  if (s->step == 0 && sc->init_trim) {
    if (hx_ctl_trim(sc, u_trim, omega, err, errlen) < 0)
      return -1;
    hx_paperctl_start(&sc->pid, &p->loops, u_trim, ref, meas);
  }
  hx_paperctl_update(&sc->pid, &p->loops, ref, meas, cmd->hold_steps * sc->dt, cmd->u);
  hx_mix(&sc->plant.rotor, cmd->u, cmd->omega);
  cmd->clamped = hx_rotor_clamp(&sc->plant.rotor, cmd->omega);
  return 0;
}

const hx_ctl_entry hx_ctl_pid = {
  .name = "pid",
  .summary = "the paper's four PIDs: altitude, roll, pitch, yaw",
  .state_size = sizeof(pid_state),
  .init = pid_init,
  .step = pid_step,
};
