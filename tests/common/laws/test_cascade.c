/* test_cascade: the allocation, the cascade controller and its configuration.
 *
 * Runs with the project root as working directory (tests/meson.build).
 *
 * - the commanded wrench, about O or about the composite CG, is reproduced by
 *   hx_rotor_wrench of the output speeds, and the angular acceleration the
 *   plant computes from them is the controller's, exactly, with the mass
 *   properties (hx_alloc alone: test_alloc.c);
 * - hover with the arm still and the CG offset: use_massprops holds level at
 *   once, the nominal controller leans until its integrators learn the offset;
 * - closed loop on scenarios/hover-arm.yaml's vehicle, in process: hx_arm for
 *   the mass properties each 1 ms step, hx_dyn + hx_integ (RK4, 1 ms) for the
 *   plant, the controller at the scenario's period; the position RMSE of O
 *   while the arm sweeps, use_massprops off and on with the same gains;
 * - anti-windup and non-finite inputs;
 * - defaults (the gains formula), `cascade:` sections and their messages.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_alloc.h"
#include "hx_arm.h"
#include "hx_cascade_scen.h"
#include "hx_check.h"
#include "hx_dyn.h"
#include "hx_integ.h"
#include "hx_math.h"
#include "hx_scenario.h"

#define ERRLEN 1024
#define SCEN_BASE "scenarios/manipulator.yaml"
#define SCEN_ARM "scenarios/hover-arm.yaml"

/* load a scenario with settings, reporting a failure */
static int load(const char *path, const char *const *sets, int nsets, hx_scenario *sc)
{
  char err[ERRLEN];
  int rc = hx_scenario_load(path, sets, nsets, sc, err, sizeof(err));
  if (rc != 0)
    fprintf(stderr, "%s\n", err);
  return rc;
}

/* a scenario and the cascade made from it; 0, or -1 after a failed check */
static int setup(const char *path, hx_scenario *sc, hx_cascade_cfg *cc)
{
  int ok = load(path, NULL, 0, sc) == 0 && hx_cascade_from_scenario(sc, cc) == 0;
  CHECK(ok);
  return ok ? 0 : -1;
}

/* rigid mass properties: mass m, inertia J about the CG at c, no rates */
static void rigid(hx_massprops *mp, double m, const double J[9], const double c[3])
{
  double s[9];
  memset(mp, 0, sizeof(*mp));
  mp->mass = m;
  hx_m3_copy(mp->J_c, J);
  hx_v3_copy(mp->c, c);
  hx_m3_steiner(s, c);
  hx_m3_addscl(mp->J_o, J, s, m);
}

//---------------------------------- helpers -----------------------------------------------------

/* the wrench hx_rotor_wrench computes from speeds omega about point p, as (T, M) */
static void rotor_wrench(const hx_rotor_cfg *rc, const double *omega, const double p[3], double w[4])
{
  double f[3], m[3];
  hx_rotor_wrench(rc, omega, p, f, m);
  w[0] = -f[2];
  w[1] = m[0];
  w[2] = m[1];
  w[3] = m[2];
}

//---------------------------------- closed loop ---------------------------------------------------

/* a measurement of the plant's state x under input in at time t */
static void measure(const hx_plant_cfg *pc, const hx_plant_input *in, double t, const double *x,
                    hx_cascade_meas *m)
{
  hx_dyn_out o;
  hx_dyn_output(pc, in, t, x, &o);
  hx_v3_copy(m->pos, o.p_o);
  hx_v3_copy(m->vel, o.v_o);
  memcpy(m->q, x + 6, sizeof(m->q));
  hx_v3_copy(m->rate, x + 10);
}

/* Figures of one closed-loop run. */
typedef struct {
  double rmse;        /* m, RMS of |p_O - p_ref| over the measured window */
  double max_err;     /* m, largest |p_O - p_ref| there */
  double max_tilt;    /* rad, largest tilt there */
  double rmse_alt;    /* m, RMS altitude error there */
  double rms_att;     /* rad, RMS attitude error from the controller's setpoint there */
  double rms_rate;    /* rad/s, RMS body-rate error from the controller's setpoint there */
  double final_err;   /* m, |p_O - p_ref| at the end */
  double final_yaw;   /* rad, yaw error at the end */
  double overshoot;   /* largest excursion past the reference along the step, fraction of the step */
  long saturated;     /* controller updates that reported saturation */
  int ok;             /* 1 if the run completed with finite states */
} loop_result;

/* How to run a closed loop. */
typedef struct {
  double t_settle;    /* s, the arm held still at its initial pose before its motion starts */
  double step[4];     /* reference step at t = 0 from the initial pose: north, east, down m, yaw rad */
  FILE *trace;        /* CSV of every controller update, or NULL */
} loop_opts;

