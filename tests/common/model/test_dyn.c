/* test_dyn: the equations of motion of docs/model.md §4.
 *
 * Signs of the virtual inputs through the dynamics, free fall, hover trim
 * (with an arm-offset CG), motor lag, drag and wind, the coupling modes and
 * holds, and the physics of full coupling: a free-floating vehicle whose arm
 * moves keeps its composite CG uniform and its angular momentum about that
 * point constant, and its airframe obeys Newton-Euler with the arm's own
 * reaction wrench (hx_arm_wrench, an independent derivation).
 */
#include <math.h>
#include <string.h>

#include "hx_check.h"
#include "hx_testcfg.h"
#include "hx_arm.h"
#include "hx_dyn.h"
#include "hx_integ.h"
#include "hx_math.h"

#define G 9.806

/* the Table 7 plant: drag on, full coupling, zero-order hold */
static void plant(hx_plant_cfg *pc)
{
  *pc = (hx_plant_cfg){0};
  hx_test_hexa_rotors(&pc->rotor, 3000);
  pc->gravity = G;
  pc->k_t = 4.8e-3;
  pc->k_r = 6.4e-5;
  pc->coupling = HX_COUPLING_FULL;
  pc->arm_hold = HX_HOLD_ZOH;
}

/* rigid mass properties: mass m, inertia J about the CG, CG at c, no rates */
static void rigid(hx_massprops *mp, double m, const double J[9], const double c[3])
{
  memset(mp, 0, sizeof(*mp));
  mp->mass = m;
  hx_m3_copy(mp->J_c, J);
  hx_v3_copy(mp->c, c);
  double s[9];
  hx_m3_steiner(s, c);
  hx_m3_addscl(mp->J_o, J, s, m);
}

/* the Table 7 vehicle (4 kg, J = diag(3.8e-4, 3.8e-4, 7.1e-4)), CG at c */
static void table7(hx_massprops *mp, const double c[3])
{
  const double J[9] = {3.8e-4, 0, 0, 0, 3.8e-4, 0, 0, 0, 7.1e-4};
  rigid(mp, 4.0, J, c);
}

/* a plant input with speeds omega (n) and mass properties mp at t0 */
static void input(hx_plant_input *in, double t0, const double *omega, int n, const hx_massprops *mp)
{
  memset(in, 0, sizeof(*in));
  in->t0 = t0;
  for (int i = 0; i < n; i++)
    in->omega_cmd[i] = omega ? omega[i] : 0.0;
  in->mp = *mp;
}

/* a CVODE integrator at tolerance tol (or rk2/rk4 with `sub` substeps) */
static hx_integ *integ(const hx_plant_cfg *pc, hx_integ_kind kind, double tol, int sub)
{
  hx_integ_cfg ic = {.kind = kind, .rtol = tol, .atol = tol, .max_steps = 100000, .substeps = sub};
  char err[256];
  hx_integ *ig = hx_integ_create(&ic, pc, hx_dyn_nx(pc), err, sizeof(err));
  if (!ig)
    fprintf(stderr, "hx_integ_create: %s\n", err);
  return ig;
}

/* advance x by n macro steps of dt under one held input (t0 of the hold moved along) */
static int run(hx_integ *ig, hx_plant_input *in, double t, double dt, int n, double *x)
{
  for (int k = 0; k < n; k++) {
    in->t0 = t + k * dt;
    if (hx_integ_step(ig, in, t + k * dt, dt, x) != 0)
      return -1;
  }
  return 0;
}

//---------------------------------- signs ---------------------------------------------------------

/* one virtual input on top of the hover trim: the angular acceleration at once, then the
 * attitude and the drift after 0.3 s */
static void sign_case(int axis, double du, double wd_out[3], double euler[3], double v_o[3])
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  hx_dyn_out out;
  double c0[3] = {0, 0, 0}, u[4], w[6], x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++)
    wd_out[i] = euler[i] = v_o[i] = NAN;
  plant(&pc);
  table7(&mp, c0);
  if (hx_dyn_trim(&pc, &mp, u, w) != 0) {
    CHECK(0);
    return;
  }
  u[axis] += du;
  hx_mix(&pc.rotor, u, w);
  input(&in, 0, w, 6, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  hx_dyn_output(&pc, &in, 0, x, &out);
  hx_v3_copy(wd_out, out.wd);

  hx_integ *ig = integ(&pc, HX_INTEG_CVODE, 1e-10, 1);
  CHECK(run(ig, &in, 0, 1e-3, 300, x) == 0);
  hx_dyn_output(&pc, &in, 0.3, x, &out);
  hx_v3_copy(euler, out.euler);
  hx_v3_copy(v_o, out.v_o);
  hx_integ_destroy(ig);
}

/* docs/model.md §2 through the dynamics: u_p > 0 pitches nose up (and the tilted thrust pulls
 * the vehicle aft), u_r > 0 rolls left (drifts left), u_y > 0 yaws right; no cross-talk */
