/* hx_testloop: a whole scenario in closed loop in process, for the control laws' tests.
 *
 * The plant and the arm are the participants' own step functions (hx_plantsim,
 * hx_armsim), called in the step protocol's order as hx_cosim does; the law
 * under test answers every state a command starts at. The figures are those
 * `hexsim compare` takes (hx_compare over the arm's motion window, from the
 * states of the logged steps and the commands), so a figure here is the
 * figure of a run of the same law. Header only: static functions.
 */
#ifndef HX_TESTLOOP_H
#define HX_TESTLOOP_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_cascade.h"
#include "hx_compare.h"
#include "hx_ctl.h"
#include "hx_ctl_flat.h"
#include "hx_geometric.h"
#include "hx_indi.h"
#include "hx_math.h"
#include "hx_msg.h"
#include "hx_plantsim.h"
#include "hx_scenario.h"
#include "hx_traj.h"

/* a law: the command answering state s (cmd's header filled), with the arm's mass properties
 * mp of the state's step; 0, or -1 to stop the run */
typedef int (*tl_law)(void *ctx, const hx_scenario *sc, const hx_vehicle_msg *s,
                      const hx_massprops *mp, hx_cmd_msg *cmd);

/* Figures of one run. */
typedef struct {
  hx_compare_metrics m;      /* hexsim compare's figures over the window */
  int ok;                    /* 1: every step done, the states finite */
  double max_err;            /* m, largest |p_O - p_ref| over the window */
} tl_result;

/* one logged state into the figures */
static inline void tl_state(const hx_scenario *sc, const hx_compare_cfg *cc, hx_compare_acc *acc,
                     const hx_vehicle_msg *s, tl_result *r)
{
  double pref[3], qref[4], e[3];
  hx_compare_reference(sc, s->t, pref, qref);
  hx_compare_state(cc, acc, s->t, s->pos_o, pref, s->quat, qref);
  hx_v3_sub(e, s->pos_o, pref);
  if (s->t >= cc->t0 && s->t <= cc->t1)
    r->max_err = fmax(r->max_err, hx_v3_norm(e));
  for (int i = 0; i < 13; i++)
    r->ok = r->ok && isfinite(s->pos_c[i % 3]) && isfinite(s->quat[i % 4]);
}

/* run the scenario with the law answering every state a command starts at; the figures over
 * window[0..1] (s), or over the arm's motion when window is NULL */
static inline tl_result tl_run(const hx_scenario *sc, tl_law law, void *ctx, const double *window)
{
  static hx_plantsim p;
  tl_result r;
  hx_compare_cfg cc = {.n_rotors = sc->plant.rotor.n, .omega_min = sc->plant.rotor.omega_min,
                       .omega_max = sc->plant.rotor.omega_max, .sat_tol = 1e-6};
  hx_compare_acc acc;
  hx_plantsim_out out;
  hx_massprops mp;
  hx_arm_motion motion;
  hx_vehicle_msg to_ctl;
  hx_cmd_msg cmd;
  char err[512];
  int hold = hx_scenario_hold(sc);

  memset(&r, 0, sizeof(r));
  memset(&cmd, 0, sizeof(cmd));
  r.ok = hx_compare_motion_window(sc, &cc.t0, &cc.t1) == 0;
  if (window) {
    cc.t0 = window[0];
    cc.t1 = window[1];
  }
  hx_compare_begin(&cc, &acc);
  r.ok = r.ok && hx_plantsim_init(sc, &p, err, sizeof(err)) == 0;
  hx_armsim_motion(sc, 0, &motion);
  r.ok = r.ok && hx_plantsim_start(sc, &p, &motion, &out, err, sizeof(err)) == 0;
  to_ctl = out.state;
  for (int64_t k = 0; r.ok && k < sc->steps; k++) {
    hx_armsim_massprops(sc, k, &mp);
    hx_armsim_motion(sc, k, &motion);
    if (hx_plantsim_needs_command(&p)) {
      memset(&cmd, 0, sizeof(cmd));
      cmd.step = k;
      cmd.t = to_ctl.t;
      cmd.hold_steps = hold;
      cmd.n_rotors = sc->plant.rotor.n;
      r.ok = law(ctx, sc, &to_ctl, &mp, &cmd) == 0;
      hx_compare_cmd(&cc, &acc, cmd.t, cmd.omega);
    }
    if (r.ok && hx_plantsim_step(sc, &p, &cmd, &motion, &out, err, sizeof(err)) < 0) {
      fprintf(stderr, "%s\n", err);
      r.ok = 0;
    }
    if (out.send_state)
      to_ctl = out.state;
    for (int i = 0; r.ok && i < out.n_records; i++)
      tl_state(sc, &cc, &acc, &out.record[i].state, &r);
  }
  hx_compare_finish(&cc, &acc, &r.m);
  hx_plantsim_free(&p);
  return r;
}

