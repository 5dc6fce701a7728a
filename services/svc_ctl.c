/* svc_ctl: the DDS shell every controller process shares (svc_ctl.h). */
#include "svc_ctl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "svc_msg.h"

#define SVC_CTL_MAX_OPTS 8   /* service options one controller takes */

/* the arm's mass properties at t_k into c->mp, unless they are there already (lock held). They
 * are hx_armsim_massprops' (those at t_k of the motion the arm sends as ArmMotion; the arm's
 * motion is prescribed by the scenario), rather than read from that topic: the start-up barrier
 * makes only the arm's writer match the plant. They depend on k alone, so the controller computes
 * those of its next update once it has written a command, while the plant integrates, instead
 * of between the state and the command, on the step's critical path */
static void svc_ctl_massprops(svc_ctl *c, int64_t k)
{
  if (c->mp_step == k)
    return;
  hx_armsim_massprops(&c->peer.sc, k, &c->mp);
  c->mp_step = k;
}

/* answer state st with the controller's command and write it (lock held); 0 or -1 */
static int svc_ctl_answer(svc_ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd;
  char err[256];
  dds_return_t rc;
  svc_ctl_massprops(c, st->step);
  if (hx_ctl_step(&c->ctl, &c->peer.sc, st, &c->mp, &cmd, err, sizeof(err)) < 0) {
    svc_peer_fail(&c->peer, "%s", err);
    return -1;
  }
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if ((rc = dds_write(c->wr_cmd, &s)) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld: %s", (long long)s.step, dds_strretcode(-rc));
    return -1;
  }
  c->last = st->step;
  return 0;
}

/* pump: every step before the next state is done, since there is nothing to do for them
 * until their state comes (lock held). The controller notes whom it waits for only once it
 * rejected states meanwhile: then it is stuck on the plant's data, not just idle */
static void svc_ctl_pump(void *arg)
{
  svc_ctl *c = arg;
  int64_t next = c->ctl.next;
  int64_t d = next - 1 < c->peer.steps - 1 ? next - 1 : c->peer.steps - 1;
  if (d > c->peer.done)
    svc_peer_done(&c->peer, d);
  if (svc_peer_rejected_since_done(&c->peer) && next < c->peer.steps)
    svc_peer_wait_for(&c->peer, "plant", "VehicleState", next);
}

/* listener: VehicleState samples, exactly the steps the controller answers. The mass
 * properties of the next update are computed after the command is out (svc_ctl_massprops) */
static void svc_ctl_on_state(dds_entity_t rd, void *arg)
{
  svc_ctl *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n = SVC_TAKE_MAX;
  svc_peer_lock(&c->peer);
  while (n == SVC_TAKE_MAX && (n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      hx_vehicle_msg st;
      /* validated (run, numbers, step, writer) and counted; a rejected state is not answered */
      if (!info[i].valid_data || !svc_peer_live(&c->peer) ||
          !svc_take_vehicle(&c->peer, &c->pin_state, &buf[i], &info[i], c->ctl.next, c->last, &st))
        continue;
      if (svc_ctl_answer(c, &st) < 0)
        break;
      svc_ctl_pump(c);
    }
  if (svc_peer_live(&c->peer)) {
    svc_ctl_pump(c);
    if (c->ctl.next < c->peer.steps)
      svc_ctl_massprops(c, c->ctl.next);
  }
  svc_peer_unlock(&c->peer);
}

/* the two data endpoints, matched with the plant before "ready"; 0 or -1 */
static int svc_ctl_endpoints(svc_ctl *c)
{
  const svc_args *a = c->peer.args;
  dds_entity_t pp = c->peer.pp, rd;
  svc_match m[2];
  c->wr_cmd = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                            SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
  rd = svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                     SVC_QOS_STREAM, svc_ctl_on_state, c);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

/* take the controller's own options out of argv, each found in given[] with its value (NULL:
 * none), each tried on a blank scenario so that a bad value fails at once; 0, or -1 with a
 * message */
static int svc_ctl_take_options(int *argc, char **argv, const svc_ctl_opt *opts, int n,
                                int *given, const char **value)
{
  static hx_scenario blank;
  char err[512];
  int j = 1;
  for (int i = 1; i < *argc; i++) {
    int k = 0;
    while (k < n && strcmp(argv[i], opts[k].flag) != 0)
      k++;
    if (k == n) {
      argv[j++] = argv[i];
    } else if (opts[k].takes_value && i + 1 >= *argc) {
      fprintf(stderr, "%s: %s needs a value\n", argv[0], argv[i]);
      return -1;
    } else {
      given[k] = 1;
      value[k] = opts[k].takes_value ? argv[++i] : NULL;
      if (opts[k].apply(&blank, value[k], err, sizeof(err)) < 0) {
        fprintf(stderr, "%s: %s: %s\n", argv[0], opts[k].flag, err);
        return -1;
      }
    }
  }
  *argc = j;
  argv[j] = NULL;
  return 0;
}

/* the options over the run's scenario, then the controller opened; 0, or -1 after
 * svc_peer_fail (lock held) */
static int svc_ctl_setup(svc_ctl *c, const char *name, const svc_ctl_opt *opts, int n,
                         const int *given, const char *const *value)
{
  char err[1024];
  for (int k = 0; k < n; k++)
    if (given[k] && opts[k].apply(&c->peer.sc, value[k], err, sizeof(err)) < 0) {
      svc_peer_fail(&c->peer, "%s: %s", opts[k].flag, err);
      return -1;
    }
  if (hx_ctl_open(&c->ctl, name, &c->peer.sc, err, sizeof(err)) < 0) {
    svc_peer_fail(&c->peer, "%s", err);
    return -1;
  }
  return 0;
}

int svc_ctl_main(int argc, char **argv, const char *name, const char *what, const svc_ctl_opt *opts,
                 int n)
{
  svc_args a;
  svc_ctl *c;
  int given[SVC_CTL_MAX_OPTS] = {0}, r;
  const char *value[SVC_CTL_MAX_OPTS] = {0};
  if (n > SVC_CTL_MAX_OPTS || svc_ctl_take_options(&argc, argv, opts, n, given, value) < 0)
    return SVC_EXIT_SETUP;
  if ((r = svc_args_parse(&a, argc, argv, 0, what)) != 0)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  if (!c)
    return SVC_EXIT_SETUP;
  c->last = -1;
  c->mp_step = -1;
  svc_peer_init(&c->peer, &a, "controller", 0, svc_ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else {
    svc_peer_lock(&c->peer);
    r = svc_ctl_setup(c, name, opts, n, given, value);
    svc_peer_unlock(&c->peer);
    r = r < 0 || svc_ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  hx_ctl_close(&c->ctl);
  free(c);
  return r;
}