static void test_signs(void)
{
  double wd[3], e[3], v[3];

  sign_case(1, 0.01, wd, e, v);
  printf("u_p +0.01: wd = (%.3g, %.3g, %.3g) rad/s^2, euler = (%.3g, %.3g, %.3g) rad\n",
         wd[0], wd[1], wd[2], e[0], e[1], e[2]);
  CHECK(wd[1] > 0.5);
  CHECK(fabs(wd[0]) < 1e-9 * wd[1] && fabs(wd[2]) < 1e-9 * wd[1]);
  CHECK(e[1] > 0.02);
  CHECK(fabs(e[0]) < 1e-6 * e[1] && fabs(e[2]) < 1e-6 * e[1]);
  CHECK(v[0] < 0);

  sign_case(2, 0.01, wd, e, v);
  printf("u_r +0.01: wd = (%.3g, %.3g, %.3g) rad/s^2, euler = (%.3g, %.3g, %.3g) rad\n",
         wd[0], wd[1], wd[2], e[0], e[1], e[2]);
  CHECK(wd[0] < -0.5);
  CHECK(fabs(wd[1]) < 1e-9 * fabs(wd[0]) && fabs(wd[2]) < 1e-9 * fabs(wd[0]));
  CHECK(e[0] < -0.02);
  CHECK(fabs(e[1]) < 1e-6 * fabs(e[0]) && fabs(e[2]) < 1e-6 * fabs(e[0]));
  CHECK(v[1] < 0);

  sign_case(3, 0.5, wd, e, v);
  printf("u_y +0.5:  wd = (%.3g, %.3g, %.3g) rad/s^2, euler = (%.3g, %.3g, %.3g) rad\n",
         wd[0], wd[1], wd[2], e[0], e[1], e[2]);
  CHECK(wd[2] > 0.1);
  CHECK(fabs(wd[0]) < 1e-9 * wd[2] && fabs(wd[1]) < 1e-9 * wd[2]);
  CHECK(e[2] > 0.005);
  CHECK(fabs(e[0]) < 1e-6 * e[2] && fabs(e[1]) < 1e-6 * e[2]);
}

//---------------------------------- free fall and hover -------------------------------------------

/* no thrust, no drag: z = z0 + g t^2 / 2 exactly (RK methods integrate a quadratic exactly);
 * once with the speeds zero, once with speeds on but C_T = 0 */
static void test_free_fall(void)
{
  const hx_integ_kind kinds[3] = {HX_INTEG_CVODE, HX_INTEG_RK2, HX_INTEG_RK4};
  for (int zero_ct = 0; zero_ct < 2; zero_ct++) {
    for (int k = 0; k < 3; k++) {
      hx_plant_cfg pc;
      hx_massprops mp;
      hx_plant_input in;
      hx_dyn_out out;
      double c0[3] = {0.02, -0.01, 0.1}, x[HX_NX_MAX], p0[3] = {1, 2, -100};
      double e0[3] = {0.2, -0.1, 0.5}, w[6] = {500, 500, 500, 500, 500, 500};
      plant(&pc);
      pc.k_t = pc.k_r = 0;
      if (zero_ct)
        pc.rotor.c_t = 0;
      table7(&mp, c0);
      input(&in, 0, zero_ct ? w : NULL, 6, &mp);
      hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
      hx_integ *ig = integ(&pc, kinds[k], 1e-12, 1);
      CHECK(run(ig, &in, 0, 1e-3, 3000, x) == 0);
      hx_dyn_output(&pc, &in, 3.0, x, &out);
      double z = -100 + 0.5 * G * 9.0;
      printf("free fall %s%s: z err %.2e m\n", hx_integ_name(kinds[k]), zero_ct ? " (C_T = 0)" : "",
             out.p_o[2] - z);
      /* CVODE restarts at order 1 every macro step, so its local errors (a few rtol |y| each)
       * add up over the 3000 steps: 1.1e-8 of the fall at rtol 1e-12; RK2/RK4 are exact for a
       * quadratic, up to round-off */
      CHECK_NEAR(out.p_o[2], z, kinds[k] == HX_INTEG_CVODE ? 2e-8 * 0.5 * G * 9.0 : 1e-9);
      CHECK_NEAR(out.p_o[0], 1, 1e-9);
      CHECK_NEAR(out.p_o[1], 2, 1e-9);
      CHECK_NEAR(out.v_o[2], G * 3.0, kinds[k] == HX_INTEG_CVODE ? 2e-8 * G * 3.0 : 1e-10);
      /* free fall: the specific force is zero */
      for (int i = 0; i < 3; i++)
        CHECK_NEAR(out.spec_force_o[i], 0, 1e-9);
      hx_integ_destroy(ig);
    }
  }
}

/* the trim of a centred vehicle is pure u_T; an offset CG needs u_p and u_r of the right signs */
static void test_trim(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  double u[4], w[6], f[3], m[3];
  plant(&pc);
  double kt = hx_rotor_kt(&pc.rotor);

  double c0[3] = {0, 0, 0};
  table7(&mp, c0);
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == 0);
  CHECK_REL(u[0], sqrt(4.0 * G / (6 * kt)), 1e-13, 0);
  for (int j = 1; j < 4; j++)
    CHECK_NEAR(u[j], 0, 1e-9);

  /* CG forward and left of O (c_y < 0): the front and the left rotors must push harder */
  double c1[3] = {0.04, -0.03, 0.2};
  table7(&mp, c1);
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == 0);
  printf("trim with c = (0.04, -0.03, 0.2) m: u = (%.6f, %.6f, %.6f, %.6f) rad/s\n", u[0], u[1], u[2],
         u[3]);
  CHECK(u[1] > 1.0);
  CHECK(u[2] < -1.0);
  hx_rotor_wrench(&pc.rotor, w, mp.c, f, m);
  CHECK_REL(-f[2], 4.0 * G, 1e-14, 0);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(m[k], 0, 1e-13);

  /* out of the rotor limits: no trim */
  pc.rotor.omega_max = 400;
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == -1);
  plant(&pc);
  pc.rotor.omega_min = 470;
  CHECK(hx_dyn_trim(&pc, &mp, u, w) == -1);
}

/* 10 s of hover from the trim with integrator `kind`, motor lag on or off; returns the largest
 * |p_O - p_O0| (m) and checks attitude, altitude and the quaternion norm */
