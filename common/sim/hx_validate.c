/* hx_validate: the checks every sample a service takes must pass (hx_validate.h).
 *
 * Each check returns the first reason found, in a fixed order (non-finite numbers before ranges),
 * so that a sample always gets the same verdict whatever else is wrong with it. Every number of
 * a sample is checked, also array entries past the counts in use: a writer sends them all. */
#include "hx_validate.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_scenario.h"
#include "hx_math.h"

#define HX_VAL_QUAT_TOL 1e-6   /* |norm - 1| of a unit quaternion */
#define HX_VAL_SYM_TOL 1e-9    /* asymmetry of an inertia, relative to its largest entry */

const char *hx_val_reason_name(hx_val_reason r)
{
  static const char *const names[HX_VAL_N] = {"ok", "nonfinite", "range", "run_id",
                                              "duplicate", "stale", "future", "source"};
  return r >= 0 && r < HX_VAL_N ? names[r] : "unknown";
}

/* 1 if every one of n numbers is finite */
static int hx_val_finite(const double *v, size_t n)
{
  for (size_t i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

/* every number of an array member finite */
#define HX_VAL_FINITE(a) hx_val_finite((a), sizeof(a) / sizeof((a)[0]))

hx_val_reason hx_validate_step(int64_t step, int64_t expected, int64_t last_taken)
{
  if (step <= last_taken)
    return HX_VAL_DUPLICATE;
  if (step < expected)
    return HX_VAL_STALE;
  return step > expected ? HX_VAL_FUTURE : HX_VAL_OK;
}

hx_val_reason hx_validate_run_id(const char *got, size_t cap, const char *run_id)
{
  if (!got || !run_id || !memchr(got, 0, cap))
    return HX_VAL_RUN_ID;
  return strcmp(got, run_id) == 0 ? HX_VAL_OK : HX_VAL_RUN_ID;
}

hx_val_reason hx_validate_command(const hx_scenario *sc, const hx_cmd_msg *cmd)
{
  const hx_rotor_cfg *rc = &sc->plant.rotor;
  if (!isfinite(cmd->t) || !HX_VAL_FINITE(cmd->omega) || !HX_VAL_FINITE(cmd->u))
    return HX_VAL_NONFINITE;
  if (cmd->n_rotors != rc->n || cmd->hold_steps != hx_scenario_hold(sc) || cmd->clamped < 0 ||
      cmd->clamped > rc->n)
    return HX_VAL_RANGE;
  for (int i = 0; i < rc->n; i++)
    if (!(cmd->omega[i] >= rc->omega_min && cmd->omega[i] <= rc->omega_max))
      return HX_VAL_RANGE;
  return HX_VAL_OK;
}

/* 1 if every number of a vehicle state is finite */
static int hx_val_vehicle_finite(const hx_vehicle_msg *st)
{
  const double scalars[3] = {st->t, st->altitude, st->thrust};
  return HX_VAL_FINITE(scalars) && HX_VAL_FINITE(st->pos_c) && HX_VAL_FINITE(st->vel_c) &&
         HX_VAL_FINITE(st->quat) && HX_VAL_FINITE(st->rates) && HX_VAL_FINITE(st->euler) &&
         HX_VAL_FINITE(st->pos_o) && HX_VAL_FINITE(st->vel_o) && HX_VAL_FINITE(st->rotor_speed) &&
         HX_VAL_FINITE(st->accel_c) && HX_VAL_FINITE(st->ang_accel) &&
         HX_VAL_FINITE(st->spec_force_o);
}

hx_val_reason hx_validate_vehicle(const hx_scenario *sc, const hx_vehicle_msg *st)
{
  double n2 = 0;
  if (!hx_val_vehicle_finite(st))
    return HX_VAL_NONFINITE;
  if (st->n_rotors != sc->plant.rotor.n || st->integ_failures < 0)
    return HX_VAL_RANGE;
  for (int i = 0; i < 4; i++)
    n2 += st->quat[i] * st->quat[i];
  return fabs(sqrt(n2) - 1.0) <= HX_VAL_QUAT_TOL ? HX_VAL_OK : HX_VAL_RANGE;
}

/* 1 if a row-major 3x3 matrix is symmetric to HX_VAL_SYM_TOL of its largest entry */
static int hx_val_symmetric(const double m[9])
{
  double scale = 0;
  for (int i = 0; i < 9; i++)
    scale = fabs(m[i]) > scale ? fabs(m[i]) : scale;
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (fabs(m[3 * i + j] - m[3 * j + i]) > HX_VAL_SYM_TOL * scale)
        return 0;
  return 1;
}

hx_val_reason hx_validate_massprops(const hx_massprops *mp)
{
  if (!isfinite(mp->mass) || !HX_VAL_FINITE(mp->c) || !HX_VAL_FINITE(mp->cd) ||
      !HX_VAL_FINITE(mp->cdd) || !HX_VAL_FINITE(mp->J_o) || !HX_VAL_FINITE(mp->J_c) ||
      !HX_VAL_FINITE(mp->J_c_dot) || !HX_VAL_FINITE(mp->h_rel) || !HX_VAL_FINITE(mp->h_rel_dot))
    return HX_VAL_NONFINITE;
  /* symmetric is not enough: a singular J_c passes the plant's sample checks and then fails its
   * right-hand side, which would end the run instead of counting the sample */
  if (!(mp->mass > 0) || !hx_val_symmetric(mp->J_o) || !hx_val_symmetric(mp->J_c) ||
      !hx_m3_is_spd(mp->J_o) || !hx_m3_is_spd(mp->J_c))
    return HX_VAL_RANGE;
  return HX_VAL_OK;
}

/* 1 if q lies within joint j's limits (to round-off: a motion may end on a limit) */
static int hx_val_in_limits(const hx_joint_cfg *j, double q)
{
  double tol = 1e-9 * (1.0 + fabs(j->q_max) + fabs(j->q_min));
  return q >= j->q_min - tol && q <= j->q_max + tol;
}

/* 1 if every rate (rad/s) and acceleration (rad/s^2) of the n joints is within the bounds */
static int hx_val_rates_bounded(const double *qd, const double *qdd, int n)
{
  for (int j = 0; j < n; j++)
    if (!(fabs(qd[j]) <= HX_VAL_RATE_MAX) || !(fabs(qdd[j]) <= HX_VAL_ACCEL_MAX))
      return 0;
  return 1;
}

hx_val_reason hx_validate_motion(const hx_scenario *sc, const hx_arm_motion *m)
{
  if (!HX_VAL_FINITE(m->q0) || !HX_VAL_FINITE(m->qd0) || !HX_VAL_FINITE(m->qdd0) ||
      !HX_VAL_FINITE(m->q1) || !HX_VAL_FINITE(m->qd1) || !HX_VAL_FINITE(m->qdd1))
    return HX_VAL_NONFINITE;
  for (int j = 0; j < sc->arm.n_joints; j++)
    if (!hx_val_in_limits(&sc->arm.joint[j], m->q0[j]) ||
        !hx_val_in_limits(&sc->arm.joint[j], m->q1[j]))
      return HX_VAL_RANGE;
  /* bounded rates keep the mass properties (sums of products of them) far from overflowing,
   * which would fail the plant's right-hand side instead of counting the sample; a bound costs
   * nothing, where evaluating the mass properties of every sample would double the plant's */
  if (!hx_val_rates_bounded(m->qd0, m->qdd0, sc->arm.n_joints) ||
      !hx_val_rates_bounded(m->qd1, m->qdd1, sc->arm.n_joints))
    return HX_VAL_RANGE;
  return HX_VAL_OK;
}

hx_val_reason hx_validate_arm(const hx_scenario *sc, const hx_arm_msg *arm)
{
  hx_val_reason r;
  if (!isfinite(arm->t) || !HX_VAL_FINITE(arm->q) || !HX_VAL_FINITE(arm->qd) ||
      !HX_VAL_FINITE(arm->qdd) || !HX_VAL_FINITE(arm->force) || !HX_VAL_FINITE(arm->moment))
    return HX_VAL_NONFINITE;
  /* its mass properties go into arm.csv too: the same checks as the plant's */
  if ((r = hx_validate_massprops(&arm->mp)) != HX_VAL_OK)
    return r;
  return arm->n_joints == sc->arm.n_joints ? HX_VAL_OK : HX_VAL_RANGE;
}

hx_val_reason hx_validate_record(const hx_scenario *sc, const hx_plant_record *m)
{
  hx_val_reason r = hx_validate_vehicle(sc, &m->state);
  if (r == HX_VAL_OK && m->has_command)
    r = hx_validate_command(sc, &m->command);
  if (r != HX_VAL_OK)
    return r;
  if (m->step < 0 || m->step > sc->steps || m->state.step != m->step ||
      m->has_command != (m->step < sc->steps))
    return HX_VAL_RANGE;
  if (m->has_command && !(m->command.step <= m->step && m->step < m->command.step + m->command.hold_steps))
    return HX_VAL_RANGE;
  return HX_VAL_OK;
}

void hx_val_count(hx_val_counts *c, hx_val_reason r)
{
  if (r == HX_VAL_OK)
    c->accepted++;
  else if (r > HX_VAL_OK && r < HX_VAL_N)
    c->rejected[r]++;
}

uint64_t hx_val_rejected_total(const hx_val_counts *c)
{
  uint64_t n = 0;
  for (int r = HX_VAL_OK + 1; r < HX_VAL_N; r++)
    n += c->rejected[r];
  return n;
}

size_t hx_val_format(const hx_val_counts *c, char *buf, size_t len)
{
  size_t used;
  int first = 1;
  if (len == 0)
    return 0;
  used = (size_t)snprintf(buf, len, "%llu rejected", (unsigned long long)hx_val_rejected_total(c));
  for (int r = HX_VAL_OK + 1; r < HX_VAL_N && used < len; r++) {
    if (c->rejected[r] == 0)
      continue;
    used += (size_t)snprintf(buf + used, len - used, "%s %llu %s", first ? ":" : ",",
                             (unsigned long long)c->rejected[r], hx_val_reason_name((hx_val_reason)r));
    first = 0;
  }
  return used < len ? used : len - 1;
}
