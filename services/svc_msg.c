/* svc_msg: copies between the IDL samples (hexsim_*) and the plain C payloads of
 * common/sim/hx_msg.h, field by field. Arrays are copied through SVC_COPY, which
 * refuses to compile if the two sides ever differ in size. A count that comes
 * from the network (n_rotors, n_joints) outside the arrays' bounds becomes -1,
 * which no scenario has, so that validation (svc_val) rejects the sample. */
#include "svc_msg.h"

#include <stdio.h>
#include <string.h>

/* copy an array member to one of the same size */
#define SVC_COPY(dst, src)                                                   \
  do {                                                                       \
    _Static_assert(sizeof(dst) == sizeof(src), "payload arrays differ");     \
    memcpy((dst), (src), sizeof(dst));                                       \
  } while (0)

/* n if within 0..max, else -1 */
static int svc_count(long n, int max)
{
  return n < 0 || n > max ? -1 : (int)n;
}

void svc_vehicle_to(const char *run_id, const hx_vehicle_msg *m, hexsim_VehicleState *s)
{
  memset(s, 0, sizeof(*s));
  snprintf(s->run_id, sizeof(s->run_id), "%s", run_id);
  s->step = m->step;
  s->t = m->t;
  SVC_COPY(s->pos_c, m->pos_c);
  SVC_COPY(s->vel_c, m->vel_c);
  SVC_COPY(s->quat, m->quat);
  SVC_COPY(s->rates, m->rates);
  SVC_COPY(s->euler, m->euler);
  SVC_COPY(s->pos_o, m->pos_o);
  SVC_COPY(s->vel_o, m->vel_o);
  s->altitude = m->altitude;
  s->n_rotors = m->n_rotors;
  SVC_COPY(s->rotor_speed, m->rotor_speed);
  s->thrust = m->thrust;
  SVC_COPY(s->accel_c, m->accel_c);
  SVC_COPY(s->ang_accel, m->ang_accel);
  SVC_COPY(s->spec_force_o, m->spec_force_o);
  s->integ_failures = (int32_t)m->integ_failures;
}

void svc_vehicle_from(const hexsim_VehicleState *s, hx_vehicle_msg *m)
{
  memset(m, 0, sizeof(*m));
  m->step = s->step;
  m->t = s->t;
  SVC_COPY(m->pos_c, s->pos_c);
  SVC_COPY(m->vel_c, s->vel_c);
  SVC_COPY(m->quat, s->quat);
  SVC_COPY(m->rates, s->rates);
  SVC_COPY(m->euler, s->euler);
  SVC_COPY(m->pos_o, s->pos_o);
  SVC_COPY(m->vel_o, s->vel_o);
  m->altitude = s->altitude;
  m->n_rotors = svc_count(s->n_rotors, HX_MAX_ROTORS);
  SVC_COPY(m->rotor_speed, s->rotor_speed);
  m->thrust = s->thrust;
  SVC_COPY(m->accel_c, s->accel_c);
  SVC_COPY(m->ang_accel, s->ang_accel);
  SVC_COPY(m->spec_force_o, s->spec_force_o);
  m->integ_failures = s->integ_failures;
}

void svc_cmd_to(const char *run_id, const hx_cmd_msg *m, hexsim_ActuatorCommand *s)
{
  memset(s, 0, sizeof(*s));
  snprintf(s->run_id, sizeof(s->run_id), "%s", run_id);
  s->step = m->step;
  s->t = m->t;
  s->hold_steps = m->hold_steps;
  s->n_rotors = m->n_rotors;
  SVC_COPY(s->omega, m->omega);
  SVC_COPY(s->u, m->u);
  s->clamped = m->clamped;
}

void svc_cmd_from(const hexsim_ActuatorCommand *s, hx_cmd_msg *m)
{
  memset(m, 0, sizeof(*m));
  m->step = s->step;
  m->t = s->t;
  m->hold_steps = s->hold_steps;
  /* kept as sent (not clamped): the plant refuses a command for another number of rotors */
  m->n_rotors = s->n_rotors;
  SVC_COPY(m->omega, s->omega);
  SVC_COPY(m->u, s->u);
  m->clamped = s->clamped;
}