static double hover_hold(const hx_massprops *mp, hx_integ_kind kind, int lag)
{
  hx_plant_cfg pc;
  hx_plant_input in;
  hx_dyn_out out;
  double u[4], w[6], x[HX_NX_MAX], p0[3] = {3, -4, -10}, e0[3] = {0, 0, 0.7}, dp = 0;
  plant(&pc);
  if (lag)
    pc.rotor.tau_m = 0.03;
  if (hx_dyn_trim(&pc, mp, u, w) != 0) {
    CHECK(0);
    return INFINITY;
  }
  input(&in, 0, w, 6, mp);
  hx_dyn_init_state(&pc, mp, p0, e0, w, x);
  hx_integ *ig = integ(&pc, kind, 1e-10, 1);
  for (int k = 0; k < 10000; k++) {
    in.t0 = k * 1e-3;
    if (hx_integ_step(ig, &in, k * 1e-3, 1e-3, x) != 0) {
      CHECK(0);
      hx_integ_destroy(ig);
      return INFINITY;
    }
    hx_dyn_output(&pc, &in, (k + 1) * 1e-3, x, &out);
    for (int i = 0; i < 3; i++)
      dp = fmax(dp, fabs(out.p_o[i] - p0[i]));
  }
  double qn = sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
  CHECK_NEAR(qn, 1, 1e-14);
  CHECK(hx_integ_get_stats(ig)->max_qnorm_err < 1e-12);
  CHECK_NEAR(out.euler[0], 0, 1e-9);
  CHECK_NEAR(out.euler[1], 0, 1e-9);
  CHECK_NEAR(out.euler[2], 0.7, 1e-9);
  CHECK_NEAR(out.altitude, 10, 1e-9);
  hx_integ_destroy(ig);
  return dp;
}

static void arm(hx_arm_cfg *a);

/* the trim holds the vehicle still for 10 s to 1e-9 m with every integrator, motor lag on and off:
 * the 34 kg arm vehicle with its arm held off-centre (so u_p, u_r != 0). The Table 7 vehicle is
 * held to 1e-7 m only, centred or not: its trim moment is round-off (1e-15 N m, about one ulp of
 * the rotor speeds; sin(180 deg) is not 0 in floating point either), and J = 3.8e-4 kg m^2 turns
 * that into a tilt growing as t^2 and a drift growing as t^4 (g a t^4 / 24 = 1e-8 m at 10 s) */
static void test_hover_hold(void)
{
  const hx_integ_kind kinds[3] = {HX_INTEG_CVODE, HX_INTEG_RK2, HX_INTEG_RK4};
  hx_plant_cfg pc;
  hx_arm_cfg a;
  hx_massprops arm_mp, centred, offset;
  double q[3] = {0.3, -1.2, 0.5}, zero[3] = {0, 0, 0}, c1[3] = {0.04, -0.03, 0.2}, u[4], w[6];
  arm(&a);
  hx_arm_massprops(&a, q, zero, zero, &arm_mp);
  table7(&centred, zero);
  table7(&offset, c1);
  plant(&pc);
  CHECK(hx_dyn_trim(&pc, &arm_mp, u, w) == 0);
  printf("arm vehicle: c = (%.4f, %.4f, %.4f) m, trim u = (%.4f, %.4f, %.4f, %.4f) rad/s\n",
         arm_mp.c[0], arm_mp.c[1], arm_mp.c[2], u[0], u[1], u[2], u[3]);
  CHECK(fabs(u[1]) > 1 && fabs(u[2]) > 1);

  for (int lag = 0; lag < 2; lag++) {
    for (int k = 0; k < 3; k++) {
      double d_arm = hover_hold(&arm_mp, kinds[k], lag);
      double d_cen = hover_hold(&centred, kinds[k], lag);
      double d_off = hover_hold(&offset, kinds[k], lag);
      printf("hover 10 s %s%s: max|dp_O| arm %.2e, Table 7 centred %.2e, Table 7 offset %.2e m\n",
             hx_integ_name(kinds[k]), lag ? " (motor lag)" : "", d_arm, d_cen, d_off);
      CHECK(d_arm <= 1e-9);
      CHECK(d_cen <= 1e-7);
      CHECK(d_off <= 1e-7);
    }
  }
}

//---------------------------------- motor lag, drag, wind -----------------------------------------

/* first-order motor lag: W(t) = W_cmd + (W0 - W_cmd) e^(-t / tau_m) */
static void test_motor_lag(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  hx_dyn_out out;
  double c0[3] = {0, 0, 0}, x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0, 0, 0};
  double w0[6] = {400, 400, 400, 400, 400, 400}, wc[6] = {500, 450, 500, 450, 300, 350};
  plant(&pc);
  pc.rotor.tau_m = 0.05;
  CHECK(hx_dyn_nx(&pc) == HX_NX_BASE + 6);
  table7(&mp, c0);
  input(&in, 0, wc, 6, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, w0, x);
  hx_integ *ig = integ(&pc, HX_INTEG_CVODE, 1e-10, 1);
  CHECK(run(ig, &in, 0, 1e-3, 100, x) == 0);
  hx_dyn_output(&pc, &in, 0.1, x, &out);
  for (int i = 0; i < 6; i++)
    CHECK_REL(out.omega[i], wc[i] + (w0[i] - wc[i]) * exp(-2.0), 1e-8, 0);
  hx_integ_destroy(ig);
  pc.rotor.tau_m = 0;
  CHECK(hx_dyn_nx(&pc) == HX_NX_BASE);
}

/* linear drag on the air-relative velocity: v -> wind with rate k_t / M, whatever the attitude;
 * rotational drag: w_z = w0 e^(-k_r t / J_z) */