/* The in-process loop: arm, plant and controller. */
typedef struct {
  const hx_scenario *sc;
  const hx_cascade_cfg *cc;
  hx_plant_cfg pc;
  hx_integ *ig;
  double x[HX_NX_MAX];     /* plant state */
  hx_plant_input in;       /* held plant input */
  hx_massprops frozen;     /* mass properties at the initial pose (coupling none) */
  hx_massprops sample;     /* the arm's sample of this step */
  hx_cascade_state st;
  hx_cascade_out out;
  hx_cascade_ref ref;
  double sum2, sum2_alt;   /* m^2, running sums of the squared position and altitude errors */
  double sum2_att;         /* rad^2, running sum of the squared attitude errors */
  double sum2_rate;        /* rad^2/s^2, running sum of the squared rate errors */
  long n_meas;
} loop_sim;

/* joint angles, rates and accelerations at run time t: held at q(0) for t < t_settle,
 * then the scenario's motion from its own t = 0 */
static void joints_at(const hx_scenario *sc, double t, double t_settle, double *q, double *qd,
                      double *qdd)
{
  for (int j = 0; j < sc->arm.n_joints; j++) {
    double tm = t - t_settle;
    hx_traj_eval(&sc->joint[j], tm > 0 ? tm : 0, &q[j], &qd[j], &qdd[j]);
    if (tm <= 0)
      qd[j] = qdd[j] = 0;
  }
}

/* one CSV row of a closed-loop run, for looking at a run by hand */
static void trace_row(FILE *f, double t, const hx_cascade_meas *m, const loop_sim *ls)
{
  double e[3];
  hx_q_to_euler(e, m->q);
  fprintf(f, "%.3f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%d\n",
          t, m->pos[0], m->pos[1], m->pos[2], hx_rad2deg(e[0]), hx_rad2deg(e[1]), hx_rad2deg(e[2]),
          m->rate[0], m->rate[1], m->rate[2], ls->st.rate_int[0], ls->st.rate_int[1], ls->st.rate_int[2],
          ls->out.omega[0], ls->out.omega[1], ls->out.omega[2], ls->sample.c[0], ls->sample.c[1],
          ls->out.status);
}

/* plant at the initial state and the hover trim, integrator RK4 at the base step; 0 or -1 */
static int loop_init(loop_sim *ls, const hx_scenario *sc, const hx_cascade_cfg *cc, const loop_opts *o)
{
  hx_integ_cfg ic = {.kind = HX_INTEG_RK4, .substeps = 1, .rtol = 1e-8, .atol = 1e-10, .max_steps = 1000};
  double q[HX_MAX_JOINTS], qd[HX_MAX_JOINTS], qdd[HX_MAX_JOINTS], u0[4], w0[HX_MAX_ROTORS];
  char err[ERRLEN];

  memset(ls, 0, sizeof(*ls));
  ls->sc = sc;
  ls->cc = cc;
  ls->pc = sc->plant;
  ls->ig = hx_integ_create(&ic, &ls->pc, hx_dyn_nx(&ls->pc), err, sizeof(err));
  if (!ls->ig) {
    fprintf(stderr, "hx_integ_create: %s\n", err);
    return -1;
  }
  joints_at(sc, 0, o->t_settle, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &ls->frozen);
  if (hx_dyn_trim(&ls->pc, &ls->frozen, u0, w0) != 0)
    return -1;
  hx_dyn_init_state(&ls->pc, &ls->frozen, sc->init_pos, sc->init_euler, w0, ls->x);
  memcpy(ls->in.omega_cmd, w0, sizeof(w0));
  for (int k = 0; k < 3; k++)
    ls->ref.pos[k] = sc->init_pos[k] + o->step[k];
  ls->ref.yaw = sc->init_euler[2] + o->step[3];
  hx_cascade_reset(cc, &ls->st);
  return 0;
}

/* the errors of one controller update, summed over the measured window */
static void loop_record(loop_sim *ls, const hx_cascade_meas *m, const loop_opts *o, loop_result *r)
{
  double e[3], R[9], e_yaw[3], step = hx_v3_norm(o->step);
  hx_v3_sub(e, m->pos, ls->ref.pos);
  double d = hx_v3_norm(e);
  ls->sum2 += d * d;
  ls->sum2_alt += e[2] * e[2];
  double e_w[3];
  hx_v3_sub(e_w, ls->out.rate_sp, m->rate);
  ls->sum2_att += hx_v3_dot(ls->out.att_err, ls->out.att_err);
  ls->sum2_rate += hx_v3_dot(e_w, e_w);
  ls->n_meas++;
  r->max_err = fmax(r->max_err, d);
  hx_q_to_m3(R, m->q);
  r->max_tilt = fmax(r->max_tilt, acos(fmin(1.0, R[8])));
  r->final_err = d;
  hx_q_to_euler(e_yaw, m->q);
  r->final_yaw = remainder(e_yaw[2] - ls->ref.yaw, 2 * HX_PI);
  if (step > 0)
    r->overshoot = fmax(r->overshoot, hx_v3_dot(e, o->step) / (step * step));
}

