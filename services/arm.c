/* hexsim-arm: the arm as a disturbance generator over DDS.
 *
 * For every granted step k it evaluates the scenario's joint trajectories
 * (hx_traj), the kinematics and the composite mass properties
 * (hx_arm_massprops) and publishes ArmState k: it needs nothing from the
 * vehicle, so it runs ahead of the plant within the window. Once
 * VehicleState k is in, it computes the paper's disturbance wrench at O
 * (hx_arm_wrench, which needs the vehicle's motion) and publishes ArmWrench
 * k, which only the logger reads, at the logger's rate (k a multiple of
 * log_every): the wrench is off the plant's critical path. docs/protocol.md. */
#include "svc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* what the wrench needs from VehicleState k */
typedef struct {
  double spec_force_o[3];   /* m/s^2, specific force at O in B */
  double rates[3];          /* rad/s, body rates */
  double ang_accel[3];      /* rad/s^2, angular acceleration in B */
} arm_motion;

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t rd_state;         /* VehicleState reader */
  dds_entity_t wr_arm;           /* ArmState writer */
  dds_entity_t wr_wrench;        /* ArmWrench writer */
  int64_t arm_next;              /* next ArmState to publish */
  int64_t st_next;               /* next VehicleState expected */
  int64_t wr_next;               /* next step whose wrench is due (published when logged) */
  int every;                     /* log_every: the wrench is only for the log, at its rate */
  hx_arm_kin kin[SVC_RING];      /* kinematics by step (ring), kept for the wrench */
  arm_motion motion[SVC_RING];   /* vehicle motion by step (ring) */
} armsvc;

/* joint angles, rates and accelerations at t from the scenario's trajectories */
static void arm_joints(const hx_scenario *sc, double t, double *q, double *qd, double *qdd)
{
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval(&sc->joint[j], t, &q[j], &qd[j], &qdd[j]);
}

