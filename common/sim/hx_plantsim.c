/* hx_plantsim: the plant participant's step logic (see the header). */
#include "hx_plantsim.h"

#include <stdio.h>
#include <string.h>

/* the state message at step k from x under the input held over the step before */
static void plant_state(const hx_scenario *sc, hx_plantsim *p, int64_t k, hx_vehicle_msg *s)
{
  const hx_plant_cfg *cfg = &sc->plant;
  hx_dyn_out out;
  double t = (double)k * sc->dt;
  hx_dyn_output_mp(cfg, &p->in, hx_integ_massprops(p->ig, &p->in, t), t, p->x, &out);
  memset(s, 0, sizeof(*s));
  s->step = k;
  s->t = t;
  memcpy(s->pos_c, &p->x[0], sizeof(s->pos_c));
  memcpy(s->vel_c, &p->x[3], sizeof(s->vel_c));
  memcpy(s->quat, &p->x[6], sizeof(s->quat));
  memcpy(s->rates, &p->x[10], sizeof(s->rates));
  memcpy(s->euler, out.euler, sizeof(s->euler));
  memcpy(s->pos_o, out.p_o, sizeof(s->pos_o));
  memcpy(s->vel_o, out.v_o, sizeof(s->vel_o));
  s->altitude = out.altitude;
  s->n_rotors = cfg->rotor.n;
  memcpy(s->rotor_speed, out.omega, sizeof(double) * (size_t)cfg->rotor.n);
  s->thrust = out.thrust;
  memcpy(s->accel_c, out.a_c, sizeof(s->accel_c));
  memcpy(s->ang_accel, out.wd, sizeof(s->ang_accel));
  memcpy(s->spec_force_o, out.spec_force_o, sizeof(s->spec_force_o));
  s->integ_failures = hx_integ_get_stats(p->ig)->failures;
}

/* the state at t_next is due: to the controller where the next command starts, and to the log
 * where a record is; compute it only then (it costs a full model evaluation) */
static void plant_outputs(const hx_scenario *sc, hx_plantsim *p, hx_plantsim_out *out)
{
  int64_t k = p->next;
  out->send_state = k < sc->steps && k == p->cmd_next;
  if (out->send_state || hx_msg_record_next(sc, k) == k)
    plant_state(sc, p, k, &p->last);
  if (out->send_state)
    out->state = p->last;
}

int hx_plantsim_init(const hx_scenario *sc, hx_plantsim *p, char *err, size_t errlen)
{
  memset(p, 0, sizeof(*p));
  p->next = -1;
  p->nx = hx_dyn_nx(&sc->plant);
  if (!(p->ig = hx_integ_create(&sc->integ, &sc->plant, p->nx, err, errlen)))
    return -1;
  return 0;
}

void hx_plantsim_massprops0(const hx_scenario *sc, const hx_arm_motion *m, hx_massprops *mp)
{
  hx_arm_massprops(&sc->arm, m->q0, m->qd0, m->qdd0, mp);
}

/* 1 if the mass properties inside a step come from the arm's motion (an exact hold of a
 * coupled arm), not from a sample held over it */
static int motion_inside_step(const hx_scenario *sc)
{
  return sc->plant.arm_hold == HX_HOLD_EXACT && sc->plant.coupling != HX_COUPLING_NONE;
}

void hx_plantsim_input(const hx_scenario *sc, const hx_massprops *frozen, double t0,
                       const hx_arm_motion *m, hx_plant_input *in)
{
  hx_massprops sample;
  memset(in, 0, sizeof(*in));
  in->t0 = t0;
  in->dt = sc->dt;
  in->arm = &sc->arm;
  in->motion = *m;
  /* an exact hold of a moving arm never reads the sample: the integrator evaluates the motion */
  if (motion_inside_step(sc))
    return;
  hx_plantsim_massprops0(sc, m, &sample);
  hx_dyn_couple(&sc->plant, &sample, frozen, &in->mp);
}

int hx_plantsim_start(const hx_scenario *sc, hx_plantsim *p, const hx_arm_motion *m0,
                      hx_plantsim_out *out, char *err, size_t errlen)
{
  double u[4], omega0[HX_MAX_ROTORS] = {0};
  hx_massprops mp0;
  memset(out, 0, sizeof(*out));
  hx_plantsim_massprops0(sc, m0, &p->frozen);
  hx_plantsim_input(sc, &p->frozen, 0.0, m0, &p->in);
  hx_dyn_massprops_at(&sc->plant, &p->in, 0.0, &mp0);
  if (sc->init_trim) {
    if (hx_dyn_trim(&sc->plant, &mp0, u, omega0) < 0) {
      snprintf(err, errlen, "no hover trim within the rotor limits (init.trim)");
      return -1;
    }
  } else {
    hx_rotor_clamp(&sc->plant.rotor, omega0);
  }
  hx_dyn_init_state(&sc->plant, &mp0, sc->init_pos, sc->init_euler, omega0, p->x);
  memcpy(p->in.omega_cmd, omega0, sizeof(p->in.omega_cmd));
  p->next = 0;
  p->cmd_next = 0;
  plant_outputs(sc, p, out);
  return 0;
}