/* the controller's update at step k: measure, command, record */
static void loop_control(loop_sim *ls, long k, double t, const loop_opts *o, loop_result *r)
{
  hx_cascade_meas m;
  int period = ls->sc->ctrl_period;
  measure(&ls->pc, &ls->in, t, ls->x, &m);
  if (hx_cascade_update(ls->cc, &ls->st, &m, &ls->ref, &ls->sample, period * ls->sc->dt, &ls->out) &
      HX_CASC_SATURATED)
    r->saturated++;
  memcpy(ls->in.omega_cmd, ls->out.omega, sizeof(ls->out.omega));
  for (int i = 0; k == 0 && i < hx_dyn_nx(&ls->pc) - HX_NX_BASE; i++)
    ls->x[HX_NX_BASE + i] = ls->out.omega[i];  // the rotors start at the first command
  if (o->trace)
    trace_row(o->trace, t, &m, ls);
  if (t >= o->t_settle)
    loop_record(ls, &m, o, r);
}

/* hover at the scenario's initial position (plus the step): settle t_settle s with the arm still,
 * then measure while it moves for the scenario's duration; the arm's mass properties every base
 * step (the plant's, through the coupling mode), the controller at its period */
static loop_result closed_loop(const hx_scenario *sc, const hx_cascade_cfg *cc, const loop_opts *o)
{
  loop_result r = {0};
  loop_sim ls;
  double q[HX_MAX_JOINTS], qd[HX_MAX_JOINTS], qdd[HX_MAX_JOINTS], dt = sc->dt;
  long steps = sc->steps + lround(o->t_settle / dt);

  r.ok = loop_init(&ls, sc, cc, o) == 0;
  for (long k = 0; k < steps && r.ok; k++) {
    double t = k * dt;
    joints_at(sc, t, o->t_settle, q, qd, qdd);
    hx_arm_massprops(&sc->arm, q, qd, qdd, &ls.sample);
    hx_dyn_couple(&ls.pc, &ls.sample, &ls.frozen, &ls.in.mp);
    ls.in.t0 = t;
    if (k % sc->ctrl_period == 0)
      loop_control(&ls, k, t, o, &r);
    r.ok = hx_integ_step(ls.ig, &ls.in, t, dt, ls.x) == 0;
  }
  for (int i = 0; i < HX_NX_BASE; i++)
    r.ok = r.ok && isfinite(ls.x[i]);
  r.rmse = ls.n_meas ? sqrt(ls.sum2 / ls.n_meas) : NAN;
  r.rmse_alt = ls.n_meas ? sqrt(ls.sum2_alt / ls.n_meas) : NAN;
  r.rms_att = ls.n_meas ? sqrt(ls.sum2_att / ls.n_meas) : NAN;
  r.rms_rate = ls.n_meas ? sqrt(ls.sum2_rate / ls.n_meas) : NAN;
  if (ls.ig)
    hx_integ_destroy(ls.ig);
  return r;
}

/* print one run's figures */
static void print_run(const char *what, const loop_result *r)
{
  printf("  %-20s RMSE %.4f m (altitude %.4f m), max %.4f m; RMS errors attitude %.3f deg, rate "
         "%.3f deg/s; max tilt %.2f deg, %ld saturated updates%s\n", what, r->rmse, r->rmse_alt,
         r->max_err, hx_rad2deg(r->rms_att), hx_rad2deg(r->rms_rate), hx_rad2deg(r->max_tilt),
         r->saturated,
         r->ok ? "" : "  (FAILED)");
}

/* the arm still, its CG well off O: with the mass properties the vehicle never leans; without
 * them it leans until the integrators have learned the offset */
static void test_hover_offset_cg(void)
{
  hx_scenario sc;
  const char *sets[] = {"run.duration=6", "motion.theta1=90", "motion.theta2=-20", "motion.theta3=0"};
  if (load(SCEN_BASE, sets, 4, &sc) != 0) {
    CHECK(0);
    return;
  }
  hx_cascade_cfg cc;
  CHECK(hx_cascade_from_scenario(&sc, &cc) == 0);
  hx_massprops mp;
  double q[3] = {HX_PI / 2, hx_deg2rad(-20), 0};
  hx_arm_massprops(&sc.arm, q, NULL, NULL, &mp);
  printf("hover, arm still: composite CG (%.3f, %.3f, %.3f) m\n", mp.c[0], mp.c[1], mp.c[2]);
  CHECK(hypot(mp.c[0], mp.c[1]) > 0.2);

  /* the nominal config believes in the initial pose of manipulator.yaml, not this one */
  loop_opts still = {0};
  cc.use_massprops = 1;
  loop_result on = closed_loop(&sc, &cc, &still);
  cc.use_massprops = 0;
  loop_result off = closed_loop(&sc, &cc, &still);
  print_run("use_massprops on:", &on);
  print_run("use_massprops off:", &off);
  CHECK(on.ok && off.ok);
  CHECK(on.max_tilt < 1e-6);
  CHECK(on.max_err < 1e-4);
  CHECK(off.max_tilt > 100 * on.max_tilt);
}

