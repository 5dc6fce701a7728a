/* test_indi: incremental nonlinear dynamic inversion (common/laws/hx_indi).
 *
 * Runs with the project root as working directory (tests/meson.build).
 *
 * - at rest at the reference with the hover trim's speeds, the increments are zero: the
 *   command is the measured speeds (bumpless);
 * - a torque the model does not know (no prediction) shows in the measured angular acceleration and the
 *   incremental law cancels it (the output speeds' moment is minus that torque, to the
 *   increments' linearisation); without the feedback (NDI) it does not;
 * - unusable inputs hold the last command;
 * - closed loop on scenarios/controllers-arm-disturbance.yaml in process (hx_testloop: the
 *   plant's and the arm's own step functions, hexsim compare's figures), still air: the
 *   position RMSE during the arm's motion at most half the cascade with mass properties'
 *   (the figure `hexsim compare` reports), and not so with the feed-forward or the
 *   angular-acceleration feedback switched off; in moderate Dryden turbulence it stays
 *   bounded: every step done, within 0.5 m and 20 deg of the reference.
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
static void defaults(const hx_scenario *sc, hx_indi_cfg *cfg)
{
  hx_massprops mp0;
  hx_armsim_massprops(sc, 0, &mp0);
  CHECK(hx_indi_defaults(&sc->plant.rotor, sc->plant.gravity, &mp0, hx_scenario_hold(sc) * sc->dt, cfg) == 0);
}

/* at rest at the reference, level, at the hover trim of the arm's pose at t = 0 */
static void at_trim(const hx_scenario *sc, hx_law_meas *m, hx_law_ref *r, hx_massprops *mp)
{
  double u[4];
  char err[256];
  memset(m, 0, sizeof(*m));
  memset(r, 0, sizeof(*r));
  hx_armsim_massprops(sc, 0, mp);
  CHECK(hx_ctl_trim(sc, u, m->omega, err, sizeof(err)) == 0);
  m->q[0] = 1;
  m->pos[2] = r->pos[2] = -10;
}

static void test_increments(void)
{
  static hx_scenario sc;
  if (load(NULL, &sc) != 0) {
    CHECK(0);
    return;
  }
  hx_indi_cfg cfg;
  hx_indi_state st;
  hx_indi_out out;
  hx_law_meas m;
  hx_law_ref r;
  hx_massprops mp;
  defaults(&sc, &cfg);
  at_trim(&sc, &m, &r, &mp);
  hx_indi_reset(&cfg, &st);
  hx_indi_update(&cfg, &st, &m, &r, &mp, 0.05, &out);
  double dmax = 0;
  for (int i = 0; i < out.n; i++)
    dmax = fmax(dmax, fabs(out.omega[i] - m.omega[i]));
  printf("at the trim: largest increment %.3g rad/s, status %d\n", dmax, out.status);
  CHECK(dmax < 1e-6);
  CHECK(out.status == 0);

  /* an unmodelled torque d: the measured angular acceleration J^-1 d, cancelled (no prediction,
   * so that the attitude loop asks for no angular acceleration of its own) */
  cfg.base.lead = 0;
  cfg.moment_about_cg = 1;  /* moments about c, where the trim's is zero */
  double d[3] = {6, -4, 2}, jd[3], w[4], p0[3];
  hx_v3_copy(p0, mp.c);
  CHECK(hx_m3_solve_spd(jd, mp.J_c, d) == 0);
  hx_v3_copy(m.ang_accel, jd);
  hx_indi_reset(&cfg, &st);
  hx_indi_update(&cfg, &st, &m, &r, &mp, 0.05, &out);
  double f[3], mo[3];
  hx_rotor_wrench(&sc.plant.rotor, out.omega, p0, f, mo);
  hx_rotor_wrench(&sc.plant.rotor, m.omega, p0, w, w + 1);
  printf("an unmodelled torque (6, -4, 2) N m: commanded change of moment (%.3f, %.3f, %.3f) N m\n",
         mo[0] - w[1], mo[1] - w[2], mo[2] - w[3]);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(mo[k] - w[1 + k], -d[k], 0.02 * hx_v3_norm(d));
  /* NDI: the same measurement changes nothing */
  cfg.use_accel_fb = 0;
  hx_indi_reset(&cfg, &st);
  hx_indi_update(&cfg, &st, &m, &r, &mp, 0.05, &out);
  hx_rotor_wrench(&sc.plant.rotor, out.omega, p0, f, mo);
  for (int k = 0; k < 3; k++)
    CHECK(fabs(mo[k] - w[1 + k]) < 0.05 * hx_v3_norm(d));

  /* a non-finite measurement: the last command held, the state untouched */
  cfg.use_accel_fb = 1;
  hx_indi_state before = st;
  m.ang_accel[1] = NAN;
  CHECK(hx_indi_update(&cfg, &st, &m, &r, &mp, 0.05, &out) & HX_INDI_HELD);
  CHECK(memcmp(&before, &st, sizeof(st)) == 0);
  CHECK(memcmp(out.omega, st.omega_last, sizeof(out.omega)) == 0);
}