void hx_plantsim_prepare(const hx_scenario *sc, hx_plantsim *p, const hx_arm_motion *m)
{
  hx_plant_input in;
  /* only an exact hold of a moving arm evaluates the motion inside the step */
  if (p->next < 0 || p->next >= sc->steps || !motion_inside_step(sc))
    return;
  double t0 = (double)p->next * sc->dt;
  hx_plantsim_input(sc, &p->frozen, t0, m, &in);
  hx_integ_prefetch(p->ig, &in, t0, sc->dt);
  /* and those of the state the step ends at, should one be due there (the command's hold is
   * not known yet): plant_state's time (k + 1) dt is not always k dt + dt to the bit, so its
   * mass properties are not always the last stage's (where they are, this costs a look-up) */
  hx_integ_massprops(p->ig, &in, (double)(p->next + 1) * sc->dt);
}

int hx_plantsim_needs_command(const hx_plantsim *p)
{
  return p->next >= 0 && p->next == p->cmd_next;
}

/* take the command that starts at step k; 0, or -1 with a message */
static int plant_take_command(const hx_scenario *sc, hx_plantsim *p, const hx_cmd_msg *cmd,
                              char *err, size_t errlen)
{
  int64_t k = p->next;
  if (!cmd || cmd->step != k) {
    snprintf(err, errlen, "step %lld needs a command starting there (got %s %lld)", (long long)k,
             cmd ? "one starting at" : "none", cmd ? (long long)cmd->step : -1LL);
    return -1;
  }
  if (cmd->hold_steps < 1 || cmd->n_rotors != sc->plant.rotor.n) {
    snprintf(err, errlen, "command of step %lld: hold %d steps, %d rotors (the plant has %d)",
             (long long)k, cmd->hold_steps, cmd->n_rotors, sc->plant.rotor.n);
    return -1;
  }
  p->cmd = *cmd;
  p->cmd_next = k + cmd->hold_steps;
  return 0;
}

/* a record of the state at t_k (saved when it was made) and the command over step k (if any) */
static void plant_record(const hx_plantsim *p, int with_command, hx_plant_record *r)
{
  memset(r, 0, sizeof(*r));
  r->step = p->last.step;
  r->state = p->last;
  r->has_command = with_command;
  if (with_command)
    r->command = p->cmd;
}

/* where the motion of the step starting now does not begin as the last one ended (a motion
 * that starts at speed: its rates jump), the arm's impulse on the airframe: the body rates
 * change so that the angular momentum about the composite CG is kept (hx_dyn_arm_jump). Only
 * full coupling under the exact hold models it; the other modes are the approximations they
 * are. 0, or -1 on a singular inertia */
static int plant_arm_jump(const hx_scenario *sc, hx_plantsim *p, const hx_arm_motion *m)
{
  const hx_arm_motion *last = &p->in.motion;
  size_t nj = sizeof(m->q0);
  hx_massprops before, after;
  if (sc->plant.arm_hold != HX_HOLD_EXACT || sc->plant.coupling != HX_COUPLING_FULL ||
      (memcmp(m->q0, last->q1, nj) == 0 && memcmp(m->qd0, last->qd1, nj) == 0))
    return 0;
  hx_arm_massprops(&sc->arm, last->q1, last->qd1, last->qdd1, &before);
  hx_arm_massprops(&sc->arm, m->q0, m->qd0, m->qdd0, &after);
  return hx_dyn_arm_jump(&before, &after, p->x);
}

int hx_plantsim_step(const hx_scenario *sc, hx_plantsim *p, const hx_cmd_msg *cmd,
                     const hx_arm_motion *m, hx_plantsim_out *out, char *err, size_t errlen)
{
  int64_t k = p->next;
  double t0 = (double)k * sc->dt;
  memset(out, 0, sizeof(*out));
  if (k < 0 || k >= sc->steps) {
    snprintf(err, errlen, "step %lld is outside the run (0..%ld)", (long long)k, sc->steps - 1);
    return -1;
  }
  if (hx_plantsim_needs_command(p) && plant_take_command(sc, p, cmd, err, errlen) < 0)
    return -1;
  if (k > 0 && plant_arm_jump(sc, p, m) < 0) {
    snprintf(err, errlen, "step %lld: the arm's motion jumps to a singular inertia", (long long)k);
    return -1;
  }
  hx_plantsim_input(sc, &p->frozen, t0, m, &p->in);
  memcpy(p->in.omega_cmd, p->cmd.omega, sizeof(double) * (size_t)sc->plant.rotor.n);
  /* the record of a logged step holds the state at t_k: it must be taken before x moves on */
  if (hx_msg_record_next(sc, k) == k)
    plant_record(p, 1, &out->record[out->n_records++]);
  if (hx_integ_step(p->ig, &p->in, t0, sc->dt, p->x) < 0) {
    snprintf(err, errlen, "integrator (%s) failed at step %lld, t = %g s: %s",
             hx_integ_name(sc->integ.kind), (long long)k, t0, hx_integ_last_error(p->ig));
    out->n_records = 0;
    return -1;
  }
  p->next = k + 1;
  plant_outputs(sc, p, out);
  if (p->next == sc->steps)
    plant_record(p, 0, &out->record[out->n_records++]);
  return 0;
}

void hx_plantsim_free(hx_plantsim *p)
{
  if (p->ig)
    hx_integ_destroy(p->ig);
  p->ig = NULL;
}