/* steps of the position and heading references with the arm held (manipulator.yaml): settled,
 * with bounded overshoot, both ways, at the scenario's 20 Hz and at 250 Hz */
static void test_step(void)
{
  static const char *const sets[][2] = {{"run.duration=15", "controller.period=50"},
                                        {"run.duration=15", "controller.period=4"}};
  for (int p = 0; p < 2; p++) {
    hx_scenario sc;
    if (load(SCEN_BASE, sets[p], 2, &sc) != 0) {
      CHECK(0);
      return;
    }
    hx_cascade_cfg cc;
    CHECK(hx_cascade_from_scenario(&sc, &cc) == 0);
    loop_opts o = {.step = {1.0, -0.5, -1.0, hx_deg2rad(20)}};
    for (int on = 0; on < 2; on++) {
      cc.use_massprops = on;
      loop_result r = closed_loop(&sc, &cc, &o);
      printf("step (1, -0.5, -1) m, 20 deg yaw, %3.0f Hz, use_massprops %d: overshoot %.1f %%, error "
             "after 15 s %.2g m, %.2g deg yaw, max tilt %.1f deg\n", 1.0 / cc.period, on,
             100 * r.overshoot, r.final_err, hx_rad2deg(r.final_yaw), hx_rad2deg(r.max_tilt));
      CHECK(r.ok);
      CHECK(r.overshoot < 0.25);
      CHECK(r.final_err < 0.02);
      CHECK(fabs(r.final_yaw) < hx_deg2rad(0.5));
    }
  }
}

/* hover at 10 m while the arm sweeps (hover-arm.yaml): position RMSE off and on, same gains */
static void test_hover_arm(void)
{
  static const char *const periods[] = {NULL, "controller.period=4"};
  for (int p = 0; p < 2; p++) {
    hx_scenario sc;
    if (load(SCEN_ARM, &periods[p], periods[p] ? 1 : 0, &sc) != 0) {
      CHECK(0);
      return;
    }
    hx_cascade_cfg cc;
    CHECK(hx_cascade_from_scenario(&sc, &cc) == 0);
    printf("hover-arm, controller at %.0f Hz (bw rate %.2f, attitude %.2f, position %.3f rad/s), "
           "5 s settling then %.0f s of arm motion, RK4 at %.0f ms:\n", 1.0 / cc.period, cc.bw_rate,
           cc.bw_att, cc.bw_pos, sc.duration, 1e3 * sc.dt);
    loop_opts settle = {.t_settle = 5.0};
    cc.use_massprops = 0;
    loop_result off = closed_loop(&sc, &cc, &settle);
    cc.use_massprops = 1;
    loop_result on = closed_loop(&sc, &cc, &settle);
    print_run("use_massprops off:", &off);
    print_run("use_massprops on:", &on);
    printf("  on / off = %.3f\n", on.rmse / off.rmse);
    CHECK(on.ok && off.ok);
    CHECK(on.rmse <= 0.5 * off.rmse);
    CHECK(off.rmse < 5.0);
  }
}

//---------------------------------- anti-windup and bad inputs ------------------------------------

/* a level hovering measurement at the reference */
static void level(hx_cascade_meas *m, hx_cascade_ref *r)
{
  memset(m, 0, sizeof(*m));
  memset(r, 0, sizeof(*r));
  m->q[0] = 1;
  m->pos[2] = r->pos[2] = -10;
}

/* a roll-rate error that asks for more roll moment than rotors at their limit allow: once the
 * allocation reports roll short on its + side, the roll integrator stays put; with the limit lifted
 * it winds; an error the other way unfreezes it at once */