/* the INDI law in closed loop on sc with cfg */
static tl_result run_indi(const hx_scenario *sc, const hx_indi_cfg *cfg)
{
  static tl_indi c;
  c.cfg = *cfg;
  hx_indi_reset(&c.cfg, &c.st);
  return tl_run(sc, tl_indi_law, &c, NULL);
}

static void test_closed_loop(void)
{
  static hx_scenario sc, casc, turb;
  if (load(NULL, &sc) != 0 || load("cascade.use_massprops=true", &casc) != 0 || load(TURB, &turb) != 0) {
    CHECK(0);
    return;
  }
  hx_indi_cfg cfg;
  defaults(&sc, &cfg);
  printf("%s, still air (bw_att %.2f rad/s, bw_pos %.2f rad/s, zeta %.2f, lead %.3f s):\n", SCEN,
         cfg.base.bw_att, cfg.base.bw_pos, cfg.base.zeta, cfg.base.lead);
  tl_result ref = tl_run_ctl(&casc, "cascade", NULL);
  tl_print("cascade-massprops", &ref);
  tl_result on = run_indi(&sc, &cfg);
  tl_print("indi", &on);
  hx_indi_cfg no_ff = cfg, no_fb = cfg;
  no_ff.base.use_ff = 0;
  no_fb.use_accel_fb = 0;
  tl_result off_ff = run_indi(&sc, &no_ff);
  tl_print("indi, use_ff off", &off_ff);
  tl_result off_fb = run_indi(&sc, &no_fb);
  tl_print("indi, use_accel_fb off (NDI)", &off_fb);
  printf("  ratios to cascade-massprops: indi %.3f, use_ff off %.3f, use_accel_fb off %.3f (bound 0.5)\n",
         on.m.pos_rmse / ref.m.pos_rmse, off_ff.m.pos_rmse / ref.m.pos_rmse,
         off_fb.m.pos_rmse / ref.m.pos_rmse);
  CHECK(ref.ok && on.ok && off_ff.ok && off_fb.ok);
  CHECK(on.m.pos_rmse <= 0.5 * ref.m.pos_rmse);
  CHECK(off_ff.m.pos_rmse > 0.5 * ref.m.pos_rmse);
  CHECK(off_fb.m.pos_rmse > 0.5 * ref.m.pos_rmse);

  tl_result t = run_indi(&turb, &cfg);
  printf("moderate turbulence:\n");
  tl_print("indi", &t);
  CHECK(t.ok);
  CHECK(t.max_err < 0.5);
  CHECK(t.m.att_max < hx_deg2rad(20));
}

int main(void)
{
  test_increments();
  test_closed_loop();
  return hx_check_done();
}
