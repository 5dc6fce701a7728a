/* hx_ctlsim: the PID controller participant's step logic, without DDS.
 *
 * At its own period P (the scenario's controller.period, in base steps) the
 * controller answers the state at t_k (k a multiple of P) with a command that
 * holds for steps k..k+P-1: references from the scenario (hx_traj), the
 * paper's four loops (hx_paperctl_update, sample period P dt), the mixer
 * (hx_mix) and the rotor limits (hx_rotor_clamp). With init.trim the loops
 * start preloaded at the hover trim of step 0's mass properties, so the
 * first command is the trim (bumpless). services/controller_pid.c and the
 * in-process runner (hx_cosim) call exactly these functions.
 */
#ifndef HX_CTLSIM_H
#define HX_CTLSIM_H

#include <stddef.h>
#include <stdint.h>
#include "hx_msg.h"
#include "hx_pid.h"
#include "hx_scenario.h"

typedef struct {
  int period;                   /* P, base steps per update: the hold of every command */
  hx_paperctl_state pid;        /* the four loops */
  int64_t next;                 /* step of the next update (a multiple of P) */
} hx_ctlsim;

/* reset for the scenario: loops zeroed, first update at step 0 */
void hx_ctlsim_init(const hx_scenario *sc, hx_ctlsim *c);

/* trimmed start: preload the loops so that the first output is the hover trim of step 0's mass
 * properties; ref and meas as (altitude m, roll, pitch, yaw rad); 0, or -1 (no trim) with err */
int hx_ctlsim_start(const hx_scenario *sc, hx_ctlsim *c, const double ref[4], const double meas[4],
                    char *err, size_t errlen);

/* one update from the state at t_k, k = c->next (at k = 0 with init.trim, the trimmed start
 * first); out: the command for steps k..k+P-1; 0, or -1 with a message in err */
int hx_ctlsim_update(const hx_scenario *sc, hx_ctlsim *c, const hx_vehicle_msg *s, hx_cmd_msg *out,
                     char *err, size_t errlen);

#endif