static void test_antiwindup(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_BASE, &sc, &cc) != 0)
    return;
  /* the rotors' top speed 2 % above hover: little room for any moment */
  double w_hover = sqrt(cc.mass * cc.gravity / (cc.rotor.n * hx_rotor_kt(&cc.rotor)));
  cc.rotor.omega_max = 1.02 * w_hover;
  hx_cascade_state st;
  hx_cascade_out out;
  hx_cascade_meas m;
  hx_cascade_ref r;
  hx_cascade_reset(&cc, &st);
  level(&m, &r);
  m.rate[0] = -0.5;  // rolling left, held: the loop wants ever more + roll moment
  int first = -1, sat = 0, at_limit = 0;
  double i_first = 0;
  for (int k = 0; k < 400; k++) {
    hx_cascade_update(&cc, &st, &m, &r, NULL, cc.period, &out);
    if (out.sat_pos[HX_AX_MX]) {
      sat++;
      if (first < 0) {
        first = k;
        i_first = st.rate_int[0];
      }
    }
    for (int i = 0; i < out.n; i++)
      at_limit += out.omega[i] >= cc.rotor.omega_max - 1e-9;
    CHECK(st.rate_int[0] <= cc.rate_int_lim[0]);
  }
  CHECK(first >= 0 && sat == 400 - first);  // once short, short for good (the error is held)
  CHECK(at_limit > 0);
  CHECK(st.rate_int[0] == i_first);         // frozen from the first saturated update on
  double frozen = st.rate_int[0];
  printf("anti-windup: roll short from update %d on, integrator frozen at %.4g rad/s^2\n", first, frozen);

  /* the same with the limit lifted: the roll integrator winds to its bound */
  hx_cascade_cfg wide = cc;
  wide.rotor.omega_max = 10 * w_hover;
  hx_cascade_state sw;
  hx_cascade_reset(&wide, &sw);
  for (int k = 0; k < 400; k++)
    hx_cascade_update(&wide, &sw, &m, &r, NULL, cc.period, &out);
  CHECK(sw.rate_int[0] >= 0.999 * wide.rate_int_lim[0] && sw.rate_int[0] > 2 * frozen);
  printf("  without the limit it reaches %.4g rad/s^2 (bound %.4g)\n", sw.rate_int[0], wide.rate_int_lim[0]);

  /* saturated, then an error the other way: it integrates (frozen only in the saturated direction)
   * once the derivative's kick from the jump in the rate has passed */
  m.rate[0] = 0.05;
  for (int k = 0; k < 20; k++)
    hx_cascade_update(&cc, &st, &m, &r, NULL, cc.period, &out);
  CHECK(!out.sat_neg[HX_AX_MX]);
  CHECK(st.rate_int[0] < frozen);
}

/* 1 if the three values are finite */
static int all_finite3(const double v[3])
{
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* 1 if every value of the output is finite */
static int out_finite(const hx_cascade_out *o)
{
  const double *groups[] = {o->omega, o->thrust, o->u, o->acc_sp, o->force_sp, o->q_sp, o->att_err,
                            o->w_sp_ff, o->rate_sp, o->alpha_sp, o->torque_ff, o->point,
                            o->wrench_sp, o->wrench};
  const int sizes[] = {HX_MAX_ROTORS, HX_MAX_ROTORS, 4, 3, 3, 4, 3, 3, 3, 3, 3, 3, 4, 4};
  for (int g = 0; g < 14; g++)
    for (int i = 0; i < sizes[g]; i++)
      if (!isfinite(groups[g][i]))
        return 0;
  return 1;
}

/* 1 if every rotor command is finite and within the limits, and every other output finite */
static int command_ok(const hx_cascade_cfg *cc, const hx_cascade_out *out)
{
  if (!out_finite(out))
    return 0;
  for (int i = 0; i < cc->rotor.n; i++)
    if (!isfinite(out->omega[i]) || out->omega[i] < cc->rotor.omega_min ||
        out->omega[i] > cc->rotor.omega_max)
      return 0;
  for (int j = 0; j < 4; j++)
    if (!isfinite(out->u[j]))
      return 0;
  return out->n == cc->rotor.n;
}

/* non-finite measurements, references, mass properties and periods: the output is finite, the
 * last command is held and the state untouched when the measurement cannot be used */
static void test_nonfinite(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_BASE, &sc, &cc) != 0)
    return;
  cc.use_massprops = 1;
  hx_cascade_state st, before;
  hx_cascade_out out, good;
  hx_cascade_meas m;
  hx_cascade_ref r;
  hx_massprops mp;
  double J[9] = {20, 0, 0, 0, 30, 0, 0, 0, 40}, c[3] = {0.1, 0, 0.05};
  rigid(&mp, cc.mass, J, c);
  hx_cascade_reset(&cc, &st);
  level(&m, &r);
  m.pos[0] = 0.3;
  for (int k = 0; k < 5; k++)
    hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &good);
  CHECK(command_ok(&cc, &good));

  const double bad[3] = {NAN, INFINITY, -INFINITY};
  for (int b = 0; b < 3; b++) {
    for (int field = 0; field < 6; field++) {
      hx_cascade_meas mb = m;
      hx_cascade_ref rb = r;
      double *slot[6] = {&mb.pos[1], &mb.vel[2], &mb.q[3], &mb.rate[0], &rb.pos[2], &rb.yaw};
      *slot[field] = bad[b];
      before = st;
      int s = hx_cascade_update(&cc, &st, &mb, &rb, &mp, cc.period, &out);
      CHECK(s & HX_CASC_HELD);
      CHECK(command_ok(&cc, &out));
      CHECK(memcmp(&st, &before, sizeof(st)) == 0);
      for (int i = 0; i < cc.rotor.n; i++)
        CHECK(out.omega[i] == before.omega_last[i]);
    }
    /* a zero quaternion cannot be normalised */
    hx_cascade_meas mz = m;
    memset(mz.q, 0, sizeof(mz.q));
    CHECK(hx_cascade_update(&cc, &st, &mz, &r, &mp, cc.period, &out) & HX_CASC_HELD);

    /* feed-forwards, mass properties and the period: used as zero / nominal / no integration */
    hx_cascade_ref rf = r;
    rf.vel[0] = rf.acc[1] = rf.yaw_rate = bad[b];
    hx_massprops mb = mp;
    mb.h_rel_dot[1] = bad[b];
    int s = hx_cascade_update(&cc, &st, &m, &rf, &mb, bad[b], &out);
    CHECK(!(s & HX_CASC_HELD) && (s & HX_CASC_NO_MASSPROPS));
    CHECK(command_ok(&cc, &out));
    for (int k = 0; k < 3; k++)
      CHECK(isfinite(st.rate_int[k]) && isfinite(st.pos_int[k]) && isfinite(st.rate_d[k]));
  }
  /* huge but finite inputs, some overflowing on the way: still a finite, limited command, and
   * the next ordinary update is an ordinary one */
  const double huge[3] = {1e300, 1e308, -DBL_MAX};
  for (int h = 0; h < 3; h++) {
    hx_cascade_meas mh = m;
    mh.pos[0] = huge[h];
    mh.vel[1] = -huge[h];
    mh.rate[2] = huge[h];
    hx_cascade_update(&cc, &st, &mh, &r, &mp, cc.period, &out);
    CHECK(command_ok(&cc, &out));
    int s = hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &out);
    CHECK(command_ok(&cc, &out) && !(s & HX_CASC_HELD));
    CHECK(all_finite3(out.rate_sp) && all_finite3(out.alpha_sp) && all_finite3(st.w_sp_ff));
    for (int k = 0; k < 3; k++) {  // att_ff = 0: the rate setpoint is the attitude P alone
      double w = fmax(-cc.rate_max[k], fmin(cc.rate_max[k], cc.att_kp[k] * out.att_err[k]));
      CHECK_NEAR(out.rate_sp[k], w, 1e-12);
    }
  }
  /* no mass properties while use_massprops is on: nominal, flagged */
  CHECK(hx_cascade_update(&cc, &st, &m, &r, NULL, cc.period, &out) & HX_CASC_NO_MASSPROPS);
}

