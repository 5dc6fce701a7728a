/* hexsim-controller-openloop: scripted rotor speeds (common/laws/hx_openloop) over DDS.
 *
 * A controller with no inputs, for validation and system identification: it answers each
 * VehicleState k (k = 0, P, 2P, ...; P = controller.period) with ActuatorCommand k, the script's
 * rotor speeds at t_k held for P steps, whatever the state says. The script's channels are of one
 * kind (--kind): rotor speeds (default), the paper's virtual inputs, or a wrench (thrust and moment
 * about O); their base is the hover trim at step 0's arm pose in that kind, held with nothing else
 * configured. --table FILE adds a table of deviations from it (rows "t v_1 .. v_n" in the kind's
 * units, held between rows and outside them; hx_openloop_parse_table). Contract:
 * docs/controllers.md. */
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

/* the hover trim in the script's kind: rotor speeds, virtual inputs, or the wrench they make
 * (thrust N up along -z_B, moment about O) */
static void trim_base(hx_openloop_cfg *cfg, const hx_rotor_cfg *rotor, const double u[4],
                      const double *omega)
{
  static const double origin[3] = {0, 0, 0};
  double force[3], moment[3];
  if (cfg->kind == HX_OL_VIRTUAL) {
    memcpy(cfg->base, u, 4 * sizeof(double));
  } else if (cfg->kind == HX_OL_WRENCH) {
    hx_rotor_wrench(rotor, omega, origin, force, moment);
    cfg->base[0] = -force[2];
    memcpy(&cfg->base[1], moment, sizeof moment);
  } else {
    memcpy(cfg->base, omega, (size_t)rotor->n * sizeof(double));
  }
}

/* the script: channels of kind, base the hover trim, plus the table if given; 0, or -1 after
 * svc_peer_fail (lock held) */
static int ctl_script(ctl *c, hx_ol_kind kind, const char *table)
{
  const hx_scenario *sc = &c->shell.peer.sc;
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0}, u[4];
  double omega[HX_MAX_ROTORS];
  hx_massprops raw, mp;
  char err[256], *text;
  size_t len;
  int rc;
  hx_openloop_init(&c->cfg, &sc->plant.rotor, kind);
  hx_armsim_joints(sc, 0, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  if (hx_dyn_trim(&sc->plant, &mp, u, omega) < 0) {
    svc_peer_fail(&c->shell.peer, "no hover trim within the rotor limits");
    return -1;
  }
  trim_base(&c->cfg, &sc->plant.rotor, u, omega);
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
static int ctl_setup(ctl *c, hx_ol_kind kind, const char *table)
{
  int rc;
  svc_peer_lock(&c->shell.peer);
  rc = ctl_script(c, kind, table);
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
  svc_ctl_command(st, c->hold, out.n, out.omega, out.u, out.clamped, cmd);
  return 0;
}

/* the kind named (rotor, virtual, wrench); 0, or -1 if none is */
static int parse_kind(const char *name, hx_ol_kind *kind)
{
  static const hx_ol_kind kinds[] = {HX_OL_ROTOR, HX_OL_VIRTUAL, HX_OL_WRENCH};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
    if (strcmp(name, hx_openloop_kind_name(kinds[i])) == 0) {
      *kind = kinds[i];
      return 0;
    }
  return -1;
}

/* take this service's own options --table FILE and --kind KIND out of argv; 0, or -1 */
static int take_options(int *argc, char **argv, const char **table, hx_ol_kind *kind)
{
  int j = 1;
  *table = NULL;
  *kind = HX_OL_ROTOR;
  for (int i = 1; i < *argc; i++) {
    int is_table = strcmp(argv[i], "--table") == 0, is_kind = strcmp(argv[i], "--kind") == 0;
    if (!is_table && !is_kind) {
      argv[j++] = argv[i];
    } else if (i + 1 >= *argc) {
      fprintf(stderr, "%s: %s needs a value\n", argv[0], argv[i]);
      return -1;
    } else if (is_table) {
      *table = argv[++i];
    } else if (parse_kind(argv[++i], kind) < 0) {
      fprintf(stderr, "%s: --kind: '%s' is not rotor, virtual or wrench\n", argv[0], argv[i]);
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
  hx_ol_kind kind;
  int r = take_options(&argc, argv, &table, &kind);
  if (r == 0)
    r = svc_args_parse(&a, argc, argv, 0,
                       "Open-loop inputs: the hover trim, plus --table FILE of deviations from it\n"
                       "(rows \"t v_1 .. v_n\", held between rows). --kind rotor (default: n rotor\n"
                       "speeds, rad/s), virtual (u_T u_p u_r u_y, rad/s, mixed as the paper's) or\n"
                       "wrench (thrust N, moment about O N m in B, allocated).");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  c = calloc(1, sizeof(*c));
  svc_ctl_init(&c->shell, &a, openloop_law, c);
  if (svc_peer_params(&c->shell.peer) < 0) {
    r = svc_peer_exit_setup(&c->shell.peer);
  } else if (ctl_setup(c, kind, table) < 0) {
    r = svc_peer_exit_setup(&c->shell.peer);
  } else {
    c->hold = hx_scenario_hold(&c->shell.peer.sc);
    r = svc_ctl_run(&c->shell);
  }
  svc_peer_fini(&c->shell.peer);
  free(c);
  return r;
}
