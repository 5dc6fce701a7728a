/* hx_ctl_flat: the flat-output laws' reference and measurement (see the header). */
#include "hx_ctl_flat.h"

#include <string.h>

#define DIFF_STEP 1e-3     /* s, the central differences' step */

/* position, rate and acceleration of the reference at t (W) */
static void ref_at(const hx_scenario *sc, double t, double p[3], double v[3], double a[3])
{
  for (int i = 0; i < 2; i++)
    hx_traj_eval(&sc->ref_ne[i], t, &p[i], &v[i], &a[i]);
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], t, &p[2], &v[2], &a[2]);
  p[2] = -p[2], v[2] = -v[2], a[2] = -a[2];
}

void hx_ctl_flat_ref(const hx_scenario *sc, double t, hx_law_ref *ref)
{
  const double h = DIFF_STEP;
  double p[3], v[3], a1[3], a2[3];
  memset(ref, 0, sizeof(*ref));
  ref_at(sc, t, ref->pos, ref->vel, ref->acc);
  ref_at(sc, t + h, p, v, a1);
  ref_at(sc, t + 2 * h, p, v, a2);
  for (int k = 0; k < 3; k++) {
    ref->jerk[k] = (-3 * ref->acc[k] + 4 * a1[k] - a2[k]) / (2 * h);
    ref->snap[k] = (ref->acc[k] - 2 * a1[k] + a2[k]) / (h * h);
  }
  hx_traj_eval(&sc->ref[HX_LOOP_YAW], t, &ref->yaw, &ref->yaw_rate, NULL);
}

void hx_ctl_flat_meas(const hx_vehicle_msg *s, hx_law_meas *m)
{
  memset(m, 0, sizeof(*m));
  memcpy(m->pos, s->pos_o, sizeof(m->pos));
  memcpy(m->vel, s->vel_o, sizeof(m->vel));
  memcpy(m->acc_c, s->accel_c, sizeof(m->acc_c));
  memcpy(m->q, s->quat, sizeof(m->q));
  memcpy(m->rate, s->rates, sizeof(m->rate));
  memcpy(m->ang_accel, s->ang_accel, sizeof(m->ang_accel));
  memcpy(m->omega, s->rotor_speed, sizeof(double) * (size_t)(s->n_rotors < HX_MAX_ROTORS ? s->n_rotors : HX_MAX_ROTORS));
}
