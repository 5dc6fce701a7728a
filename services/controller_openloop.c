/* hexsim-controller-openloop: scripted rotor speeds (common/hx_openloop) over DDS.
 *
 * A controller with no inputs, for validation and system identification: it answers each
 * VehicleState k (k = 0, P, 2P, ...; P = controller.period) with ActuatorCommand k, the script's
 * rotor speeds at t_k held for P steps, whatever the state says. The script's base is the hover
 * trim at step 0's arm pose; with nothing else configured the trim is held. --table FILE adds a
 * table of rotor-speed deviations (rows "t dw_1 .. dw_n", rad/s, held between rows and outside
 * them; hx_openloop_parse_table). Contract: docs/controllers.md. */
#include "svc_ctl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_ctlsim.h"
#include "hx_dyn.h"
#include "hx_openloop.h"

#define TABLE_MAX (1 << 20)   /* bytes, largest --table file */

typedef struct {
  svc_ctl shell;                 /* the controller's DDS side */
  int hold;                      /* P, base steps each command holds for */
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
  const hx_scenario *sc = &c->shell.peer.sc;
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
    svc_peer_fail(&c->shell.peer, "no hover trim within the rotor limits");
    return -1;
  }
  if (!table)
    return 0;
  if (!(text = read_text(table, &len))) {
    svc_peer_fail(&c->shell.peer, "--table %s: cannot read it (or larger than %d bytes)", table,
            TABLE_MAX);
    return -1;
  }
  if ((rc = hx_openloop_parse_table(&c->cfg, text, len, table, err, sizeof(err))) < 0)
    svc_peer_fail(&c->shell.peer, "%s", err);
  free(text);
  return rc;
}

/* ctl_script under the peer's lock; 0 or -1 */
static int ctl_setup(ctl *c, const char *table)
{
  int rc;
  svc_peer_lock(&c->shell.peer);
  rc = ctl_script(c, table);
  svc_peer_unlock(&c->shell.peer);
  return rc;
}

/* the law: the script's speeds at t_k, held for P steps, whatever the state (lock held); 0 */
static int openloop_law(svc_ctl *shell, const hx_vehicle_msg *st, hx_cmd_msg *cmd, char *err,
                        size_t errlen)
{
  ctl *c = shell->law_state;
  hx_openloop_out out;
  (void)err;
  (void)errlen;
  hx_openloop_eval(&c->cfg, st->t, &out);
  cmd->step = st->step;
  cmd->t = st->t;
  cmd->hold_steps = c->hold;
  cmd->n_rotors = out.n;
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  memcpy(cmd->u, out.u, sizeof(cmd->u));
  cmd->clamped = out.clamped;
  return 0;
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
  svc_ctl_init(&c->shell, &a, openloop_law, c);
  if (svc_peer_params(&c->shell.peer) < 0) {
    r = svc_peer_exit_setup(&c->shell.peer);
  } else if (ctl_setup(c, table) < 0) {
    r = svc_peer_exit_setup(&c->shell.peer);
  } else {
    c->hold = hx_ctlsim_hold(&c->shell.peer.sc);
    r = svc_ctl_run(&c->shell);
  }
  svc_peer_fini(&c->shell.peer);
  free(c);
  return r;
}