/* in the loop: the commanded wrench (about O and about the CG) is reproduced by the rotor model */
static void test_cascade_wrench(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_BASE, &sc, &cc) != 0)
    return;
  hx_cascade_state st;
  hx_cascade_out out;
  hx_cascade_meas m;
  hx_cascade_ref r;
  hx_massprops mp;
  double J[9] = {20, 1, 0, 1, 30, 0.5, 0, 0.5, 40}, c[3] = {0.2, -0.1, 0.2}, got[4];
  rigid(&mp, cc.mass, J, c);
  mp.h_rel[0] = 3;
  mp.h_rel_dot[2] = -2;
  for (int on = 0; on < 2; on++) {
    cc.use_massprops = on;
    hx_cascade_reset(&cc, &st);
    level(&m, &r);
    m.pos[0] = 0.2;
    m.rate[1] = 0.05;
    int s = hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &out);
    CHECK(!(s & HX_CASC_SATURATED));
    rotor_wrench(&cc.rotor, out.omega, out.point, got);
    for (int j = 0; j < 4; j++)
      CHECK_REL(got[j], out.wrench_sp[j], 1e-9, 1.0);
    for (int k = 0; k < 3; k++)
      CHECK_NEAR(out.point[k], on ? c[k] + cc.ff_lead * mp.cd[k] : 0.0, 1e-12);
    CHECK(on ? hx_v3_norm(out.torque_ff) > 1 : hx_v3_norm(out.torque_ff) == 0);
  }
  /* about O with the gravity moment added: the same moment about c as allocating about c */
  cc.use_massprops = 1;
  hx_cascade_reset(&cc, &st);
  hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &out);
  double about_c[4];
  rotor_wrench(&cc.rotor, out.omega, c, about_c);
  cc.alloc_about_cg = 0;
  hx_cascade_reset(&cc, &st);
  hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &out);
  rotor_wrench(&cc.rotor, out.omega, c, got);
  CHECK_NEAR(hx_v3_norm(out.point), 0, 0);
  for (int j = 0; j < 4; j++)
    CHECK_REL(got[j], about_c[j], 1e-9, 1.0);
}