void svc_record_to(const char *run_id, const hx_plant_record *m, hexsim_PlantRecord *s)
{
  memset(s, 0, sizeof(*s));
  s->step = m->step;
  svc_vehicle_to(run_id, &m->state, &s->state);
  s->has_command = m->has_command != 0;
  svc_cmd_to(run_id, &m->command, &s->command);
}

void svc_record_from(const hexsim_PlantRecord *s, hx_plant_record *m)
{
  memset(m, 0, sizeof(*m));
  m->step = s->step;
  svc_vehicle_from(&s->state, &m->state);
  m->has_command = s->has_command;
  svc_cmd_from(&s->command, &m->command);
}

void svc_mp_to(const hx_massprops *m, hexsim_MassProps *s)
{
  s->mass = m->mass;
  SVC_COPY(s->c, m->c);
  SVC_COPY(s->cd, m->cd);
  SVC_COPY(s->cdd, m->cdd);
  SVC_COPY(s->J_o, m->J_o);
  SVC_COPY(s->J_c, m->J_c);
  SVC_COPY(s->J_c_dot, m->J_c_dot);
  SVC_COPY(s->h_rel, m->h_rel);
  SVC_COPY(s->h_rel_dot, m->h_rel_dot);
}

void svc_mp_from(const hexsim_MassProps *s, hx_massprops *m)
{
  m->mass = s->mass;
  SVC_COPY(m->c, s->c);
  SVC_COPY(m->cd, s->cd);
  SVC_COPY(m->cdd, s->cdd);
  SVC_COPY(m->J_o, s->J_o);
  SVC_COPY(m->J_c, s->J_c);
  SVC_COPY(m->J_c_dot, s->J_c_dot);
  SVC_COPY(m->h_rel, s->h_rel);
  SVC_COPY(m->h_rel_dot, s->h_rel_dot);
}

void svc_motion_to(const hx_arm_motion *m, hexsim_JointMotion *s)
{
  SVC_COPY(s->q0, m->q0);
  SVC_COPY(s->qd0, m->qd0);
  SVC_COPY(s->qdd0, m->qdd0);
  SVC_COPY(s->q1, m->q1);
  SVC_COPY(s->qd1, m->qd1);
  SVC_COPY(s->qdd1, m->qdd1);
}

void svc_motion_from(const hexsim_JointMotion *s, hx_arm_motion *m)
{
  SVC_COPY(m->q0, s->q0);
  SVC_COPY(m->qd0, s->qd0);
  SVC_COPY(m->qdd0, s->qdd0);
  SVC_COPY(m->q1, s->q1);
  SVC_COPY(m->qd1, s->qd1);
  SVC_COPY(m->qdd1, s->qdd1);
}

void svc_arm_to(const hx_arm_msg *m, hexsim_ArmState *s)
{
  memset(s, 0, sizeof(*s));
  s->step = m->step;
  s->t = m->t;
  s->n_joints = m->n_joints;
  SVC_COPY(s->q, m->q);
  SVC_COPY(s->qd, m->qd);
  SVC_COPY(s->qdd, m->qdd);
  svc_mp_to(&m->mp, &s->mp);
  SVC_COPY(s->force, m->force);
  SVC_COPY(s->moment, m->moment);
}

void svc_arm_from(const hexsim_ArmState *s, hx_arm_msg *m)
{
  memset(m, 0, sizeof(*m));
  m->step = s->step;
  m->t = s->t;
  m->n_joints = svc_count(s->n_joints, HX_MAX_JOINTS);
  SVC_COPY(m->q, s->q);
  SVC_COPY(m->qd, s->qd);
  SVC_COPY(m->qdd, s->qdd);
  svc_mp_from(&s->mp, &m->mp);
  SVC_COPY(m->force, s->force);
  SVC_COPY(m->moment, s->moment);
}
