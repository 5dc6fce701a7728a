/* test_geometric: geometric tracking control on SE(3) (common/laws/hx_geometric).
 *
 * Runs with the project root as working directory (tests/meson.build).
 *
 * - at rest at the reference with the arm's mass properties, the command is the hover trim
 *   (the collective holds M g, no moment about the composite CG);
 * - Lee's attitude error: a small roll of the vehicle from a level setpoint gives e_R along
 *   +x of that size, and the moment restores it;
 * - unusable inputs hold the last command;
 * - closed loop on scenarios/controllers-arm-disturbance.yaml in process (hx_testloop), still
 *   air: the position RMSE during the arm's motion at most half the cascade with mass
 *   properties', and not so with the feed-forward switched off; in moderate Dryden turbulence
 *   it stays bounded: every step done, within 0.5 m and 20 deg of the reference.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_check.h"
#include "hx_testloop.h"

#define SCEN "scenarios/controllers-arm-disturbance.yaml"
#define TURB "plant.wind={turbulence: {level: moderate}}"

/* the scenario with one setting (or none) */
static int load(const char *set, hx_scenario *sc)
{
  return tl_load(SCEN, set, sc);
}

/* the defaults for the scenario's vehicle */
static void defaults(const hx_scenario *sc, hx_geometric_cfg *cfg)
{
  hx_massprops mp0;
  hx_armsim_massprops(sc, 0, &mp0);
  CHECK(hx_geometric_defaults(&sc->plant.rotor, sc->plant.gravity, &mp0, hx_scenario_hold(sc) * sc->dt,
                              cfg) == 0);
}

static void test_hover_and_error(void)
{
  static hx_scenario sc;
  if (load(NULL, &sc) != 0) {
    CHECK(0);
    return;
  }
  hx_geometric_cfg cfg;
  hx_geometric_state st;
  hx_geometric_out out;
  hx_law_meas m;
  hx_law_ref r;
  hx_massprops mp;
  double f[3], mo[3];
  defaults(&sc, &cfg);
  hx_armsim_massprops(&sc, 0, &mp);
  memset(&m, 0, sizeof(m));
  memset(&r, 0, sizeof(r));
  m.q[0] = 1;
  m.pos[2] = r.pos[2] = -10;
  hx_geometric_reset(&cfg, &st);
  hx_geometric_update(&cfg, &st, &m, &r, &mp, 0.05, &out);
  hx_rotor_wrench(&sc.plant.rotor, out.omega, mp.c, f, mo);
  printf("at rest at the reference: thrust %.4f N (M g %.4f N), moment about c (%.2g, %.2g, %.2g) N m\n",
         -f[2], mp.mass * sc.plant.gravity, mo[0], mo[1], mo[2]);
  CHECK_REL(-f[2], mp.mass * sc.plant.gravity, 1e-9, 0);
  CHECK(hx_v3_norm(mo) < 1e-6 * mp.mass * sc.plant.gravity);
  CHECK(out.status == 0);

  /* rolled by 2 deg right from a level setpoint: e_R = (+2 deg, 0, 0), a moment rolling back */
  double a = hx_deg2rad(2);
  m.q[0] = cos(a / 2);
  m.q[1] = sin(a / 2);
  cfg.base.lead = 0;
  hx_geometric_reset(&cfg, &st);
  hx_geometric_update(&cfg, &st, &m, &r, &mp, 0.05, &out);
  printf("rolled 2 deg: e_R (%.5f, %.5f, %.5f) rad, moment x %.2f N m\n", out.e_R[0], out.e_R[1],
         out.e_R[2], out.wrench_sp[1]);
  CHECK_NEAR(out.e_R[0], sin(a), 1e-3 * a);
  CHECK(fabs(out.e_R[1]) < 1e-9 && fabs(out.e_R[2]) < 1e-9);
  CHECK(out.wrench_sp[1] < 0);

  /* a non-finite measurement: the last command held, the state untouched */
  hx_geometric_state before = st;
  m.vel[0] = INFINITY;
  CHECK(hx_geometric_update(&cfg, &st, &m, &r, &mp, 0.05, &out) & HX_GEO_HELD);
  CHECK(memcmp(&before, &st, sizeof(st)) == 0);
  CHECK(memcmp(out.omega, st.omega_last, sizeof(out.omega)) == 0);
}

/* the geometric law in closed loop on sc with cfg */
static tl_result run_geometric(const hx_scenario *sc, const hx_geometric_cfg *cfg)
{
  static tl_geometric c;
  c.cfg = *cfg;
  hx_geometric_reset(&c.cfg, &c.st);
  return tl_run(sc, tl_geometric_law, &c, NULL);
}

static void test_closed_loop(void)
{
  static hx_scenario sc, casc, turb;
  if (load(NULL, &sc) != 0 || load("cascade.use_massprops=true", &casc) != 0 || load(TURB, &turb) != 0) {
    CHECK(0);
    return;
  }
  hx_geometric_cfg cfg;
  defaults(&sc, &cfg);
  printf("%s, still air (bw_att %.2f rad/s, bw_pos %.2f rad/s, zeta %.2f, lead %.3f s):\n", SCEN,
         cfg.base.bw_att, cfg.base.bw_pos, cfg.base.zeta, cfg.base.lead);
  tl_result ref = tl_run_ctl(&casc, "cascade", NULL);
  tl_print("cascade-massprops", &ref);
  tl_result on = run_geometric(&sc, &cfg);
  tl_print("geometric", &on);
  hx_geometric_cfg no_ff = cfg;
  no_ff.base.use_ff = 0;
  tl_result off_ff = run_geometric(&sc, &no_ff);
  tl_print("geometric, use_ff off", &off_ff);
  printf("  ratios to cascade-massprops: geometric %.3f, use_ff off %.3f (bound 0.5)\n",
         on.m.pos_rmse / ref.m.pos_rmse, off_ff.m.pos_rmse / ref.m.pos_rmse);
  CHECK(ref.ok && on.ok && off_ff.ok);
  CHECK(on.m.pos_rmse <= 0.5 * ref.m.pos_rmse);
  CHECK(off_ff.m.pos_rmse > 0.5 * ref.m.pos_rmse);

  tl_result t = run_geometric(&turb, &cfg);
  printf("moderate turbulence:\n");
  tl_print("geometric", &t);
  CHECK(t.ok);
  CHECK(t.max_err < 0.5);
  CHECK(t.m.att_max < hx_deg2rad(20));
}

int main(void)
{
  test_hover_and_error();
  test_closed_loop();
  return hx_check_done();
}