/* the angular acceleration the plant computes from the command (no motor lag, no drag, the
 * sample the controller saw, no lead) is the controller's alpha_sp exactly with the mass
 * properties, over the arm's whole sweep; without them it is off by the arm's torques */
static void test_inversion(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_ARM, &sc, &cc) != 0)
    return;
  cc.ff_lead = 0;
  hx_plant_cfg pc = sc.plant;
  pc.rotor.tau_m = 0;
  pc.k_r = 0;
  pc.k_t = 0;
  double worst_on = 0, worst_off = 0;
  int used = 0;
  for (double t = 0.5; t < sc.duration; t += 0.25) {
    double q[HX_MAX_JOINTS], qd[HX_MAX_JOINTS], qdd[HX_MAX_JOINTS];
    hx_massprops mp;
    joints_at(&sc, t, 0, q, qd, qdd);
    hx_arm_massprops(&sc.arm, q, qd, qdd, &mp);
    for (int on = 0; on < 2; on++) {
      hx_cascade_state st;
      hx_cascade_out out;
      hx_cascade_meas m;
      hx_cascade_ref r;
      hx_plant_input in = {.mp = mp};
      double x[HX_NX_MAX] = {0}, xd[HX_NX_MAX];
      cc.use_massprops = on;
      hx_cascade_reset(&cc, &st);
      level(&m, &r);
      hx_q_from_euler(m.q, 0.04, -0.03, 0);
      m.rate[0] = 0.1;
      m.rate[1] = -0.15;
      if (hx_cascade_update(&cc, &st, &m, &r, &mp, cc.period, &out) & HX_CASC_SATURATED)
        continue;
      memcpy(in.omega_cmd, out.omega, sizeof(out.omega));
      memcpy(x + 6, m.q, sizeof(m.q));
      hx_v3_copy(x + 10, m.rate);
      CHECK(hx_dyn_deriv(&pc, &in, 0, x, xd) == 0);
      double d[3];
      hx_v3_sub(d, xd + 10, out.alpha_sp);
      if (on)
        worst_on = fmax(worst_on, hx_v3_norm(d) / hx_v3_norm(out.alpha_sp));
      else
        worst_off = fmax(worst_off, hx_v3_norm(d) / hx_v3_norm(out.alpha_sp));
      used += on;
    }
  }
  printf("inversion over the sweep (%d poses): |w' - alpha_sp| / |alpha_sp| at most %.2g with the "
         "mass properties, %.2g without\n", used, worst_on, worst_off);
  CHECK(used > 40);
  CHECK(worst_on < 1e-9);
  CHECK(worst_off > 0.1);
}

/* the attitude setpoint's own rate, differenced between updates, reaches the rate setpoint
 * with att_ff = 1 and not with att_ff = 0 */
static void test_att_ff(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_BASE, &sc, &cc) != 0)
    return;
  for (int on = 0; on < 2; on++) {
    hx_cascade_state st;
    hx_cascade_out out;
    hx_cascade_meas m;
    hx_cascade_ref r;
    cc.att_ff = on;
    hx_cascade_reset(&cc, &st);
    level(&m, &r);
    hx_cascade_update(&cc, &st, &m, &r, NULL, cc.period, &out);
    r.yaw = 0.01;
    hx_cascade_update(&cc, &st, &m, &r, NULL, cc.period, &out);
    double w = 2 * sin(0.005) / cc.period;  // the quaternion error's 2 sin(angle / 2)
    CHECK_NEAR(out.w_sp_ff[2], w, 1e-12);
    CHECK_NEAR(out.rate_sp[2] - cc.att_kp[2] * out.att_err[2], on ? w : 0.0, 1e-12);
  }
}

//---------------------------------- configuration -------------------------------------------------

/* the gains formula on manipulator.yaml (20 Hz, tau_m = 50 ms) */
static void test_defaults(void)
{
  hx_scenario sc;
  hx_cascade_cfg cc;
  if (setup(SCEN_BASE, &sc, &cc) != 0)
    return;
  double tau_a = 0.05 + 0.025, wr = 1 / (2 * tau_a), wa = wr / 3, wp = wa / 3;
  CHECK_NEAR(cc.period, 0.05, 1e-12);
  CHECK_NEAR(cc.bw_rate, wr, 1e-12);
  CHECK_NEAR(cc.rate_kp[0], wr, 1e-12);
  CHECK_NEAR(cc.rate_ki[1], wr * wr / 2, 1e-12);
  CHECK_NEAR(cc.rate_kd[2], wr * tau_a, 1e-12);
  CHECK_NEAR(cc.att_kp[0], wa, 1e-12);
  CHECK_NEAR(cc.pos_kp[2], 3 * wp * wp, 1e-12);
  CHECK_NEAR(cc.pos_ki[0], wp * wp * wp, 1e-12);
  CHECK_NEAR(cc.pos_kd[1], 3 * wp, 1e-12);
  CHECK_NEAR(cc.mass, 34.063, 1e-9);
  CHECK_NEAR(cc.tilt_max, hx_deg2rad(35), 1e-12);
  CHECK_NEAR(cc.ff_lead, tau_a, 1e-12);
  for (int k = 0; k < 3; k++)
    CHECK(cc.rate_int_lim[k] > 0);
  printf("defaults: bw %.3f / %.3f / %.3f rad/s, rate integrator limits %.2f %.2f %.2f rad/s^2\n",
         cc.bw_rate, cc.bw_att, cc.bw_pos, cc.rate_int_lim[0], cc.rate_int_lim[1], cc.rate_int_lim[2]);

  /* a vehicle too heavy to hover */
  sc.arm.airframe_mass = 1e4;
  CHECK(hx_cascade_from_scenario(&sc, &cc) == -1);
}