static void test_drag_wind(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double c0[3] = {0, 0, 0}, x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0.3, 0.2, 1.0};
  plant(&pc);
  pc.gravity = 0;
  pc.k_t = 0.8;
  pc.k_r = 2e-4;
  pc.wind.steady[0] = 3;
  pc.wind.steady[1] = -2;
  pc.wind.steady[2] = 0.5;
  table7(&mp, c0);
  input(&in, 0, NULL, 6, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  x[3] = 1;
  /* a spin about the body z axis, a principal axis, so no gyroscopic term */
  x[12] = 2.0;
  hx_integ *ig = integ(&pc, HX_INTEG_CVODE, 1e-12, 1);
  CHECK(run(ig, &in, 0, 1e-3, 5000, x) == 0);
  double decay = exp(-0.8 * 5.0 / 4.0);
  CHECK_NEAR(x[3], 3 + (1 - 3) * decay, 1e-8);
  CHECK_NEAR(x[4], -2 + (0 + 2) * decay, 1e-8);
  CHECK_NEAR(x[5], 0.5 + (0 - 0.5) * decay, 1e-8);
  CHECK_REL(x[12], 2.0 * exp(-2e-4 * 5.0 / 7.1e-4), 1e-8, 0);
  hx_integ_destroy(ig);
}

//---------------------------------- coupling modes and holds --------------------------------------

/* a sample with every rate set */
static void busy_sample(hx_massprops *mp)
{
  const double J[9] = {2.0, 0.1, -0.2, 0.1, 3.0, 0.05, -0.2, 0.05, 3.5};
  const double c[3] = {0.02, -0.01, 0.15};
  rigid(mp, 34.0, J, c);
  const double cd[3] = {0.1, 0.2, -0.05}, cdd[3] = {1, -2, 0.5}, h[3] = {0.5, -0.3, 0.2};
  const double hd[3] = {-1, 2, 0.7}, Jd[9] = {0.3, -0.1, 0.0, -0.1, -0.2, 0.4, 0.0, 0.4, 0.1};
  hx_v3_copy(mp->cd, cd);
  hx_v3_copy(mp->cdd, cdd);
  hx_v3_copy(mp->h_rel, h);
  hx_v3_copy(mp->h_rel_dot, hd);
  hx_m3_copy(mp->J_c_dot, Jd);
}

/* quasi-static drops J_c', h_rel, h_rel' and keeps the moving CG; none freezes the first pose */
static void test_couple(void)
{
  hx_plant_cfg pc;
  hx_massprops s, frozen, out;
  plant(&pc);
  busy_sample(&s);
  busy_sample(&frozen);
  frozen.c[0] = 0.5;
  frozen.J_c[0] = 9.0;

  pc.coupling = HX_COUPLING_FULL;
  hx_dyn_couple(&pc, &s, &frozen, &out);
  CHECK(memcmp(&out, &s, sizeof(s)) == 0);

  pc.coupling = HX_COUPLING_QUASI_STATIC;
  hx_dyn_couple(&pc, &s, &frozen, &out);
  CHECK_NEAR(out.c[0], s.c[0], 0);
  CHECK_NEAR(out.cd[1], s.cd[1], 0);
  CHECK_NEAR(out.J_c[4], s.J_c[4], 0);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(out.h_rel[i], 0, 0);
    CHECK_NEAR(out.h_rel_dot[i], 0, 0);
  }
  for (int i = 0; i < 9; i++)
    CHECK_NEAR(out.J_c_dot[i], 0, 0);

  pc.coupling = HX_COUPLING_NONE;
  hx_dyn_couple(&pc, &s, &frozen, &out);
  CHECK_NEAR(out.c[0], 0.5, 0);
  CHECK_NEAR(out.J_c[0], 9.0, 0);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(out.cd[i], 0, 0);
    CHECK_NEAR(out.cdd[i], 0, 0);
    CHECK_NEAR(out.h_rel[i], 0, 0);
    CHECK_NEAR(out.h_rel_dot[i], 0, 0);
  }
}

/* zoh holds the sample; foh moves c, J_c and h_rel along their published rates from t0 */
static void test_hold(void)
{
  hx_plant_cfg pc;
  hx_plant_input in;
  hx_massprops s, mp;
  plant(&pc);
  busy_sample(&s);
  input(&in, 2.0, NULL, 6, &s);

  pc.arm_hold = HX_HOLD_ZOH;
  hx_dyn_massprops_at(&pc, &in, 2.001, &mp);
  CHECK(memcmp(&mp, &s, sizeof(s)) == 0);

  pc.arm_hold = HX_HOLD_FOH;
  hx_dyn_massprops_at(&pc, &in, 2.002, &mp);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(mp.c[i], s.c[i] + 0.002 * s.cd[i], 1e-15);
    CHECK_NEAR(mp.h_rel[i], s.h_rel[i] + 0.002 * s.h_rel_dot[i], 1e-15);
    CHECK_NEAR(mp.h_rel_dot[i], s.h_rel_dot[i], 0);
  }
  for (int i = 0; i < 9; i++)
    CHECK_NEAR(mp.J_c[i], s.J_c[i] + 0.002 * s.J_c_dot[i], 1e-15);
  hx_dyn_massprops_at(&pc, &in, 2.0, &mp);
  CHECK(memcmp(&mp, &s, sizeof(s)) == 0);

  /* quasi-static under foh, even from a raw sample: c moves, J_c is held, h_rel stays dropped */
  pc.coupling = HX_COUPLING_QUASI_STATIC;
  hx_dyn_massprops_at(&pc, &in, 2.002, &mp);
  CHECK_NEAR(mp.c[0], s.c[0] + 0.002 * s.cd[0], 1e-15);
  CHECK_NEAR(mp.J_c[1], s.J_c[1], 0);
  CHECK_NEAR(mp.h_rel[0], 0, 0);
  CHECK_NEAR(mp.J_c_dot[1], 0, 0);

  /* none under foh: nothing moves */
  pc.coupling = HX_COUPLING_NONE;
  hx_dyn_massprops_at(&pc, &in, 2.002, &mp);
  CHECK_NEAR(mp.c[0], s.c[0], 0);
  CHECK_NEAR(mp.J_c[1], s.J_c[1], 0);
}

