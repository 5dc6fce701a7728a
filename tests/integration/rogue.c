/* rogue: a stranger writing ActuatorCommands into a run, for rogue-publisher.sh.
 *
 * Security off, a process that knows the run id can join the run's partition and write to any
 * topic. This one, on the same loopback configuration as the run, does so in two ways:
 *
 *   rogue [--at-step K] [--rounds R] --run-id ID [--dds-config FILE]
 *     joins a running run beside the real controller: it reads VehicleState (to know where the
 *     run is), and at the first R states from step K on writes, per state k, one command of each
 *     kind below (14 per round), then waits until the plant has them all and prints on stdout
 *     `sent nonfinite=N range=N run_id=N duplicate=N stale=N future=N source=N`.
 *
 *   rogue --mode controller <service arguments>
 *     is the run's controller (hexsim run --controller-cmd): it answers VehicleState 0 with two
 *     non-finite commands and one out of range (3 commands), and nothing else.
 *
 * Kinds, for state k with P the controller period: "source" well-formed commands with every
 * rotor at omega_max, for k (written first, to race the real controller's answer) and for
 * k + P (written last: by then the plant most likely expects it); "nonfinite"
 * a NaN rotor speed, an infinite time, a NaN virtual input; "range" one ulp above omega_max,
 * one ulp below omega_min, one rotor too many, a hold of P + 1; "run_id" another run's id, a
 * longer one; "duplicate" step k - P; "stale" step k - 1; "future" steps k + 100 P and
 * k + 100 P + 1. Each kind is what the plant counts it as if it checks the run id, the numbers,
 * the step and the writer in that order (docs/protocol.md, Validation). The step verdicts
 * depend on what the plant took before: "stale" and "source" for k count as "duplicate" when
 * the real command for k came first, "source" for k + P as "future" when it did not.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hexsim.h"
#include "svc_dds.h"
#include "svc_peer.h"

#define ROGUE_WAIT 30.0   /* s, bound of every wait */

typedef struct {
  int controller;         /* 1: --mode controller */
  int64_t at_step;        /* the first state to answer is the first at or after this step */
  int rounds;             /* states answered */
} rogue_opts;

/* how many commands of each kind were written */
typedef struct {
  int nonfinite, range, run_id, duplicate, stale, future, source;
} rogue_sent;

/* take the rogue's own options out of argv (the rest are the service's); 0 or -1 */
static int rogue_opts_take(int *argc, char **argv, rogue_opts *o)
{
  int out = 1;
  o->controller = 0;
  o->at_step = 0;
  o->rounds = 3;
  for (int i = 1; i < *argc; i++) {
    if (strcmp(argv[i], "--mode") == 0 && i + 1 < *argc) {
      o->controller = strcmp(argv[++i], "controller") == 0;
    } else if (strcmp(argv[i], "--at-step") == 0 && i + 1 < *argc) {
      o->at_step = atoll(argv[++i]);
    } else if (strcmp(argv[i], "--rounds") == 0 && i + 1 < *argc) {
      o->rounds = atoi(argv[++i]);
    } else {
      argv[out++] = argv[i];
    }
  }
  *argc = out;
  return o->rounds >= 1 ? 0 : -1;
}

/* a well-formed command for state k: every rotor at omega_max */
static void rogue_base(const svc_args *a, const hx_scenario *sc, int64_t k, hexsim_ActuatorCommand *c)
{
  memset(c, 0, sizeof(*c));
  snprintf(c->run_id, sizeof(c->run_id), "%s", a->run_id);
  c->step = k;
  c->t = (double)k * sc->dt;
  c->hold_steps = hx_scenario_hold(sc);
  c->n_rotors = sc->plant.rotor.n;
  for (int i = 0; i < sc->plant.rotor.n; i++)
    c->omega[i] = sc->plant.rotor.omega_max;
}

/* write one command; exits on a DDS error */
static void rogue_write(const svc_args *a, dds_entity_t wr, const hexsim_ActuatorCommand *c, int *count)
{
  SVC_CHECK(a->prog, dds_write(wr, c), "dds_write ActuatorCommand");
  (*count)++;
}