/* compute and publish ArmState k (lock held); 0 or -1 */
static int arm_publish_state(armsvc *s, int64_t k)
{
  const hx_scenario *sc = &s->peer.sc;
  hexsim_ArmState m;
  hx_massprops mp;
  hx_arm_kin *kin = &s->kin[k % SVC_RING];
  dds_return_t rc;
  memset(&m, 0, sizeof(m));
  strcpy(m.run_id, s->peer.args->run_id);
  m.step = k;
  m.t = (double)k * s->peer.dt;
  m.n_joints = sc->arm.n_joints;
  arm_joints(sc, m.t, m.q, m.qd, m.qdd);
  hx_arm_kinematics(&sc->arm, m.q, m.qd, m.qdd, kin);
  hx_arm_massprops_kin(&sc->arm, kin, &mp);
  m.mass = mp.mass;
  memcpy(m.c, mp.c, sizeof(m.c));
  memcpy(m.cd, mp.cd, sizeof(m.cd));
  memcpy(m.cdd, mp.cdd, sizeof(m.cdd));
  memcpy(m.J_o, mp.J_o, sizeof(m.J_o));
  memcpy(m.J_c, mp.J_c, sizeof(m.J_c));
  memcpy(m.J_c_dot, mp.J_c_dot, sizeof(m.J_c_dot));
  memcpy(m.h_rel, mp.h_rel, sizeof(m.h_rel));
  memcpy(m.h_rel_dot, mp.h_rel_dot, sizeof(m.h_rel_dot));
  if ((rc = dds_write(s->wr_arm, &m)) < 0) {
    svc_peer_fail(&s->peer, "writing ArmState %lld: %s", (long long)k, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* compute and publish ArmWrench k from the kinematics and the vehicle's motion (lock held); 0 or -1 */
static int arm_publish_wrench(armsvc *s, int64_t k)
{
  const arm_motion *mo = &s->motion[k % SVC_RING];
  hexsim_ArmWrench w;
  dds_return_t rc;
  memset(&w, 0, sizeof(w));
  strcpy(w.run_id, s->peer.args->run_id);
  w.step = k;
  w.t = (double)k * s->peer.dt;
  hx_arm_wrench(&s->peer.sc.arm, &s->kin[k % SVC_RING], mo->spec_force_o, mo->rates, mo->ang_accel,
                w.force, w.moment);
  if ((rc = dds_write(s->wr_wrench, &w)) < 0) {
    svc_peer_fail(&s->peer, "writing ArmWrench %lld: %s", (long long)k, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* pump: mass properties as far as granted, then the wrench of every logged step whose state is in
 * (lock held) */
static void arm_pump(void *arg)
{
  armsvc *s = arg;
  int64_t n = s->peer.steps;
  while (s->arm_next < n && s->arm_next <= s->peer.grant && svc_peer_live(&s->peer))
    if (arm_publish_state(s, s->arm_next++) < 0)
      return;
  while (s->wr_next < s->arm_next && s->wr_next < s->st_next && svc_peer_live(&s->peer)) {
    if (s->wr_next % s->every == 0 && arm_publish_wrench(s, s->wr_next) < 0)
      return;
    svc_peer_done(&s->peer, s->wr_next++);
  }
}

/* listener: VehicleState samples, in step order */
static void arm_on_state(dds_entity_t rd, void *arg)
{
  armsvc *s = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&s->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      arm_motion *mo;
      if (!info[i].valid_data || !svc_peer_live(&s->peer))
        continue;
      if (svc_peer_check(&s->peer, buf[i].run_id, buf[i].step, s->st_next, "VehicleState") < 0)
        break;
      mo = &s->motion[s->st_next % SVC_RING];
      memcpy(mo->spec_force_o, buf[i].spec_force_o, sizeof(mo->spec_force_o));
      memcpy(mo->rates, buf[i].rates, sizeof(mo->rates));
      memcpy(mo->ang_accel, buf[i].ang_accel, sizeof(mo->ang_accel));
      s->st_next++;
    }
  arm_pump(s);
  svc_peer_unlock(&s->peer);
}

/* data endpoints and what they must match before "ready" */
static int arm_endpoints(armsvc *s)
{
  const svc_args *a = s->peer.args;
  dds_entity_t pp = s->peer.pp;
  dds_listener_t *l;
  svc_match m[3];
  s->wr_arm = svc_writer(a, pp, svc_topic(a, pp, &hexsim_ArmState_desc, "hexsim_ArmState",
                                          SVC_QOS_STREAM), SVC_QOS_STREAM,
                         SVC_DEPTH(s->peer.window));
  s->wr_wrench = svc_writer(a, pp, svc_topic(a, pp, &hexsim_ArmWrench_desc, "hexsim_ArmWrench",
                                             SVC_QOS_STREAM), SVC_QOS_STREAM,
                         SVC_DEPTH(s->peer.window));
  l = svc_data_listener(arm_on_state, s);
  s->rd_state = svc_reader(a, pp, svc_topic(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                                            SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  m[0] = (svc_match){s->wr_arm, 1, {"plant", "logger", NULL}, "ArmState"};
  m[1] = (svc_match){s->wr_wrench, 1, {"logger", NULL}, "ArmWrench"};
  m[2] = (svc_match){s->rd_state, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&s->peer, m, 3);
}

int main(int argc, char **argv)
{
  svc_args a;
  armsvc *s;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim arm: joint trajectories, composite mass properties\n"
                         "(ArmState, ahead of the plant) and the disturbance wrench (ArmWrench).");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  s = calloc(1, sizeof(*s));
  svc_peer_init(&s->peer, &a, "arm", arm_pump, s);
  if (svc_peer_params(&s->peer) == 0)
    s->every = s->peer.sc.log_every > 0 ? s->peer.sc.log_every : 1;
  if (s->every < 1 || arm_endpoints(s) < 0) {
    svc_peer_fini(&s->peer);
    free(s);
    return SVC_EXIT_SETUP;
  }
  r = svc_peer_run(&s->peer);
  svc_peer_fini(&s->peer);
  free(s);
  return r;
}
