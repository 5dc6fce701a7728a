/* hx_ctlsim: the PID controller participant's step logic (see the header). */
#include "hx_ctlsim.h"

#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_dyn.h"

void hx_ctlsim_init(const hx_scenario *sc, hx_ctlsim *c)
{
  memset(c, 0, sizeof(*c));
  c->period = hx_scenario_hold(sc);
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_pid_reset(&c->pid.loop[i]);
}

int hx_ctlsim_start(const hx_scenario *sc, hx_ctlsim *c, const double ref[4], const double meas[4],
                    char *err, size_t errlen)
{
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  double u[4], omega[HX_MAX_ROTORS];
  hx_massprops raw, mp;
  /* the controller computes step 0's mass properties itself (the arm's motion is in the
   * scenario), so it needs no sample from the arm */
  hx_armsim_joints(sc, 0, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  if (hx_dyn_trim(&sc->plant, &mp, u, omega) < 0) {
    snprintf(err, errlen, "no hover trim within the rotor limits (init.trim)");
    return -1;
  }
  hx_paperctl_start(&sc->pid, &c->pid, u, ref, meas);
  return 0;
}

/* references at t: altitude m, roll, pitch, yaw rad */
static void ctl_refs(const hx_scenario *sc, double t, double ref[4])
{
  for (int i = 0; i < HX_NLOOPS; i++)
    hx_traj_eval(&sc->ref[i], t, &ref[i], NULL, NULL);
}

int hx_ctlsim_update(const hx_scenario *sc, hx_ctlsim *c, const hx_vehicle_msg *s, hx_cmd_msg *out,
                     char *err, size_t errlen)
{
  double ref[4], meas[HX_NLOOPS];
  int64_t k = c->next;
  if (s->step != k) {
    snprintf(err, errlen, "the controller's update %lld got the state of step %lld", (long long)k,
             (long long)s->step);
    return -1;
  }
  meas[HX_LOOP_ALT] = s->altitude;
  meas[HX_LOOP_ROLL] = s->euler[0];
  meas[HX_LOOP_PITCH] = s->euler[1];
  meas[HX_LOOP_YAW] = s->euler[2];
  memset(out, 0, sizeof(*out));
  out->step = k;
  out->t = (double)k * sc->dt;
  out->hold_steps = c->period;
  out->n_rotors = sc->plant.rotor.n;
  ctl_refs(sc, out->t, ref);
  if (k == 0 && sc->init_trim && hx_ctlsim_start(sc, c, ref, meas, err, errlen) < 0)
    return -1;
  hx_paperctl_update(&sc->pid, &c->pid, ref, meas, c->period * sc->dt, out->u);
  hx_mix(&sc->plant.rotor, out->u, out->omega);
  out->clamped = hx_rotor_clamp(&sc->plant.rotor, out->omega);
  c->next = k + c->period;
  return 0;
}