/* the 14 commands of one round at state k */
static void rogue_round(const svc_args *a, const hx_scenario *sc, dds_entity_t wr, int64_t k,
                        rogue_sent *s)
{
  const hx_rotor_cfg *rc = &sc->plant.rotor;
  int P = hx_scenario_hold(sc);
  hexsim_ActuatorCommand c;
  rogue_base(a, sc, k, &c);
  rogue_write(a, wr, &c, &s->source);
  rogue_base(a, sc, k, &c); c.omega[0] = NAN; rogue_write(a, wr, &c, &s->nonfinite);
  rogue_base(a, sc, k, &c); c.t = INFINITY; rogue_write(a, wr, &c, &s->nonfinite);
  rogue_base(a, sc, k, &c); c.u[1] = NAN; rogue_write(a, wr, &c, &s->nonfinite);
  rogue_base(a, sc, k, &c); c.omega[0] = nextafter(rc->omega_max, INFINITY); rogue_write(a, wr, &c, &s->range);
  rogue_base(a, sc, k, &c); c.omega[1] = nextafter(rc->omega_min, -INFINITY); rogue_write(a, wr, &c, &s->range);
  rogue_base(a, sc, k, &c); c.n_rotors = rc->n + 1; rogue_write(a, wr, &c, &s->range);
  rogue_base(a, sc, k, &c); c.hold_steps = P + 1; rogue_write(a, wr, &c, &s->range);
  rogue_base(a, sc, k, &c); snprintf(c.run_id, sizeof(c.run_id), "another-run"); rogue_write(a, wr, &c, &s->run_id);
  rogue_base(a, sc, k, &c); snprintf(c.run_id, sizeof(c.run_id), "%.61sx", a->run_id); rogue_write(a, wr, &c, &s->run_id);
  rogue_base(a, sc, k - P, &c); rogue_write(a, wr, &c, &s->duplicate);
  rogue_base(a, sc, k - 1, &c); rogue_write(a, wr, &c, &s->stale);
  rogue_base(a, sc, k + 100 * (int64_t)P, &c); rogue_write(a, wr, &c, &s->future);
  rogue_base(a, sc, k + 100 * (int64_t)P + 1, &c); rogue_write(a, wr, &c, &s->future);
  rogue_base(a, sc, k + P, &c); rogue_write(a, wr, &c, &s->source);
}

/* the run's scenario and the launch's instance (a->instance: the rogue joins that launch's
 * partition) from its RunParams; 0 or -1 */
static int rogue_params(svc_args *a, dds_entity_t pp, hx_scenario *sc)
{
  dds_entity_t rd = svc_reader_of(a, pp, &hexsim_RunParams_desc, "hexsim_RunParams",
                                  SVC_QOS_STATE, NULL, NULL);
  double t_end = svc_now() + ROGUE_WAIT;
  char err[512];
  while (svc_now() < t_end) {
    void *ptr[1] = {NULL};
    dds_sample_info_t info;
    if (dds_take(rd, ptr, &info, 1, 1) > 0) {
      const hexsim_RunParams *rp = ptr[0];
      int r = info.valid_data ? hx_scenario_load_string(rp->scenario, strlen(rp->scenario), "RunParams",
                                                        sc, err, sizeof(err)) : -2;
      if (r == 0)
        a->instance = rp->instance;
      dds_return_loan(rd, ptr, 1);
      if (r == 0)
        return 0;
      if (r == -1) {
        svc_log(a->prog, "fatal: the run's scenario: %s", err);
        return -1;
      }
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  svc_log(a->prog, "fatal: no RunParams for run %s within %g s", a->run_id, ROGUE_WAIT);
  return -1;
}

/* the step of the first VehicleState at or after `from`, or -1 if none came within the wait */
static int64_t rogue_state_from(dds_entity_t rd, int64_t from)
{
  double t_end = svc_now() + ROGUE_WAIT;
  while (svc_now() < t_end) {
    hexsim_VehicleState buf[SVC_TAKE_MAX];
    dds_sample_info_t info[SVC_TAKE_MAX];
    int n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info);
    for (int i = 0; i < n; i++)
      if (info[i].valid_data && buf[i].step >= from)
        return buf[i].step;
    if (n <= 0)
      dds_sleepfor(DDS_MSECS(1));
  }
  return -1;
}

/* beside the real controller: R rounds of the 14 commands; the exit status */
static int rogue_stranger(svc_args *a, const rogue_opts *o)
{
  dds_entity_t pp = svc_participant(a, "controller"), rd, wr;
  hx_scenario *sc = calloc(1, sizeof(*sc));
  dds_publication_matched_status_t st = {0};
  rogue_sent s = {0};
  int64_t k = o->at_step;
  double t_end;
  if (rogue_params(a, pp, sc) < 0)
    return 1;
  rd = svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                     SVC_QOS_STREAM, NULL, NULL);
  wr = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                     SVC_QOS_STREAM, 64);
  for (t_end = svc_now() + ROGUE_WAIT; st.current_count < 1 && svc_now() < t_end;) {
    dds_get_publication_matched_status(wr, &st);
    dds_sleepfor(DDS_MSECS(5));
  }
  for (int r = 0; r < o->rounds; r++) {
    if ((k = rogue_state_from(rd, k)) < 0 || k + 101 * (int64_t)hx_scenario_hold(sc) >= sc->steps) {
      svc_log(a->prog, "fatal: the run ended (or is too near its end) before round %d", r + 1);
      return 1;
    }
    rogue_round(a, sc, wr, k, &s);
    k++;
  }
  SVC_CHECK(a->prog, dds_wait_for_acks(wr, DDS_SECS(10)), "dds_wait_for_acks");
  printf("sent nonfinite=%d range=%d run_id=%d duplicate=%d stale=%d future=%d source=%d\n",
         s.nonfinite, s.range, s.run_id, s.duplicate, s.stale, s.future, s.source);
  fflush(stdout);
  svc_participant_delete(pp);
  free(sc);
  return 0;
}

