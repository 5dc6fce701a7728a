/* hexsim-plant: the vehicle's equations of motion over DDS.
 *
 * Step k (docs/protocol.md): with ArmState k (mass properties at t_k, after
 * the scenario's coupling mode, hx_dyn_couple) and the ActuatorCommand that
 * holds at k, integrate x_k to x_k+1 over [t_k, t_k+1] (hx_integ: CVODE, or
 * RK2/RK4 as the scenario says) and publish VehicleState k+1 at once: the
 * plant answers a command with the next state. VehicleState 0 goes out when
 * step 0 is granted and ArmState 0 is there. */
#include "svc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  svc_peer peer;                       /* protocol side */
  dds_entity_t rd_arm;                 /* ArmState reader */
  dds_entity_t rd_cmd;                 /* ActuatorCommand reader */
  dds_entity_t wr_state;               /* VehicleState writer */
  hx_integ *ig;                        /* the integrator */
  int nx;                              /* state length */
  double x[HX_NX_MAX];                 /* state at t_next */
  hx_massprops frozen;                 /* ArmState 0 as sent: the pose of coupling "none" */
  double omega0[HX_MAX_ROTORS];        /* rad/s, initial rotor speeds */
  int64_t next;                        /* next step to integrate; -1 until VehicleState 0 is out */
  int64_t arm_next;                    /* next ArmState expected */
  hx_massprops arm[SVC_RING];          /* mass properties by step (ring) */
  hexsim_ActuatorCommand cmd[SVC_RING];/* commands by the step they start at (ring) */
  int have_cmd[SVC_RING];              /* 1 where cmd[] holds an unused command */
  hexsim_ActuatorCommand cur;          /* command in force */
  int64_t cmd_next;                    /* step the next command must start at */
} plant;

/* mass properties from an ArmState sample */
static void plant_mp_from(hx_massprops *mp, const hexsim_ArmState *s)
{
  mp->mass = s->mass;
  memcpy(mp->c, s->c, sizeof(mp->c));
  memcpy(mp->cd, s->cd, sizeof(mp->cd));
  memcpy(mp->cdd, s->cdd, sizeof(mp->cdd));
  memcpy(mp->J_o, s->J_o, sizeof(mp->J_o));
  memcpy(mp->J_c, s->J_c, sizeof(mp->J_c));
  memcpy(mp->J_c_dot, s->J_c_dot, sizeof(mp->J_c_dot));
  memcpy(mp->h_rel, s->h_rel, sizeof(mp->h_rel));
  memcpy(mp->h_rel_dot, s->h_rel_dot, sizeof(mp->h_rel_dot));
}

/* publish VehicleState k from the state x under input `in` (lock held); 0 or -1 */
static int plant_publish(plant *p, int64_t k, const hx_plant_input *in)
{
  const hx_plant_cfg *cfg = &p->peer.sc.plant;
  hexsim_VehicleState s;
  hx_dyn_out out;
  dds_return_t rc;
  double t = (double)k * p->peer.dt;
  hx_dyn_output(cfg, in, t, p->x, &out);
  memset(&s, 0, sizeof(s));
  strcpy(s.run_id, p->peer.args->run_id);
  s.step = k;
  s.t = t;
  memcpy(s.pos_c, &p->x[0], sizeof(s.pos_c));
  memcpy(s.vel_c, &p->x[3], sizeof(s.vel_c));
  memcpy(s.quat, &p->x[6], sizeof(s.quat));
  memcpy(s.rates, &p->x[10], sizeof(s.rates));
  memcpy(s.euler, out.euler, sizeof(s.euler));
  memcpy(s.pos_o, out.p_o, sizeof(s.pos_o));
  memcpy(s.vel_o, out.v_o, sizeof(s.vel_o));
  s.altitude = out.altitude;
  s.n_rotors = cfg->rotor.n;
  memcpy(s.rotor_speed, out.omega, sizeof(double) * (size_t)cfg->rotor.n);
  s.thrust = out.thrust;
  memcpy(s.accel_c, out.a_c, sizeof(s.accel_c));
  memcpy(s.ang_accel, out.wd, sizeof(s.ang_accel));
  memcpy(s.spec_force_o, out.spec_force_o, sizeof(s.spec_force_o));
  s.integ_failures = (int32_t)hx_integ_get_stats(p->ig)->failures;
  if ((rc = dds_write(p->wr_state, &s)) < 0) {
    svc_peer_fail(&p->peer, "writing VehicleState %lld: %s", (long long)k, dds_strretcode(-rc));
    return -1;
  }
  return 0;
}

