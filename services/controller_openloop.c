/* hexsim-controller-openloop: scripted rotor speeds (common/hx_openloop) over DDS.
 *
 * A controller with no inputs, for validation and system identification: it answers each
 * VehicleState k (k = 0, P, 2P, ...; P = controller.period) with ActuatorCommand k, the script's
 * rotor speeds at t_k held for P steps, whatever the state says. The script's base is the hover
 * trim at step 0's arm pose; with nothing else configured the trim is held. --table FILE adds a
 * table of rotor-speed deviations (rows "t dw_1 .. dw_n", rad/s, held between rows and outside
 * them; hx_openloop_parse_table). Contract: docs/controllers.md. */
#include "svc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_ctlsim.h"
#include "hx_dyn.h"
#include "hx_openloop.h"

#define TABLE_MAX (1 << 20)   /* bytes, largest --table file */

typedef struct {
  svc_peer peer;                 /* protocol side */
  dds_entity_t wr_cmd;           /* ActuatorCommand writer */
  int hold;                      /* P, base steps each command holds for */
  int64_t next;                  /* step of the next state expected (a multiple of P) */
  hx_openloop_cfg cfg;           /* the script */
} ctl;

/* read a whole file into a new NUL-terminated buffer (caller frees); NULL on failure */
static char *read_text(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  char *buf = f ? malloc(TABLE_MAX + 1) : NULL;
  if (buf) {
    *len = fread(buf, 1, TABLE_MAX + 1, f);
    if (*len > TABLE_MAX || ferror(f)) {
      free(buf);
      buf = NULL;
    } else {
      buf[*len] = '\0';
    }
  }
  if (f)
    fclose(f);
  return buf;
}

/* the script: rotor speeds, base the hover trim, plus the table if given; 0, or -1 after
 * svc_peer_fail (lock held) */
static int ctl_script(ctl *c, const char *table)
{
  const hx_scenario *sc = &c->peer.sc;
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0}, u[4];
  hx_massprops raw, mp;
  char err[256], *text;
  size_t len;
  int rc;
  hx_openloop_init(&c->cfg, &sc->plant.rotor, HX_OL_ROTOR);
  hx_armsim_joints(sc, 0, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  if (hx_dyn_trim(&sc->plant, &mp, u, c->cfg.base) < 0) {
    svc_peer_fail(&c->peer, "no hover trim within the rotor limits");
    return -1;
  }
  if (!table)
    return 0;
  if (!(text = read_text(table, &len))) {
    svc_peer_fail(&c->peer, "--table %s: cannot read it (or larger than %d bytes)", table,
            TABLE_MAX);
    return -1;
  }
  if ((rc = hx_openloop_parse_table(&c->cfg, text, len, table, err, sizeof(err))) < 0)
    svc_peer_fail(&c->peer, "%s", err);
  free(text);
  return rc;
}

/* ctl_script under the peer's lock; 0 or -1 */
static int ctl_setup(ctl *c, const char *table)
{
  int rc;
  svc_peer_lock(&c->peer);
  rc = ctl_script(c, table);
  svc_peer_unlock(&c->peer);
  return rc;
}

/* answer state k with the script's speeds at t_k, held for P steps (lock held); 0 or -1 */
static int ctl_answer(ctl *c, const hx_vehicle_msg *st)
{
  hexsim_ActuatorCommand s;
  hx_cmd_msg cmd = {0};
  hx_openloop_out out;
  hx_openloop_eval(&c->cfg, st->t, &out);
  cmd.step = st->step;
  cmd.t = st->t;
  cmd.hold_steps = c->hold;
  cmd.n_rotors = out.n;
  memcpy(cmd.omega, out.omega, sizeof(cmd.omega));
  memcpy(cmd.u, out.u, sizeof(cmd.u));
  cmd.clamped = out.clamped;
  svc_cmd_to(c->peer.args->run_id, &cmd, &s);
  if (dds_write(c->wr_cmd, &s) < 0) {
    svc_peer_fail(&c->peer, "writing ActuatorCommand %lld", (long long)s.step);
    return -1;
  }
  c->next = st->step + c->hold;
  return 0;
}

/* pump: every step before the next state is done, there is nothing to do for them (lock held) */
static void ctl_pump(void *arg)
{
  ctl *c = arg;
  int64_t d = c->next - 1 < c->peer.steps - 1 ? c->next - 1 : c->peer.steps - 1;
  if (d > c->peer.done)
    svc_peer_done(&c->peer, d);
}

/* listener: each VehicleState is a step to answer, in order */
static void ctl_on_state(dds_entity_t rd, void *arg)
{
  ctl *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&c->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      hx_vehicle_msg st;
      if (!info[i].valid_data || !svc_peer_live(&c->peer))
        continue;
      if (svc_peer_check(&c->peer, buf[i].run_id, buf[i].step, c->next, "VehicleState") < 0)
        break;
      svc_vehicle_from(&buf[i], &st);
      if (ctl_answer(c, &st) < 0)
        break;
      ctl_pump(c);
    }
  svc_peer_unlock(&c->peer);
}

/* the two data endpoints, matched with the plant before "ready"; 0 or -1 */
static int ctl_endpoints(ctl *c)
{
  const svc_args *a = c->peer.args;
  dds_entity_t pp = c->peer.pp, rd;
  dds_listener_t *l = svc_data_listener(ctl_on_state, c);
  svc_match m[2];
  c->wr_cmd = svc_writer(a, pp, svc_topic(a, pp, &hexsim_ActuatorCommand_desc,
                                          "hexsim_ActuatorCommand", SVC_QOS_STREAM),
                         SVC_QOS_STREAM, SVC_DEPTH(c->peer.window));
  rd = svc_reader(a, pp, svc_topic(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                                   SVC_QOS_STREAM), SVC_QOS_STREAM, l);
  dds_delete_listener(l);
  m[0] = (svc_match){c->wr_cmd, 1, {"plant", NULL}, "ActuatorCommand"};
  m[1] = (svc_match){rd, 0, {"plant", NULL}, "VehicleState"};
  return svc_peer_ready(&c->peer, m, 2);
}

/* take this service's own option --table FILE out of argv; *table = FILE or NULL; 0, or -1 */
static int take_table(int *argc, char **argv, const char **table)
{
  int j = 1;
  *table = NULL;
  for (int i = 1; i < *argc; i++) {
    if (strcmp(argv[i], "--table") != 0) {
      argv[j++] = argv[i];
    } else if (i + 1 < *argc) {
      *table = argv[++i];
    } else {
      fprintf(stderr, "%s: --table needs a FILE\n", argv[0]);
      return -1;
    }
  }
  *argc = j;
  argv[j] = NULL;
  return 0;
}

int main(int argc, char **argv)
{
  svc_args a;
  ctl *c;
  const char *table;
  int r = take_table(&argc, argv, &table);
  if (r == 0)
    r = svc_args_parse(&a, argc, argv, 0,
                       "Open-loop rotor speeds: the hover trim, plus --table FILE of rotor-speed\n"
                       "deviations (rows \"t dw_1 .. dw_n\", rad/s, held).");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  svc_peer_init(&c->peer, &a, "controller", 0, ctl_pump, c);
  if (svc_peer_params(&c->peer) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else if (ctl_setup(c, table) < 0) {
    r = svc_peer_exit_setup(&c->peer);
  } else {
    c->hold = hx_ctlsim_hold(&c->peer.sc);
    r = ctl_endpoints(c) < 0 ? svc_peer_exit_setup(&c->peer) : svc_peer_run(&c->peer);
  }
  svc_peer_fini(&c->peer);
  free(c);
  return r;
}