/* the bad controller's context */
typedef struct {
  svc_peer peer;          /* participant "controller" */
  dds_entity_t wr_cmd;    /* ActuatorCommand writer */
  int answered;           /* 1 once state 0 got its three bad commands */
} rogue_ctl;

/* nothing to do between states: this controller never makes progress */
static void rogue_ctl_pump(void *arg)
{
  (void)arg;
}

/* listener: answer state 0 with two non-finite commands and one out of range */
static void rogue_ctl_on_state(dds_entity_t rd, void *arg)
{
  rogue_ctl *c = arg;
  const hx_scenario *sc = &c->peer.sc;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n, dummy = 0;
  svc_peer_lock(&c->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n && !c->answered; i++) {
      hexsim_ActuatorCommand cmd;
      if (!info[i].valid_data || buf[i].step != 0)
        continue;
      rogue_base(c->peer.args, sc, 0, &cmd); cmd.omega[2] = NAN; rogue_write(c->peer.args, c->wr_cmd, &cmd, &dummy);
      rogue_base(c->peer.args, sc, 0, &cmd); cmd.u[0] = -INFINITY; rogue_write(c->peer.args, c->wr_cmd, &cmd, &dummy);
      rogue_base(c->peer.args, sc, 0, &cmd); cmd.omega[3] = 2 * sc->plant.rotor.omega_max; rogue_write(c->peer.args, c->wr_cmd, &cmd, &dummy);
      c->answered = 1;
    }
  svc_peer_unlock(&c->peer);
}

/* as the run's controller: the exit status of the run as this service saw it */
static int rogue_controller(const svc_args *a)
{
  rogue_ctl *c = calloc(1, sizeof(*c));
  dds_entity_t pp, rd;
  svc_match m[2];
  int r;
  svc_peer_init(&c->peer, a, "controller", 0, rogue_ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else {
    pp = c->peer.pp;
    a = c->peer.args;   /* with the launch's instance, from RunParams */
    c->wr_cmd = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                              SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
    rd = svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                       SVC_QOS_STREAM, rogue_ctl_on_state, c);
    m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
    m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
    r = svc_peer_ready(&c->peer, m, 2) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}

int main(int argc, char **argv)
{
  svc_args a;
  rogue_opts o;
  int r;
  if (rogue_opts_take(&argc, argv, &o) < 0) {
    fprintf(stderr, "rogue: --rounds must be >= 1\n");
    return SVC_EXIT_SETUP;
  }
  r = svc_args_parse(&a, argc, argv, 0,
                     "A stranger writing ActuatorCommands into a run (tests only):\n"
                     "[--at-step K] [--rounds R], or --mode controller.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  return o.controller ? rogue_controller(&a) : rogue_stranger(&a, &o);
}