/* load path with one setting (NULL: none); 0, or -1 with the message on stderr */
static inline int tl_load(const char *path, const char *set, hx_scenario *sc)
{
  char err[1024];
  const char *sets[] = {set};
  int rc = hx_scenario_load(path, sets, set ? 1 : 0, sc, err, sizeof(err));
  if (rc)
    fprintf(stderr, "%s\n", err);
  return rc;
}

/* print one run's figures */
static inline void tl_print(const char *what, const tl_result *r)
{
  printf("  %-34s position RMSE %.4f m (max %.3f m), altitude RMSE %.4f m, max attitude error "
         "%.2f deg, saturation %.3f s%s\n", what, r->m.pos_rmse, r->max_err, r->m.alt_rmse,
         hx_rad2deg(r->m.att_max), r->m.sat_time, r->ok ? "" : "  (FAILED)");
}

/* a controller of the table as a tl_law (ctx: an open hx_ctl) */
static inline int tl_ctl_law(void *ctx, const hx_scenario *sc, const hx_vehicle_msg *s,
                      const hx_massprops *mp, hx_cmd_msg *cmd)
{
  char err[256];
  if (hx_ctl_step(ctx, sc, s, mp, cmd, err, sizeof(err)) == 0)
    return 0;
  fprintf(stderr, "%s\n", err);
  return -1;
}

/* run the table's controller `name` on the scenario */
static inline tl_result tl_run_ctl(const hx_scenario *sc, const char *name, const double *window)
{
  hx_ctl c;
  char err[256];
  tl_result r = {.ok = 0};
  if (hx_ctl_open(&c, name, sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    return r;
  }
  r = tl_run(sc, tl_ctl_law, &c, window);
  hx_ctl_close(&c);
  return r;
}

/* the INDI law with a config of the test's own (ctx: tl_indi) */
typedef struct {
  hx_indi_cfg cfg;
  hx_indi_state st;
} tl_indi;

static inline int tl_indi_law(void *ctx, const hx_scenario *sc, const hx_vehicle_msg *s,
                       const hx_massprops *mp, hx_cmd_msg *cmd)
{
  tl_indi *c = ctx;
  hx_law_meas m;
  hx_law_ref ref;
  hx_indi_out out;
  hx_ctl_flat_meas(s, &m);
  hx_ctl_flat_ref(sc, s->t, &ref);
  hx_indi_update(&c->cfg, &c->st, &m, &ref, mp, cmd->hold_steps * sc->dt, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  return 0;
}

/* the geometric law with a config of the test's own (ctx: tl_geometric) */
typedef struct {
  hx_geometric_cfg cfg;
  hx_geometric_state st;
} tl_geometric;

static inline int tl_geometric_law(void *ctx, const hx_scenario *sc, const hx_vehicle_msg *s,
                            const hx_massprops *mp, hx_cmd_msg *cmd)
{
  tl_geometric *c = ctx;
  hx_law_meas m;
  hx_law_ref ref;
  hx_geometric_out out;
  hx_ctl_flat_meas(s, &m);
  hx_ctl_flat_ref(sc, s->t, &ref);
  hx_geometric_update(&c->cfg, &c->st, &m, &ref, mp, cmd->hold_steps * sc->dt, &out);
  memcpy(cmd->omega, out.omega, sizeof(cmd->omega));
  return 0;
}

#endif