/* initial state from ArmState 0 and the trim; publish VehicleState 0 (lock held) */
static void plant_start(plant *p)
{
  const hx_scenario *sc = &p->peer.sc;
  hx_plant_input in;
  double u[4];
  memset(&in, 0, sizeof(in));
  p->frozen = p->arm[0];
  hx_dyn_couple(&sc->plant, &p->arm[0], &p->frozen, &in.mp);
  if (sc->init_trim) {
    if (hx_dyn_trim(&sc->plant, &in.mp, u, p->omega0) < 0) {
      svc_peer_fail(&p->peer, "no hover trim within the rotor limits (init.trim)");
      return;
    }
  } else {
    memset(p->omega0, 0, sizeof(p->omega0));
    hx_rotor_clamp(&sc->plant.rotor, p->omega0);
  }
  hx_dyn_init_state(&sc->plant, &in.mp, sc->init_pos, sc->init_euler, p->omega0, p->x);
  memcpy(in.omega_cmd, p->omega0, sizeof(in.omega_cmd));
  if (plant_publish(p, 0, &in) == 0)
    p->next = 0;
}

/* the command that holds at step k, or NULL if it has not arrived (lock held) */
static const hexsim_ActuatorCommand *plant_command(plant *p, int64_t k)
{
  int i = (int)(k % SVC_RING);
  if (p->cur.hold_steps > 0 && k < p->cur.step + p->cur.hold_steps)
    return &p->cur;
  if (!p->have_cmd[i] || p->cmd[i].step != k)
    return NULL;
  p->cur = p->cmd[i];
  p->have_cmd[i] = 0;
  return &p->cur;
}

/* integrate step k and publish VehicleState k+1; 0, or -1 when it cannot yet (lock held) */
static int plant_step(plant *p, int64_t k)
{
  const hx_scenario *sc = &p->peer.sc;
  const hexsim_ActuatorCommand *cmd;
  hx_plant_input in;
  double t0 = (double)k * p->peer.dt;
  if (k > p->peer.grant || k >= p->arm_next || !(cmd = plant_command(p, k)))
    return -1;
  memset(&in, 0, sizeof(in));
  in.t0 = t0;
  memcpy(in.omega_cmd, cmd->omega, sizeof(double) * (size_t)sc->plant.rotor.n);
  hx_dyn_couple(&sc->plant, &p->arm[k % SVC_RING], &p->frozen, &in.mp);
  if (hx_integ_step(p->ig, &in, t0, p->peer.dt, p->x) < 0) {
    svc_peer_fail(&p->peer, "integrator (%s) failed at step %lld, t = %g s: %s",
                  hx_integ_name(sc->integ.kind), (long long)k, t0, hx_integ_last_error(p->ig));
    return -1;
  }
  if (plant_publish(p, k + 1, &in) < 0)
    return -1;
  p->next = k + 1;
  svc_peer_done(&p->peer, k);
  return 0;
}

/* pump: do every step the data and the grant allow (lock held) */
static void plant_pump(void *arg)
{
  plant *p = arg;
  if (p->next < 0 && p->peer.grant >= 0 && p->arm_next > 0)
    plant_start(p);
  while (p->next >= 0 && p->next < p->peer.steps && svc_peer_live(&p->peer))
    if (plant_step(p, p->next) < 0)
      break;
}

/* listener: ArmState samples, in step order */
static void plant_on_arm(dds_entity_t rd, void *arg)
{
  plant *p = arg;
  hexsim_ArmState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&p->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data || !svc_peer_live(&p->peer))
        continue;
      if (svc_peer_check(&p->peer, buf[i].run_id, buf[i].step, p->arm_next, "ArmState") < 0)
        break;
      plant_mp_from(&p->arm[p->arm_next % SVC_RING], &buf[i]);
      p->arm_next++;
    }
  plant_pump(p);
  svc_peer_unlock(&p->peer);
}