/* the full-coupling terms enter with the right signs: a single held ḣ_rel spins the body the
 * other way, J_c w' = -h_rel', and J_c' w acts like a moment -J_c' w */
static void test_rate_terms(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  double x[HX_NX_MAX], xd[HX_NX_MAX], p0[3] = {0, 0, 0}, e0[3] = {0, 0, 0};
  const double J[9] = {2, 0, 0, 0, 3, 0, 0, 0, 4}, c0[3] = {0, 0, 0};
  plant(&pc);
  pc.gravity = 0;
  pc.k_r = 0;
  rigid(&mp, 30, J, c0);
  mp.h_rel_dot[2] = 0.8;
  input(&in, 0, NULL, 6, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  CHECK(hx_dyn_deriv(&pc, &in, 0, x, xd) == 0);
  CHECK_NEAR(xd[12], -0.8 / 4.0, 1e-15);

  mp.h_rel_dot[2] = 0;
  mp.J_c_dot[8] = 0.5;
  input(&in, 0, NULL, 6, &mp);
  x[12] = 2.0;
  CHECK(hx_dyn_deriv(&pc, &in, 0, x, xd) == 0);
  CHECK_NEAR(xd[12], -0.5 * 2.0 / 4.0, 1e-15);

  /* h_rel adds to the gyroscopic term: w x h_rel */
  mp.J_c_dot[8] = 0;
  mp.h_rel[2] = 1.0;
  input(&in, 0, NULL, 6, &mp);
  x[10] = 0.5;
  x[12] = 0;
  CHECK(hx_dyn_deriv(&pc, &in, 0, x, xd) == 0);
  /* -(w x (J w + h)) with w = (0.5, 0, 0), J w + h = (1, 0, 1): w x that = (0, -0.5, 0) */
  CHECK_NEAR(xd[11], 0.5 / 3.0, 1e-15);

  /* a non-finite input is reported, not propagated */
  mp.h_rel[2] = NAN;
  input(&in, 0, NULL, 6, &mp);
  CHECK(hx_dyn_deriv(&pc, &in, 0, x, xd) == -1);
}

/* the initial state puts O where asked, at rest, with the CG offset carried by R c */
static void test_init_output(void)
{
  hx_plant_cfg pc;
  hx_massprops mp;
  hx_plant_input in;
  hx_dyn_out out;
  double x[HX_NX_MAX], p0[3] = {1, -2, -7}, e0[3] = {0.1, -0.2, 2.5};
  plant(&pc);
  busy_sample(&mp);
  input(&in, 0, NULL, 6, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  hx_dyn_output(&pc, &in, 0, x, &out);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(out.p_o[i], p0[i], 1e-14);
    CHECK_NEAR(out.v_o[i], 0, 1e-14);
    CHECK_NEAR(out.euler[i], e0[i], 1e-14);
  }
  CHECK_NEAR(out.altitude, 7, 1e-14);
  /* v_c = R c' while O is at rest */
  double R[9], vc[3];
  hx_m3_from_euler(R, e0[0], e0[1], e0[2]);
  hx_m3_mulv(vc, R, mp.cd);
  for (int i = 0; i < 3; i++)
    CHECK_NEAR(x[3 + i], vc[i], 1e-15);
}

//---------------------------------- full coupling: a free-floating vehicle ------------------------

/* a 3-joint arm with the paper's Table 1 masses on a 25 kg airframe (dimensions chosen here) */
static void arm(hx_arm_cfg *a)
{
  /* principal axes of a link whose cylinder (local z) lies along the frame's x */
  static const double along_x[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};
  static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memset(a, 0, sizeof(*a));
  a->airframe_mass = 25.0;
  const double Ja[9] = {1.2, 0.02, -0.03, 0.02, 1.4, 0.01, -0.03, 0.01, 2.3};
  hx_m3_copy(a->airframe_inertia, Ja);
  a->n_joints = 3;
  a->joint[0] = (hx_joint_cfg){"yaw", {0.05, 0.02, 0.15}, {0, 0, 1}, -10, 10};
  a->joint[1] = (hx_joint_cfg){"shoulder", {0, 0, 0.05}, {0, 1, 0}, -10, 10};
  a->joint[2] = (hx_joint_cfg){"elbow", {0.4, 0, 0}, {0, 1, 0}, -10, 10};
  a->n_bodies = 4;
  a->body[0] = (hx_body_cfg){.name = "joint", .frame = 1, .mass = 0.253, .shape = HX_SHAPE_SPHERE,
                             .size = {0.03, 0, 0}};
  a->body[1] = (hx_body_cfg){.name = "link1", .frame = 2, .mass = 1.03, .pos = {0.2, 0, 0},
                             .shape = HX_SHAPE_CYLINDER, .size = {0.02, 0.4, 0}};
  a->body[2] = (hx_body_cfg){.name = "link2", .frame = 3, .mass = 0.78, .pos = {0.175, 0, 0},
                             .shape = HX_SHAPE_CYLINDER, .size = {0.015, 0.35, 0}};
  a->body[3] = (hx_body_cfg){.name = "load", .frame = 3, .mass = 7.0, .pos = {0.35, 0, 0},
                             .shape = HX_SHAPE_BOX, .size = {0.1, 0.08, 0.06}};
  memcpy(a->body[0].rot, eye, sizeof(eye));
  memcpy(a->body[1].rot, along_x, sizeof(along_x));
  memcpy(a->body[2].rot, along_x, sizeof(along_x));
  memcpy(a->body[3].rot, eye, sizeof(eye));
  hx_arm_derive(a);
}

/* prescribed joint motion: q_j = a_j + b_j sin(2 pi f_j t + p_j), with its rates */
static void joints(double t, double q[3], double qd[3], double qdd[3])
{
  static const double a[3] = {0.3, -1.2, 0.5}, b[3] = {0.8, 0.6, 0.9};
  static const double f[3] = {0.5, 0.7, 0.9}, p[3] = {0, 0.4, 1.0};
  for (int j = 0; j < 3; j++) {
    double w = 2 * HX_PI * f[j];
    q[j] = a[j] + b[j] * sin(w * t + p[j]);
    qd[j] = b[j] * w * cos(w * t + p[j]);
    qdd[j] = -b[j] * w * w * sin(w * t + p[j]);
  }
}

/* the raw mass-property sample at t (the arm's true motion) and its coupled version */
static void sample(const hx_plant_cfg *pc, const hx_arm_cfg *a, const hx_massprops *frozen, double t,
                   hx_massprops *raw, hx_massprops *mp)
{
  double q[3], qd[3], qdd[3];
  joints(t, q, qd, qdd);
  hx_arm_massprops(a, q, qd, qdd, raw);
  hx_dyn_couple(pc, raw, frozen, mp);
}

/* world angular momentum about the composite CG, R (J_c w + h_rel), with mass properties mp */
static void momentum(const double *x, const hx_massprops *mp, double H[3])
{
  double R[9], h[3];
  hx_q_to_m3(R, x + 6);
  hx_m3_mulv(h, mp->J_c, x + 10);
  hx_v3_add(h, h, mp->h_rel);
  hx_m3_mulv(H, R, h);
}

/* |a - b| of 3-vectors */
static double dist(const double a[3], const double b[3])
{
  double d[3];
  hx_v3_sub(d, a, b);
  return hx_v3_norm(d);
}

typedef struct {
  double pc_err;      /* m, largest |p_c - (p_c0 + v_c0 t)| */
  double H_drift;     /* kg m^2/s, largest |H(t) - H(0)|, true momentum (raw samples) */
  double Hm_drift;    /* kg m^2/s, the same with the mass properties the mode uses */
  double H_step;      /* kg m^2/s, largest change of the mode's H inside a step (hold's mass properties) */
  double h_max;       /* kg m^2/s, largest true |h_rel| */
  double Hm0;         /* kg m^2/s, |H| at the start with the mode's mass properties */
  double w_max;       /* rad/s, largest |w| */
  double turn;        /* rad, largest attitude change from the start */
  double po_move;     /* m, largest |p_O - p_O0 - v_O0 t| */
  double c_body;      /* m, largest |R^T (p_c - p_O) - c_mode(t)|: where the CG sits in B */
} float_result;

/* a free-floating vehicle (gravity 0, rotors off, no drag) whose arm moves for T s in steps of dt */
static void free_float(hx_coupling coupling, hx_hold hold, double dt, double T, float_result *res)
{
  hx_plant_cfg pc;
  hx_arm_cfg a;
  hx_massprops frozen, raw, mp, mp_end;
  hx_plant_input in;
  hx_dyn_out out;
  double x[HX_NX_MAX], p0[3] = {0, 0, 0}, e0[3] = {0, 0, 0}, H0[3], Hm0[3], H[3];
  double pc0[3], vc0[3], po0[3], vo0[3], q[3], qd[3], qdd[3];
  plant(&pc);
  pc.gravity = 0;
  pc.k_t = pc.k_r = 0;
  pc.coupling = coupling;
  pc.arm_hold = hold;
  arm(&a);
  memset(res, 0, sizeof(*res));
  joints(0, q, qd, qdd);
  hx_arm_massprops(&a, q, qd, qdd, &frozen);
  sample(&pc, &a, &frozen, 0, &raw, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  /* give the whole vehicle a drift and a slow tumble, so the momentum is not trivially zero */
  x[3] = 0.3;
  x[4] = -0.2;
  x[10] = 0.2;
  x[11] = -0.1;
  x[12] = 0.3;
  input(&in, 0, NULL, 6, &mp);
  hx_dyn_output(&pc, &in, 0, x, &out);
  hx_v3_copy(po0, out.p_o);
  hx_v3_copy(vo0, out.v_o);
  momentum(x, &raw, H0);
  momentum(x, &mp, Hm0);
  res->Hm0 = hx_v3_norm(Hm0);
  hx_v3_copy(pc0, x);
  hx_v3_copy(vc0, x + 3);
  double qstart[4] = {x[6], x[7], x[8], x[9]};

  hx_integ *ig = integ(&pc, HX_INTEG_CVODE, 1e-12, 1);
  int n = (int)lround(T / dt);
  for (int k = 0; k < n; k++) {
    double t = k * dt, Hs[3];
    sample(&pc, &a, &frozen, t, &raw, &mp);
    input(&in, t, NULL, 6, &mp);
    momentum(x, &mp, Hs);
    if (hx_integ_step(ig, &in, t, dt, x) != 0) {
      CHECK(0);
      break;
    }
    /* inside the step, with the hold's own mass properties at its end */
    hx_dyn_massprops_at(&pc, &in, t + dt, &mp_end);
    momentum(x, &mp_end, H);
    res->H_step = fmax(res->H_step, dist(H, Hs));
    /* over the run, with the samples at the end */
    sample(&pc, &a, &frozen, t + dt, &raw, &mp);
    momentum(x, &raw, H);
    res->H_drift = fmax(res->H_drift, dist(H, H0));
    momentum(x, &mp, H);
    res->Hm_drift = fmax(res->Hm_drift, dist(H, Hm0));
    res->h_max = fmax(res->h_max, hx_v3_norm(raw.h_rel));
    res->w_max = fmax(res->w_max, hx_v3_norm(x + 10));
    for (int i = 0; i < 3; i++)
      res->pc_err = fmax(res->pc_err, fabs(x[i] - pc0[i] - vc0[i] * (t + dt)));
    double dot = fabs(qstart[0] * x[6] + qstart[1] * x[7] + qstart[2] * x[8] + qstart[3] * x[9]);
    res->turn = fmax(res->turn, 2 * acos(fmin(1.0, dot)));
    in.t0 = t + dt;
    in.mp = mp;
    hx_dyn_output(&pc, &in, t + dt, x, &out);
    for (int i = 0; i < 3; i++)
      res->po_move = fmax(res->po_move, fabs(out.p_o[i] - po0[i] - vo0[i] * (t + dt)));
    double R[9], d[3], cb[3];
    hx_q_to_m3(R, x + 6);
    hx_v3_sub(d, x, out.p_o);
    hx_m3_mulTv(cb, R, d);
    res->c_body = fmax(res->c_body, dist(cb, mp.c));
  }
  hx_integ_destroy(ig);
}

/* full coupling is physically right: the composite CG moves uniformly and R (J_c w + h_rel) stays
 * constant. Under foh it is conserved exactly inside each step (the extrapolated J_c and h_rel
 * have exactly the rates the equations use), so only CVODE's tolerance shows there; over a run
 * either hold is first order in dt (the boundary mismatch is O(dt^2) a step), so the drift halves
 * with the step: |dH| / max|h_rel| is 5e-3 (zoh) and 8e-3 (foh) over 4 s at dt = 1 ms here. */
static void test_free_float_full(void)
{
  float_result zoh1, zoh2, foh1, foh2;
  free_float(HX_COUPLING_FULL, HX_HOLD_ZOH, 1e-3, 4.0, &zoh1);
  free_float(HX_COUPLING_FULL, HX_HOLD_ZOH, 0.5e-3, 4.0, &zoh2);
  free_float(HX_COUPLING_FULL, HX_HOLD_FOH, 1e-3, 4.0, &foh1);
  free_float(HX_COUPLING_FULL, HX_HOLD_FOH, 0.5e-3, 4.0, &foh2);
  printf("free float full: max|h_rel| %.3g kg m^2/s, max|w| %.3g rad/s, turn %.3g rad, "
         "p_O off uniform %.3g m\n", foh1.h_max, foh1.w_max, foh1.turn, foh1.po_move);
  printf("  p_c off uniform: zoh %.2e, foh %.2e m\n", zoh1.pc_err, foh1.pc_err);
  printf("  |dH| inside a step: zoh %.2e, foh %.2e kg m^2/s\n", zoh1.H_step, foh1.H_step);
  printf("  |dH| over 4 s / max|h_rel|: zoh %.2e (dt 1 ms) %.2e (0.5 ms); foh %.2e, %.2e\n",
         zoh1.H_drift / zoh1.h_max, zoh2.H_drift / zoh2.h_max, foh1.H_drift / foh1.h_max,
         foh2.H_drift / foh2.h_max);

  /* the test is not trivial: the arm carries real momentum and the airframe turns and shifts */
  CHECK(foh1.h_max > 1.0);
  CHECK(foh1.turn > 0.5);
  CHECK(foh1.po_move > 0.05);

  CHECK(zoh1.pc_err < 1e-9);
  CHECK(foh1.pc_err < 1e-9);
  CHECK(foh1.c_body < 1e-12);
  /* foh: exact inside a step up to the integrator's tolerance */
  CHECK(foh1.H_step < 1e-8 * foh1.h_max);
  /* over the run: first order in dt (ratio 2 on halving) and 1e-2 of |h_rel| at 1 ms */
  CHECK(foh1.H_drift < 1e-2 * foh1.h_max);
  CHECK(zoh1.H_drift < 1e-2 * zoh1.h_max);
  CHECK(foh1.H_drift / foh2.H_drift > 1.8 && foh1.H_drift / foh2.H_drift < 2.2);
  CHECK(zoh1.H_drift / zoh2.H_drift > 1.8 && zoh1.H_drift / zoh2.H_drift < 2.2);
}

/* quasi-static drops the arm's momentum, so the true momentum is not conserved (the airframe
 * does not react to the swing), while the CG still moves in B; none freezes the arm: a rigid
 * body whose CG stays put in B and whose own momentum is conserved */
static void test_free_float_modes(void)
{
  float_result qs, none, full;
  free_float(HX_COUPLING_FULL, HX_HOLD_FOH, 1e-3, 4.0, &full);
  free_float(HX_COUPLING_QUASI_STATIC, HX_HOLD_FOH, 1e-3, 4.0, &qs);
  free_float(HX_COUPLING_NONE, HX_HOLD_FOH, 1e-3, 4.0, &none);
  printf("free float quasi-static: true |dH| over 4 s %.3g kg m^2/s (full %.3g), turn %.3g rad "
         "(full %.3g)\n", qs.H_drift, full.H_drift, qs.turn, full.turn);
  printf("free float none: own |dH| / |H| %.2e, CG moved in B %.2e m\n", none.Hm_drift / none.Hm0,
         none.c_body);
  CHECK(qs.pc_err < 1e-9);
  CHECK(qs.H_drift > 5 * full.H_drift);
  CHECK(qs.H_drift > 0.05 * qs.h_max);
  CHECK(fabs(qs.turn - full.turn) > 0.1);
  CHECK(qs.c_body < 1e-12);
  CHECK(none.pc_err < 1e-9);
  CHECK(none.Hm_drift < 1e-7 * none.Hm0);
  CHECK(none.c_body < 1e-12);
}

/* quasi-static from rest: no reaction at all, the attitude never changes */
static void test_quasi_static_still(void)
{
  hx_plant_cfg pc;
  hx_arm_cfg a;
  hx_massprops frozen, raw, mp;
  hx_plant_input in;
  double x[HX_NX_MAX], p0[3] = {0, 0, 0}, e0[3] = {0, 0, 0}, q[3], qd[3], qdd[3];
  plant(&pc);
  pc.gravity = 0;
  pc.coupling = HX_COUPLING_QUASI_STATIC;
  arm(&a);
  joints(0, q, qd, qdd);
  hx_arm_massprops(&a, q, qd, qdd, &frozen);
  sample(&pc, &a, &frozen, 0, &raw, &mp);
  hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
  hx_integ *ig = integ(&pc, HX_INTEG_RK4, 0, 1);
  for (int k = 0; k < 1000; k++) {
    sample(&pc, &a, &frozen, k * 1e-3, &raw, &mp);
    input(&in, k * 1e-3, NULL, 6, &mp);
    CHECK(hx_integ_step(ig, &in, k * 1e-3, 1e-3, x) == 0);
  }
  CHECK_NEAR(hx_v3_norm(x + 10), 0, 0);
  CHECK_NEAR(x[6], 1, 0);
  hx_integ_destroy(ig);
}

/* the airframe alone obeys Newton-Euler under the reaction wrench of the arm (hx_arm_wrench):
 *   m_a f_O = F_rotors + F_arm,   J_a w' + w x J_a w = M_rotors,O + M_arm,O
 * with f_O the specific force at O and w' from these equations: an independent check of every
 * full-coupling term (J_c', h_rel, h_rel', the moving lever arms, c'' in a_O) */
static void test_airframe_newton_euler(void)
{
  hx_plant_cfg pc;
  hx_arm_cfg a;
  hx_massprops mp;
  hx_plant_input in;
  hx_dyn_out out;
  hx_arm_kin kin;
  double x[HX_NX_MAX], p0[3] = {0, 0, -10}, e0[3] = {0.2, -0.3, 1.1};
  double w[6] = {1200, 1300, 1250, 1400, 1350, 1280};
  double worst_f = 0, worst_m = 0;
  plant(&pc);
  pc.k_t = pc.k_r = 0;
  arm(&a);
  for (int k = 0; k < 8; k++) {
    double t = 0.37 * k, q[3], qd[3], qdd[3];
    joints(t, q, qd, qdd);
    hx_arm_kinematics(&a, q, qd, qdd, &kin);
    hx_arm_massprops_kin(&a, &kin, &mp);
    input(&in, t, w, 6, &mp);
    hx_dyn_init_state(&pc, &mp, p0, e0, NULL, x);
    x[3] += 1.0;
    x[10] = 0.4 - 0.1 * k;
    x[11] = -0.3 + 0.05 * k;
    x[12] = 0.7;
    hx_dyn_output(&pc, &in, t, x, &out);

    double fa[3], ma[3], fr[3], mr[3], o[3] = {0, 0, 0}, lhs[3], jw[3], gyro[3];
    hx_arm_wrench(&a, &kin, out.spec_force_o, x + 10, out.wd, fa, ma);
    hx_rotor_wrench(&pc.rotor, w, o, fr, mr);
    for (int i = 0; i < 3; i++) {
      double rf = a.airframe_mass * out.spec_force_o[i] - fr[i] - fa[i];
      worst_f = fmax(worst_f, fabs(rf) / (-fr[2]));
    }
    hx_m3_mulv(lhs, a.airframe_inertia, out.wd);
    hx_m3_mulv(jw, a.airframe_inertia, x + 10);
    hx_v3_cross(gyro, x + 10, jw);
    hx_v3_add(lhs, lhs, gyro);
    double scale = hx_v3_norm(mr) + hx_v3_norm(ma);
    for (int i = 0; i < 3; i++)
      worst_m = fmax(worst_m, fabs(lhs[i] - mr[i] - ma[i]) / scale);
  }
  printf("airframe Newton-Euler with hx_arm_wrench: force residual %.2e, moment residual %.2e (relative)\n",
         worst_f, worst_m);
  CHECK(worst_f < 1e-12);
  CHECK(worst_m < 1e-12);
}

/* the arm's impulse where its rates jump: the angular momentum about the composite CG,
 * J_c w + h_rel, is the same after as before, and the rest of the state untouched */
static void test_arm_jump(void)
{
  hx_arm_cfg a;
  hx_massprops before, after;
  double q[3], qd[3], qdd[3], x[HX_NX_MAX] = {0}, x0[HX_NX_MAX], H0[3], H1[3];
  arm(&a);
  joints(0.3, q, qd, qdd);
  hx_arm_massprops(&a, q, NULL, NULL, &before);
  hx_arm_massprops(&a, q, qd, qdd, &after);
  x[6] = 1;
  x[10] = 0.2, x[11] = -0.4, x[12] = 0.1;
  memcpy(x0, x, sizeof(x));
  CHECK(hx_dyn_arm_jump(&before, &after, x) == 0);
  hx_m3_mulv(H0, before.J_c, x0 + 10);
  hx_v3_add(H0, H0, before.h_rel);
  hx_m3_mulv(H1, after.J_c, x + 10);
  hx_v3_add(H1, H1, after.h_rel);
  CHECK(dist(H0, H1) < 1e-12 * (1 + hx_v3_norm(H0)));
  CHECK(hx_v3_norm(after.h_rel) > 0.1);
  CHECK(dist(x0 + 10, x + 10) > 1e-3);
  CHECK(memcmp(x0, x, 10 * sizeof(double)) == 0);
}

int main(void)
{
  test_arm_jump();
  test_signs();
  test_free_fall();
  test_trim();
  test_hover_hold();
  test_motor_lag();
  test_drag_wind();
  test_couple();
  test_hold();
  test_rate_terms();
  test_init_output();
  test_free_float_full();
  test_free_float_modes();
  test_quasi_static_still();
  test_airframe_newton_euler();
  return hx_check_done();
}