/* a `cascade:` section over the defaults, and its messages */
static void test_section(void)
{
  hx_scenario sc;
  char err[ERRLEN];
  if (load(SCEN_BASE, NULL, 0, &sc) != 0) {
    CHECK(0);
    return;
  }
  hx_cascade_cfg cc, base;
  CHECK(hx_cascade_from_scenario(&sc, &base) == 0);
  const char *text =
    "name: x\n"
    "cascade:\n"
    "  use_massprops: true\n"
    "  rate_kp: [5, 6, 7]\n"
    "  period: 0.004\n"
    "  tilt_max: 20\n"
    "  inertia: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]\n";
  cc = base;
  CHECK(hx_cascade_load_section(text, strlen(text), "t.yaml", &cc, err, sizeof(err)) == 0);
  CHECK(cc.use_massprops == 1);
  CHECK_NEAR(cc.rate_kp[1], 6, 0);  // explicit gains win over the re-derived ones
  CHECK_NEAR(cc.bw_rate, 1 / (2 * (0.05 + 0.002)), 1e-12);
  CHECK_NEAR(cc.rate_ki[0], cc.bw_rate * cc.bw_rate / 2, 1e-12);
  CHECK_NEAR(cc.tilt_max, hx_deg2rad(20), 1e-12);
  CHECK_NEAR(cc.inertia[4], 30, 0);

  const char *none = "name: y\n";
  cc = base;
  CHECK(hx_cascade_load_section(none, strlen(none), "n.yaml", &cc, err, sizeof(err)) == 0);
  CHECK(memcmp(&cc, &base, sizeof(cc)) == 0);

  static const struct {
    const char *text, *msg;
  } bad[] = {
    {"cascade:\n  rate_kpp: 1\n", "b.yaml:2: cascade.rate_kpp: unknown key (valid keys: use_massprops,"},
    {"cascade:\n  rate_kp: [1, 2]\n",
     "b.yaml:2: cascade.rate_kp: expected a number or [x, y, z] (got 2 numbers)"},
    {"cascade:\n  period: -1\n", "b.yaml:2: cascade.period: must be > 0 (got -1)"},
    {"cascade:\n  mass: '3'\n", "b.yaml:2: cascade.mass: expected a number, got the quoted string '3'"},
    {"cascade:\n  inertia: [1, 2, -3]\n",
     "b.yaml:2: cascade.inertia: must be symmetric and positive definite"},
    {"cascade: 3\n", "b.yaml:1: cascade: expected a mapping"},
  };
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    cc = base;
    CHECK(hx_cascade_load_section(bad[i].text, strlen(bad[i].text), "b.yaml", &cc, err, sizeof(err)) == -1);
    CHECK(strncmp(err, bad[i].msg, strlen(bad[i].msg)) == 0);
    if (strncmp(err, bad[i].msg, strlen(bad[i].msg)) != 0)
      fprintf(stderr, "  got:      %s\n  expected: %s\n", err, bad[i].msg);
    CHECK(memcmp(&cc, &base, sizeof(cc)) == 0);  // nothing half-applied
  }

  /* one key at a time */
  cc = base;
  double v = 2.0;
  CHECK(hx_cascade_set(&cc, "bw_rate", &v, 1, err, sizeof(err)) == 0);
  CHECK_NEAR(cc.rate_kp[0], 2.0, 0);
  CHECK(hx_cascade_set(&cc, "nope", &v, 1, err, sizeof(err)) == -1);
  CHECK(strncmp(err, "nope: unknown key", 17) == 0);
}

int main(void)
{
  test_cascade_wrench();
  test_inversion();
  test_att_ff();
  test_defaults();
  test_section();
  test_antiwindup();
  test_nonfinite();
  test_hover_offset_cg();
  test_step();
  test_hover_arm();
  return hx_check_done();
}