/* listener: ActuatorCommand samples, each starting where the last one's hold ends */
static void plant_on_cmd(dds_entity_t rd, void *arg)
{
  plant *p = arg;
  hexsim_ActuatorCommand buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n, nr = p->peer.sc.plant.rotor.n;
  svc_peer_lock(&p->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      const hexsim_ActuatorCommand *c = &buf[i];
      if (!info[i].valid_data || !svc_peer_live(&p->peer))
        continue;
      if (svc_peer_check(&p->peer, c->run_id, c->step, p->cmd_next, "ActuatorCommand") < 0)
        break;
      if (c->hold_steps < 1 || c->n_rotors != nr) {
        svc_peer_fail(&p->peer, "ActuatorCommand %lld: hold %d steps, %d rotors (the plant has %d)",
                      (long long)c->step, (int)c->hold_steps, (int)c->n_rotors, nr);
        break;
      }
      p->cmd[c->step % SVC_RING] = *c;
      p->have_cmd[c->step % SVC_RING] = 1;
      p->cmd_next = c->step + c->hold_steps;
    }
  plant_pump(p);
  svc_peer_unlock(&p->peer);
}

/* data endpoints and what they must match before "ready" */
static int plant_endpoints(plant *p)
{
  const svc_args *a = p->peer.args;
  dds_entity_t pp = p->peer.pp;
  dds_listener_t *l;
  svc_match m[3];
  p->wr_state = svc_writer(a, pp, svc_topic(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                                            SVC_QOS_STREAM), SVC_QOS_STREAM,
                         SVC_DEPTH(p->peer.window));
  l = svc_data_listener(plant_on_arm, p);
  p->rd_arm = svc_reader(a, pp, svc_topic(a, pp, &hexsim_ArmState_desc, "hexsim_ArmState",
                                          SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  l = svc_data_listener(plant_on_cmd, p);
  p->rd_cmd = svc_reader(a, pp, svc_topic(a, pp, &hexsim_ActuatorCommand_desc,
                                          "hexsim_ActuatorCommand", SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  m[0] = (svc_match){p->wr_state, 1, {"controller", "arm", "logger", NULL}, "VehicleState"};
  m[1] = (svc_match){p->rd_arm, 0, {"arm", NULL}, "ArmState"};
  m[2] = (svc_match){p->rd_cmd, 0, {"controller", NULL}, "ActuatorCommand"};
  return svc_peer_ready(&p->peer, m, 3);
}

/* the integrator for the run's scenario; 0 or -1 with a message */
static int plant_integ(plant *p)
{
  char err[256];
  const hx_scenario *sc = &p->peer.sc;
  p->nx = hx_dyn_nx(&sc->plant);
  if (!(p->ig = hx_integ_create(&sc->integ, &sc->plant, p->nx, err, sizeof(err)))) {
    svc_peer_lock(&p->peer);
    svc_peer_fail(&p->peer, "integrator: %s", err);
    svc_peer_unlock(&p->peer);
    return -1;
  }
  return 0;
}

int main(int argc, char **argv)
{
  svc_args a;
  plant *p;
  int r = svc_args_parse(&a, argc, argv, 0,
                         "The hexsim plant: integrates the vehicle (scenario from the clock's\n"
                         "RunParams), answers each ActuatorCommand with the next VehicleState.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  p = calloc(1, sizeof(*p));
  p->next = -1;
  svc_peer_init(&p->peer, &a, "plant", plant_pump, p);
  if (svc_peer_params(&p->peer) < 0 || plant_integ(p) < 0 || plant_endpoints(p) < 0) {
    svc_peer_fini(&p->peer);
    if (p->ig)
      hx_integ_destroy(p->ig);
    free(p);
    return SVC_EXIT_SETUP;
  }
  r = svc_peer_run(&p->peer);
  svc_peer_fini(&p->peer);
  if (p->ig)
    hx_integ_destroy(p->ig);
  free(p);
  return r;
}
