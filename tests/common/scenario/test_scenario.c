/* test_scenario: scenario loading, validation messages, bases, --set and flatten.
 *
 * Runs with the project root as working directory (tests/meson.build), so the
 * shipped scenarios are scenarios/NAME.yaml and the bad ones tests/bad/NAME.yaml.
 *
 * Round trip: load(flatten(x)) must equal load(x). The two are compared with
 * memcmp over the whole struct after blanking `path` (which names the source by
 * design). That is sound because the loader memsets the scenario to zero before
 * filling it and writes only fields, so padding bytes are zero in both; and it is
 * stricter than a field-by-field comparison, which would silently skip any field
 * added to the struct later.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hx_check.h"
#include "hx_math.h"
#include "hx_scenario.h"
#include "hx_ytree.h"

#define ERRLEN 1024
#define NSHIPPED 4

static const char *const shipped[NSHIPPED] = {
  "scenarios/paper-table7.yaml", "scenarios/manipulator.yaml", "scenarios/hover-arm.yaml",
  "scenarios/controllers-arm-disturbance.yaml",
};

/* a mkstemp/mkdtemp template in $TMPDIR (or /tmp) */
static void tmp_template(char *buf, size_t len, const char *stem)
{
  const char *dir = getenv("TMPDIR");
  snprintf(buf, len, "%s/%sXXXXXX", dir && dir[0] ? dir : "/tmp", stem);
}

/* first differing byte of two scenarios after blanking their paths, or -1 if identical */
static long scenario_diff(const hx_scenario *a, const hx_scenario *b)
{
  static hx_scenario x, y;
  memcpy(&x, a, sizeof(x));
  memcpy(&y, b, sizeof(y));
  memset(x.path, 0, sizeof(x.path));
  memset(y.path, 0, sizeof(y.path));
  const unsigned char *p = (const unsigned char *)&x, *q = (const unsigned char *)&y;
  for (size_t i = 0; i < sizeof(x); i++) {
    if (p[i] != q[i]) {
      return (long)i;
    }
  }
  return -1;
}

/* load a file and expect success */
static int load_ok(const char *path, const char *const *sets, int nsets, hx_scenario *sc)
{
  char err[ERRLEN];
  int rc = hx_scenario_load(path, sets, nsets, sc, err, sizeof(err));
  if (rc != 0) {
    fprintf(stderr, "  %s: %s\n", path, err);
  }
  CHECK(rc == 0);
  return rc;
}

/* flatten (with settings), reload from text, and compare with a direct load */
static void check_round_trip(const char *path, const char *const *sets, int nsets)
{
  static hx_scenario direct, again;
  char err[ERRLEN];
  if (load_ok(path, sets, nsets, &direct) != 0) {
    return;
  }
  char *text = hx_scenario_flatten(path, sets, nsets, err, sizeof(err));
  CHECK(text != NULL);
  if (!text) {
    fprintf(stderr, "  flatten %s: %s\n", path, err);
    return;
  }
  CHECK(strstr(text, "base:") == NULL);
  int rc = hx_scenario_load_string(text, strlen(text), path, &again, err, sizeof(err));
  CHECK(rc == 0);
  if (rc != 0) {
    fprintf(stderr, "  reload of flattened %s: %s\n", path, err);
  } else {
    long d = scenario_diff(&direct, &again);
    if (d >= 0) {
      fprintf(stderr, "  %s: flatten round trip differs at byte %ld of %zu\n", path, d, sizeof(direct));
    }
    CHECK(d < 0);
    CHECK_STR(again.path, "<string>");
  }
  // flattening the flattened text is a fixed point
  char tmpl[HX_PATH_MAX];
  tmp_template(tmpl, sizeof(tmpl), "hx_flat");
  int fd = mkstemp(tmpl);
  CHECK(fd >= 0);
  if (fd >= 0) {
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    char *text2 = hx_scenario_flatten(tmpl, NULL, 0, err, sizeof(err));
    CHECK(text2 && strcmp(text, text2) == 0);
    free(text2);
    unlink(tmpl);
  }
  free(text);
}

/* every shipped scenario loads, validates and round-trips */
static void test_shipped(void)
{
  static hx_scenario sc;
  for (int i = 0; i < NSHIPPED; i++) {
    load_ok(shipped[i], NULL, 0, &sc);
    CHECK_STR(sc.path, shipped[i]);
    CHECK(sc.steps >= 1);
    check_round_trip(shipped[i], NULL, 0);
  }
  const char *sets[] = {"run.duration=5", "arm.bodies[3].mass=6.5", "plant.wind=[1, -0.5, 0]",
                        "description='with: colon, \"quotes\" and # hash'", "integrator.rtol=1e-6"};
  check_round_trip("scenarios/hover-arm.yaml", sets, 5);
}

/* the paper's Table 7 vehicle and Table 5 gains arrive as stated, in SI and radians */
static void test_paper_table7(void)
{
  static hx_scenario sc;
  if (load_ok("scenarios/paper-table7.yaml", NULL, 0, &sc) != 0) {
    return;
  }
  CHECK_STR(sc.name, "paper-table7");
  CHECK(sc.arm.airframe_mass == 4.0);
  CHECK(sc.arm.airframe_inertia[0] == 3.8e-4 && sc.arm.airframe_inertia[4] == 3.8e-4);
  CHECK(sc.arm.airframe_inertia[8] == 7.1e-4 && sc.arm.airframe_inertia[1] == 0);
  CHECK(sc.arm.n_joints == 0 && sc.arm.n_bodies == 0);
  const hx_rotor_cfg *r = &sc.plant.rotor;
  CHECK(r->n == 6);
  static const double deg[6] = {0, 180, 300, 120, 60, 240};
  static const int spin[6] = {1, -1, -1, 1, -1, 1};
  for (int i = 0; i < 6; i++) {
    CHECK_NEAR(r->angle[i], deg[i] * HX_PI / 180, 1e-15);
    CHECK(r->spin[i] == spin[i]);
  }
  CHECK(r->arm_length == 0.5 && r->radius == 0.15 && r->disc_area == 0.071);
  CHECK(r->c_t == 0.01458 && r->c_q == 1.037e-3 && r->rho == 1.293);
  CHECK(sc.plant.gravity == 9.806 && sc.plant.k_t == 4.8e-3 && sc.plant.k_r == 6.4e-5);
  CHECK(sc.integ.kind == HX_INTEG_RK2 && sc.integ.substeps == 1);
  CHECK(sc.integ.rtol == 1e-8 && sc.integ.atol == 1e-10 && sc.integ.max_steps == 10000);  // defaults
  CHECK(sc.dt == 0.05 && sc.steps == 800 && sc.ctrl_period == 1 && sc.log_every == 1);
  CHECK(sc.pid.attitude_in_degrees == 1);
  const hx_pid_cfg *p = sc.pid.loop;
  CHECK(p[HX_LOOP_ALT].kc == 24.19 && p[HX_LOOP_ALT].ti == 0.08299 && p[HX_LOOP_ALT].td == 0.01328);
  CHECK(p[HX_LOOP_PITCH].kc == 0.001 && p[HX_LOOP_PITCH].ti == 6.1 && p[HX_LOOP_PITCH].td == 0.1);
  CHECK(p[HX_LOOP_ROLL].kc == -0.00103 && p[HX_LOOP_ROLL].ti == 6.3 && p[HX_LOOP_ROLL].td == 0.04073);
  CHECK(p[HX_LOOP_YAW].kc == 0.006 && p[HX_LOOP_YAW].ti == 20 && p[HX_LOOP_YAW].td == 0.4);
  CHECK(p[HX_LOOP_ALT].n_filter == 0 && p[HX_LOOP_ALT].u_min == -INFINITY && p[HX_LOOP_ALT].u_max == INFINITY);
  CHECK(sc.ref[HX_LOOP_ALT].kind == HX_TRAJ_CONST && sc.ref[HX_LOOP_ALT].offset == 10);
  CHECK(sc.init_pos[2] == -10 && sc.init_trim == 1 && sc.seed == 1);
  CHECK_STR(sc.controller, "pid");
  CHECK_NEAR(sc.metric_band[HX_LOOP_ROLL], 0.05 * HX_PI / 180, 1e-18);
}

/* the manipulator: Table 1 masses, joint limits in radians, hover at 50-60 % of omega_max */
static void test_manipulator(void)
{
  static hx_scenario sc;
  if (load_ok("scenarios/manipulator.yaml", NULL, 0, &sc) != 0) {
    return;
  }
  const hx_arm_cfg *a = &sc.arm;
  CHECK(a->airframe_mass == 25.0 && a->n_joints == 3 && a->n_bodies == 4);
  static const double mass[4] = {0.253, 1.03, 0.78, 7.0};
  double total = a->airframe_mass;
  for (int i = 0; i < 4; i++) {
    CHECK(a->body[i].mass == mass[i]);
    total += a->body[i].mass;
  }
  CHECK_NEAR(total, 34.063, 1e-12);
  // box inertia of the airframe from its shape, and hx_arm_derive's body inertias
  CHECK_NEAR(a->airframe_inertia[0], 25.0 / 12 * (2.0 * 2.0 + 1.0), 1e-12);
  CHECK_NEAR(a->body[3].inertia[0], 0.4 * 7.0 * 0.1 * 0.1, 1e-15);
  CHECK_NEAR(a->joint[1].q_min, -175 * HX_PI / 180, 1e-15);
  CHECK_NEAR(a->joint[2].q_max, 155 * HX_PI / 180, 1e-15);
  CHECK_NEAR(a->joint[0].q_max, 2 * HX_PI, 1e-15);
  // link 1's principal axes: its cylinder axis (local z) along x of frame 2
  CHECK_NEAR(a->body[1].rot[2], 1.0, 1e-15);
  CHECK(sc.integ.kind == HX_INTEG_CVODE && sc.dt == 0.001 && sc.ctrl_period == 50);
  CHECK_NEAR(sc.joint[2].offset, -155 * HX_PI / 180, 1e-15);

  // hover of the whole vehicle at the initial pose, from the plant's own trim
  double q[HX_MAX_JOINTS] = {0};
  for (int j = 0; j < a->n_joints; j++) {
    hx_traj_eval(&sc.joint[j], 0, &q[j], NULL, NULL);
  }
  hx_massprops mp;
  hx_arm_massprops(a, q, NULL, NULL, &mp);
  double u[4], omega[HX_MAX_ROTORS];
  CHECK(hx_dyn_trim(&sc.plant, &mp, u, omega) == 0);
  double wmax = 0;
  for (int i = 0; i < sc.plant.rotor.n; i++) {
    wmax = omega[i] > wmax ? omega[i] : wmax;
  }
  double frac = u[0] / sc.plant.rotor.omega_max;
  printf("manipulator: M = %.3f kg, hover u_T = %.2f rad/s = %.1f %% of omega_max %.0f "
         "(fastest rotor %.1f %% at the initial pose)\n",
         mp.mass, u[0], 100 * frac, sc.plant.rotor.omega_max, 100 * wmax / sc.plant.rotor.omega_max);
  CHECK(frac > 0.50 && frac < 0.60);
  CHECK(wmax < 0.9 * sc.plant.rotor.omega_max);
}

/* extremes of the composite CG and inertia over a grid of the joint workspace */
static void test_workspace_magnitudes(void)
{
  static hx_scenario sc;
  if (load_ok("scenarios/manipulator.yaml", NULL, 0, &sc) != 0) {
    return;
  }
  const hx_arm_cfg *a = &sc.arm;
  double lo[9], hi[9];
  for (int k = 0; k < 9; k++) {
    lo[k] = INFINITY, hi[k] = -INFINITY;
  }
  for (int i1 = 0; i1 <= 24; i1++) {
    for (int i2 = 0; i2 <= 34; i2++) {
      for (int i3 = 0; i3 <= 62; i3++) {
        double q[3] = {a->joint[0].q_min + i1 * (a->joint[0].q_max - a->joint[0].q_min) / 24,
                       a->joint[1].q_min + i2 * (a->joint[1].q_max - a->joint[1].q_min) / 34,
                       a->joint[2].q_min + i3 * (a->joint[2].q_max - a->joint[2].q_min) / 62};
        hx_massprops mp;
        hx_arm_massprops(a, q, NULL, NULL, &mp);
        double v[9] = {mp.c[0], mp.c[1], mp.c[2], mp.J_c[0], mp.J_c[4], mp.J_c[8],
                       mp.J_c[1], mp.J_c[2], mp.J_c[5]};
        for (int k = 0; k < 9; k++) {
          lo[k] = v[k] < lo[k] ? v[k] : lo[k];
          hi[k] = v[k] > hi[k] ? v[k] : hi[k];
        }
      }
    }
  }
  static const char *const name[9] = {"c_x", "c_y", "c_z", "J_xx", "J_yy", "J_zz", "J_xy", "J_xz", "J_yz"};
  for (int k = 0; k < 9; k++) {
    printf("manipulator workspace: %-4s %8.4f .. %8.4f\n", name[k], lo[k], hi[k]);
  }
  // the magnitudes the scenario's comment states (the paper's Tables 2 and 3 are similar)
  CHECK(hi[0] > 0.25 && hi[0] < 0.40 && lo[0] < -0.25 && lo[0] > -0.40);
  CHECK(lo[3] > 9 && lo[3] < 12 && hi[3] > 22 && hi[3] < 28);
  CHECK(lo[4] > 26 && lo[4] < 30 && hi[4] > 40 && hi[4] < 46);
  CHECK(lo[5] > 32 && lo[5] < 36 && hi[5] > 43 && hi[5] < 49);
}

/* one bad scenario: loading fails with exactly this message */
typedef struct {
  const char *file;      /* scenario to load */
  const char *set;       /* one KEY=VALUE setting, or NULL */
  const char *message;   /* the exact message */
} bad_case;

static const bad_case bad_cases[] = {
  {"tests/bad/missing-key.yaml", NULL, "tests/bad/missing-key.yaml:5: plant.gravity: missing key"},
  {"tests/bad/wrong-type.yaml", NULL, "tests/bad/wrong-type.yaml:4: run.dt: expected a number, got 'fast'"},
  {"tests/bad/quoted-number.yaml", NULL,
   "tests/bad/quoted-number.yaml:4: plant.gravity: expected a number, got the quoted string '9.806'"},
  {"tests/bad/negative-mass.yaml", NULL, "tests/bad/negative-mass.yaml:7: arm.bodies[2].mass: must be >= 0 (got -0.78)"},
  {"tests/bad/zero-mass.yaml", NULL, "tests/bad/zero-mass.yaml:4: airframe.mass: must be > 0 (got 0)"},
  {"tests/bad/asymmetric-inertia.yaml", NULL,
   "tests/bad/asymmetric-inertia.yaml:4: airframe.inertia: must be symmetric (asymmetry 0.140845)"},
  {"tests/bad/not-pd-inertia.yaml", NULL, "tests/bad/not-pd-inertia.yaml:4: airframe.inertia: must be positive definite"},
  {"tests/bad/impossible-inertia.yaml", NULL,
   "tests/bad/impossible-inertia.yaml:5: airframe.inertia: principal moments 1, 1, 3 kg m^2 break the "
   "triangle inequality (1 + 1 < 3): no rigid body has them"},
  {"tests/bad/joint-limits.yaml", NULL,
   "tests/bad/joint-limits.yaml:7: arm.joints[2].limits: must be [min, max] with min < max (got [155, -155])"},
  {"tests/bad/motion-range.yaml", NULL,
   "tests/bad/motion-range.yaml:4: motion.theta2: range [-190, 10] deg over [0, 20] s leaves the limits "
   "[-175, -5] deg of joint 'theta2'"},
  {"tests/bad/dt-zero.yaml", NULL, "tests/bad/dt-zero.yaml:3: run.dt: must be > 0 (got 0)"},
  {"tests/bad/duration-multiple.yaml", NULL,
   "tests/bad/duration-multiple.yaml:4: run.duration: must be a multiple of dt = 0.05 s (got 40.01 s = 800.2 steps)"},
  {"tests/bad/log-every-zero.yaml", NULL, "tests/bad/log-every-zero.yaml:3: run.log_every: must be >= 1 (got 0)"},
  {"tests/bad/ctrl-period-zero.yaml", NULL, "tests/bad/ctrl-period-zero.yaml:4: controller.period: must be >= 1 (got 0)"},
  {"tests/bad/unknown-key.yaml", NULL,
   "tests/bad/unknown-key.yaml:5: plant.rotors.omega_maxx: unknown key (valid keys: geometry, arm_length, z, rho, "
   "c_t, c_q, disc_area, radius, omega_min, omega_max, tau_m)"},
  {"tests/bad/bad-integrator.yaml", NULL,
   "tests/bad/bad-integrator.yaml:4: integrator.kind: unknown value 'rk3' (valid: cvode, rk2, rk4)"},
  {"tests/bad/bad-shape.yaml", NULL,
   "tests/bad/bad-shape.yaml:5: airframe.shape: unknown value 'cuboid' (valid: point, box, cylinder, sphere, inertia)"},
  {"tests/bad/bad-coupling.yaml", NULL,
   "tests/bad/bad-coupling.yaml:3: plant.coupling: unknown value 'quasistatic' (valid: full, quasi-static, none)"},
  {"tests/bad/bad-traj-kind.yaml", NULL,
   "tests/bad/bad-traj-kind.yaml:5: motion.theta1.kind: unknown value 'square' (valid: const, sine, steps, "
   "waypoints, random)"},
  {"tests/bad/rotor-limits.yaml", NULL,
   "tests/bad/rotor-limits.yaml:6: plant.rotors.omega_max: must be > omega_min (got 400 <= 500)"},
  {"tests/bad/rotor-spin.yaml", NULL, "tests/bad/rotor-spin.yaml:9: plant.rotors.geometry[3].spin: must be +1 or -1 (got 2)"},
  {"tests/bad/body-frame.yaml", NULL,
   "tests/bad/body-frame.yaml:6: arm.bodies[1].frame: must be 0 (the airframe) to 3 (after the last joint), got 4"},
  {"tests/bad/unknown-joint.yaml", NULL, "tests/bad/unknown-joint.yaml:4: motion.theta4: no joint of that name in arm.joints"},
  {"tests/bad/size-count.yaml", NULL,
   "tests/bad/size-count.yaml:6: airframe.size: shape cylinder needs size: [radius, length] (got 3 numbers)"},
  {"tests/bad/duplicate-key.yaml", NULL, "tests/bad/duplicate-key.yaml:5: run.dt: duplicate key"},
  {"tests/bad/syntax.yaml", NULL,
   "tests/bad/syntax.yaml:6: (syntax): YAML syntax error: flow sequence without a closing bracket"},
  {"tests/bad/cycle-a.yaml", NULL,
   "tests/bad/cycle-b.yaml:3: base: cycle of bases: tests/bad/cycle-a.yaml -> tests/bad/cycle-b.yaml -> "
   "tests/bad/cycle-a.yaml"},
  {"tests/bad/missing-base.yaml", NULL,
   "tests/bad/missing-base.yaml:2: base: cannot read 'tests/bad/no-such-file.yaml': No such file or directory"},
  // the offending key lives in the base file, so the message names that file
  {"tests/bad/base-error.yaml", NULL, "tests/bad/zero-mass.yaml:4: airframe.mass: must be > 0 (got 0)"},
  {"tests/bad/no-such-scenario.yaml", NULL, "tests/bad/no-such-scenario.yaml:0: (file): cannot read: No such file or directory"},
  // only regular files are read: a device would be read until memory runs out, a FIFO wait forever
  {"tests/bad/base-dev-zero.yaml", NULL,
   "tests/bad/base-dev-zero.yaml:2: base: '/dev/zero': not a regular file (a character device)"},
  {"tests/bad", NULL, "tests/bad:0: (file): not a regular file (a directory)"},
  // bad settings: the source is "--set", the line the setting's number
  {"scenarios/manipulator.yaml", "run.dt", "--set:1: run.dt: expected KEY=VALUE (no '=')"},
  {"scenarios/manipulator.yaml", "run..dt=1",
   "--set:1: run..dt: malformed key: expected names joined by '.', each optionally followed by [index]"},
  {"scenarios/manipulator.yaml", "run.dtt=1",
   "--set:1: run.dtt: unknown key (valid keys: dt, duration, log_every, seed, arm_speed)"},
  {"scenarios/manipulator.yaml", "arm.bodies[9].mass=1",
   "--set:1: arm.bodies[9].mass: index 9 out of range (4 items)"},
  {"scenarios/manipulator.yaml", "run.duration=long", "--set:1: run.duration: expected a number, got 'long'"},
  {"scenarios/manipulator.yaml", "run.duration=[1",
   "--set:1: run.duration: YAML syntax error: flow sequence without a closing bracket"},
  {"scenarios/manipulator.yaml", "arm.bodies[3].mass=-7", "--set:1: arm.bodies[3].mass: must be >= 0 (got -7)"},
  {"scenarios/manipulator.yaml", "run[0]=1", "--set:1: run[0]: cannot index: not a sequence"},
  // the arm's speed factor and the stability envelope
  {"scenarios/manipulator.yaml", "run.arm_speed=0", "--set:1: run.arm_speed: must be > 0 (got 0)"},
  {"scenarios/manipulator.yaml", "envelope.max_tilt_deg=-5", "--set:1: envelope.max_tilt_deg: must be > 0 (got -5)"},
  {"scenarios/manipulator.yaml", "envelope.max_tilt=5",
   "--set:1: envelope.max_tilt: unknown key (valid keys: max_tilt_deg, max_position_error_m, max_saturation_s)"},
  {"scenarios/manipulator.yaml", "envelope=12", "--set:1: envelope: expected a mapping, got a scalar"},
  // the cascade's section and the horizontal references
  {"tests/bad/cascade-unknown-key.yaml", NULL,
   "tests/bad/cascade-unknown-key.yaml:5: cascade.rate_kpp: unknown key (valid keys: use_massprops, "
   "alloc_about_cg, period, tau_act, mass, inertia, bw_rate, bw_att, bw_pos, ff_lead, pos_kp, pos_ki, "
   "pos_kd, pos_int_lim, tilt_max, thrust_min, att_kp, rate_max, att_ff, att_ff_tau, rate_kp, rate_ki, "
   "rate_kd, rate_d_tau, rate_int_lim)"},
  {"tests/bad/cascade-range.yaml", NULL, "tests/bad/cascade-range.yaml:4: cascade.tilt_max: must be > 0 (got -10)"},
  {"tests/bad/cascade-not-bool.yaml", NULL,
   "tests/bad/cascade-not-bool.yaml:4: cascade.use_massprops: expected true or false, got 'yes'"},
  {"tests/bad/ref-north.yaml", NULL,
   "tests/bad/ref-north.yaml:6: references.north.points[2]: times must increase (5 s after 10 s)"},
  {"scenarios/hover-arm.yaml", "cascade.rate_kp=[1, 2]",
   "--set:1: cascade.rate_kp: expected a number or [x, y, z] (got 2 numbers)"},
  {"scenarios/hover-arm.yaml", "cascade.inertia=[1, 2, -3]",
   "--set:1: cascade.inertia: must be symmetric and positive definite"},
  {"scenarios/hover-arm.yaml", "cascade=3", "--set:1: cascade: expected a mapping, got a scalar"},
  {"scenarios/hover-arm.yaml", "references.east=[1, 2]",
   "--set:1: references.east: expected a trajectory (a number, or a mapping with kind), got a sequence"},
};

/* every bad file and setting fails with its exact message, and flatten refuses it too */
static void test_bad(void)
{
  static hx_scenario sc;
  char err[ERRLEN], err2[ERRLEN];
  int n = (int)(sizeof(bad_cases) / sizeof(bad_cases[0]));
  for (int i = 0; i < n; i++) {
    const bad_case *b = &bad_cases[i];
    const char *sets[1] = {b->set};
    int rc = hx_scenario_load(b->file, sets, b->set ? 1 : 0, &sc, err, sizeof(err));
    CHECK(rc == -1);
    CHECK_STR(err, b->message);
    char *text = hx_scenario_flatten(b->file, sets, b->set ? 1 : 0, err2, sizeof(err2));
    CHECK(text == NULL);
    CHECK_STR(err2, b->message);
    free(text);
  }
  printf("%d bad scenarios rejected\n", n);
}

/* a small file in a directory */
static void write_file(const char *dir, const char *name, const char *text)
{
  char path[2 * HX_PATH_MAX];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

/* base chains: mappings merge key by key, scalars and sequences replace, a new kind replaces;
 * errors name the file they live in; cycles through ".."; anchors and aliases */
static void test_base_merge(void)
{
  char dir[HX_PATH_MAX / 4];
  tmp_template(dir, sizeof(dir), "hx_scen");
  CHECK(mkdtemp(dir) != NULL);
  // three levels: top -> sub/mid -> the shipped manipulator (relative to each file's own directory)
  char sub[HX_PATH_MAX + 8], base_line[HX_PATH_MAX + 64];
  snprintf(sub, sizeof(sub), "%s/sub", dir);
  CHECK(mkdir(sub, 0700) == 0);
  char cwd[HX_PATH_MAX];
  CHECK(getcwd(cwd, sizeof(cwd)) != NULL);
  snprintf(base_line, sizeof(base_line), "base: %s/scenarios/manipulator.yaml\n", cwd);
  char mid[4096];
  snprintf(mid, sizeof(mid),
           "%s"
           "name: mid\n"
           "plant:\n"
           "  rotors: {omega_max: 400}\n"          // one key of a nested mapping
           "  wind: [1, 2, 3]\n"
           "integrator: {kind: rk4, substeps: 4}\n" // a new kind: replaces, so CVODE's tolerances go
           "motion:\n"
           "  theta2: {kind: sine, offset: -90, amplitude: 30, freq: 0.5}\n",
           base_line);
  write_file(sub, "mid.yaml", mid);
  write_file(dir, "top.yaml",
             "base: sub/mid.yaml\n"
             "name: top\n"
             "plant:\n"
             "  wind: [0, 0, 0.5]\n"                  // a sequence replaces whole
             "  rotors: {tau_m: 0.02}\n"
             "motion:\n"
             "  theta2: {amplitude: 40}\n"            // same kind: merges into mid's sine
             "arm:\n"
             "  bodies:\n"                             // replaces the four bodies by one
             "    - {name: load, frame: 3, mass: 5.0, pos: [0.65, 0, 0], shape: point}\n");
  char top[2 * HX_PATH_MAX];
  snprintf(top, sizeof(top), "%s/top.yaml", dir);
  static hx_scenario sc, ref;
  if (load_ok(top, NULL, 0, &sc) == 0 && load_ok("scenarios/manipulator.yaml", NULL, 0, &ref) == 0) {
    CHECK_STR(sc.name, "top");
    CHECK(sc.plant.rotor.omega_max == 400);             // from mid
    CHECK(sc.plant.rotor.tau_m == 0.02);                // from top
    CHECK(sc.plant.rotor.radius == ref.plant.rotor.radius);  // from the manipulator
    CHECK(sc.plant.wind.steady[0] == 0 && sc.plant.wind.steady[1] == 0 && sc.plant.wind.steady[2] == 0.5);
    CHECK(sc.integ.kind == HX_INTEG_RK4 && sc.integ.substeps == 4 && sc.integ.rtol == 1e-8);
    CHECK(sc.arm.n_bodies == 1 && sc.arm.body[0].mass == 5.0 && sc.arm.n_joints == 3);
    CHECK(sc.joint[1].kind == HX_TRAJ_SINE);
    CHECK_NEAR(sc.joint[1].amplitude, 40 * HX_PI / 180, 1e-15);
    CHECK(sc.joint[1].freq == 0.5);
    CHECK(sc.joint[0].kind == HX_TRAJ_CONST);           // theta1 still the manipulator's
    CHECK(memcmp(&sc.pid, &ref.pid, sizeof(sc.pid)) == 0);
    check_round_trip(top, NULL, 0);
  }
  // an error in the middle file names it, as the base path was built from the top file's directory
  write_file(dir, "bad.yaml", "base: sub/mid.yaml\nname: bad\n");
  snprintf(mid, sizeof(mid), "%sname: mid\nrun:\n  dt: -1\n", base_line);
  write_file(sub, "mid.yaml", mid);
  char bad[2 * HX_PATH_MAX], err[ERRLEN], want[6 * HX_PATH_MAX];
  snprintf(bad, sizeof(bad), "%s/bad.yaml", dir);
  CHECK(hx_scenario_load(bad, NULL, 0, &sc, err, sizeof(err)) == -1);
  snprintf(want, sizeof(want), "%s/sub/mid.yaml:4: run.dt: must be > 0 (got -1)", dir);
  CHECK_STR(err, want);
  // a path with "..": the cycle is found on the canonical path
  char self[2 * HX_PATH_MAX], text[2 * HX_PATH_MAX + 256];
  snprintf(text, sizeof(text), "name: self\nbase: ../%s/self.yaml\n", strrchr(dir, '/') + 1);
  write_file(dir, "self.yaml", text);
  snprintf(self, sizeof(self), "%s/self.yaml", dir);
  CHECK(hx_scenario_load(self, NULL, 0, &sc, err, sizeof(err)) == -1);
  snprintf(want, sizeof(want), "%s:2: base: cycle of bases: %s -> %s/../%s/self.yaml", self, self, dir,
           strrchr(dir, '/') + 1);
  CHECK_STR(err, want);
  // YAML anchors and aliases, and an absolute base path
  snprintf(text, sizeof(text),
           "base: %s/scenarios/paper-table7.yaml\n"
           "controller:\n"
           "  pitch: &gains {kc: 0.002, ti: 5, td: 0.2}\n"
           "  yaw: *gains\n", cwd);
  write_file(dir, "alias.yaml", text);
  char alias[2 * HX_PATH_MAX];
  snprintf(alias, sizeof(alias), "%s/alias.yaml", dir);
  if (load_ok(alias, NULL, 0, &sc) == 0) {
    CHECK(sc.pid.loop[HX_LOOP_YAW].kc == 0.002 && sc.pid.loop[HX_LOOP_YAW].ti == 5);
    CHECK(sc.pid.loop[HX_LOOP_PITCH].td == 0.2 && sc.pid.loop[HX_LOOP_ROLL].kc == -0.00103);
    check_round_trip(alias, NULL, 0);
  }
  char cmd[HX_PATH_MAX + 16];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0);
}

/* --set: dotted keys, indices, YAML values, new optional keys, and a mapping laid over a mapping */
static void test_set(void)
{
  static hx_scenario sc, ref;
  if (load_ok("scenarios/hover-arm.yaml", NULL, 0, &ref) != 0) {
    return;
  }
  const char *sets[] = {
    "run.duration=5",                      // a scalar replaces
    "arm.bodies[3].mass=6.5",              // an index into a sequence
    "plant.rotors.geometry[1].spin=1",
    "integrator.rtol=1e-6",                // an optional key
    "initial.position=[0, 0, -20]",        // a YAML flow sequence
    "references.altitude={kind: steps, points: [[0, 10], [5, 12]], rise: 0.5}",  // a scalar becomes a mapping
    "motion.theta3={kind: const, value: 45}",   // another kind replaces the base's sine whole
    "controller.pitch={kc: 2.5}",          // a mapping merges into a mapping
    "name=set-test",
    "run.duration=4",                      // a later setting wins
  };
  int n = (int)(sizeof(sets) / sizeof(sets[0]));
  if (load_ok("scenarios/hover-arm.yaml", sets, n, &sc) != 0) {
    return;
  }
  CHECK(sc.duration == 4 && sc.steps == 4000);
  CHECK(sc.arm.body[3].mass == 6.5 && sc.arm.body[2].mass == ref.arm.body[2].mass);
  CHECK(sc.plant.rotor.spin[1] == 1 && sc.plant.rotor.spin[2] == -1);
  CHECK(sc.integ.rtol == 1e-6 && sc.integ.atol == ref.integ.atol);
  CHECK(sc.init_pos[2] == -20);
  CHECK(sc.ref[HX_LOOP_ALT].kind == HX_TRAJ_STEPS && sc.ref[HX_LOOP_ALT].n == 2);
  CHECK(sc.ref[HX_LOOP_ALT].v[1] == 12 && sc.ref[HX_LOOP_ALT].rise == 0.5);
  CHECK(sc.joint[2].kind == HX_TRAJ_CONST);
  CHECK_NEAR(sc.joint[2].offset, HX_PI / 4, 1e-15);
  CHECK(sc.pid.loop[HX_LOOP_PITCH].kc == 2.5 && sc.pid.loop[HX_LOOP_PITCH].ti == ref.pid.loop[HX_LOOP_PITCH].ti);
  CHECK_STR(sc.name, "set-test");
  check_round_trip("scenarios/hover-arm.yaml", sets, n);
  // an error in a value laid by the second setting names that setting
  const char *bad[] = {"run.duration=5", "plant.gravity=-1"};
  char err[ERRLEN];
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", bad, 2, &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "--set:2: plant.gravity: must be >= 0 (got -1)");
}

/* hover-arm takes the manipulator's vehicle and moves the arm within its limits */
static void test_hover_arm(void)
{
  static hx_scenario sc, base;
  if (load_ok("scenarios/hover-arm.yaml", NULL, 0, &sc) != 0 ||
      load_ok("scenarios/manipulator.yaml", NULL, 0, &base) != 0) {
    return;
  }
  CHECK_STR(sc.name, "hover-arm");
  CHECK(memcmp(&sc.arm, &base.arm, sizeof(sc.arm)) == 0);
  CHECK(memcmp(&sc.plant, &base.plant, sizeof(sc.plant)) == 0);
  CHECK(sc.duration == 20 && sc.steps == 20000 && sc.ctrl_period == 50 && sc.log_every == 10);
  CHECK(sc.joint[0].kind == HX_TRAJ_WAYPOINTS && sc.joint[1].kind == HX_TRAJ_SINE && sc.joint[2].kind == HX_TRAJ_SINE);
  for (int j = 0; j < 3; j++) {
    double lo, hi, v0, vd0;
    hx_traj_bounds(&sc.joint[j], 0, sc.duration, &lo, &hi);
    CHECK(lo >= sc.arm.joint[j].q_min - 1e-9 && hi <= sc.arm.joint[j].q_max + 1e-9);
    hx_traj_eval(&sc.joint[j], 0, &v0, &vd0, NULL);
    CHECK_NEAR(vd0, 0, 1e-12);   // every joint starts at rest
  }
  double end;
  hx_traj_eval(&sc.joint[0], sc.duration, &end, NULL, NULL);
  CHECK_NEAR(end, 2 * HX_PI, 1e-12);   // theta1 makes one full turn
}

/* text in memory: a name in messages, no base; infinities only where allowed */
/* the cascade's section is kept key by key in file order, and reaches the services through the
 * flattened text; north / east references default to the initial position */
static void test_cascade_section(void)
{
  static hx_scenario sc, sc2;
  char err[ERRLEN];
  CHECK(load_ok("scenarios/hover-arm.yaml", NULL, 0, &sc) == 0);
  CHECK(sc.n_cascade == 0);
  for (int i = 0; i < 2; i++) {
    double v, vd, vdd;
    hx_traj_eval(&sc.ref_ne[i], 7.0, &v, &vd, &vdd);
    CHECK_NEAR(v, sc.init_pos[i], 0);
    CHECK(vd == 0 && vdd == 0);
  }
  const char *sets[] = {"cascade.use_massprops=true", "cascade.inertia=[[20, 0, 0], [0, 30, 0], [0, 0, 40]]",
                        "cascade.rate_kp=4", "initial.position=[3, -2, -10]",
                        "references.north={kind: waypoints, points: [[0, 3], [10, 8]]}"};
  CHECK(load_ok("scenarios/hover-arm.yaml", sets, 5, &sc) == 0);
  CHECK(sc.n_cascade == 3);
  CHECK_STR(sc.cascade[0].key, "use_massprops");
  CHECK(sc.cascade[0].nv == 1 && sc.cascade[0].v[0] == 1);
  CHECK_STR(sc.cascade[1].key, "inertia");
  CHECK(sc.cascade[1].nv == 9 && sc.cascade[1].v[4] == 30);
  CHECK_STR(sc.cascade[2].key, "rate_kp");
  CHECK(sc.cascade[2].nv == 1 && sc.cascade[2].v[0] == 4);
  double n10, e10;
  hx_traj_eval(&sc.ref_ne[0], 10.0, &n10, NULL, NULL);
  hx_traj_eval(&sc.ref_ne[1], 10.0, &e10, NULL, NULL);
  CHECK_NEAR(n10, 8, 1e-12);
  CHECK_NEAR(e10, -2, 0);  // east absent: the initial position
  char *text = hx_scenario_flatten("scenarios/hover-arm.yaml", sets, 5, err, sizeof(err));
  CHECK(text != NULL);
  CHECK(text && hx_scenario_load_string(text, strlen(text), "RunParams", &sc2, err, sizeof(err)) == 0);
  CHECK(sc2.n_cascade == 3 && sc2.cascade[1].v[8] == 40 && sc2.cascade[0].v[0] == 1);
  free(text);
}

/* run.arm_speed time-scales every joint's motion; the envelope's limits, absent ones infinite */
static void test_speed_envelope(void)
{
  static hx_scenario sc, fast;
  CHECK(load_ok("scenarios/envelope-payload-speed.yaml", NULL, 0, &sc) == 0);
  CHECK(sc.arm_speed == 1);
  CHECK(sc.envelope.set);
  CHECK_NEAR(sc.envelope.max_tilt, hx_deg2rad(15), 1e-15);
  CHECK(sc.envelope.max_pos_err == 5 && sc.envelope.max_sat == 0.5);
  const char *sets[] = {"run.arm_speed=4", "arm.bodies[3].mass=0", "envelope={max_position_error_m: 2}"};
  CHECK(load_ok("scenarios/envelope-payload-speed.yaml", sets, 3, &fast) == 0);
  CHECK(fast.arm.body[3].mass == 0);
  for (int j = 0; j < fast.arm.n_joints; j++) {
    double q, qd, q4, qd4;
    hx_traj_eval(&sc.joint[j], 4 * 1.3, &q, &qd, NULL);
    hx_traj_eval(&fast.joint[j], 1.3, &q4, &qd4, NULL);
    CHECK_NEAR(q4, q, 1e-12);
    CHECK_NEAR(qd4, 4 * qd, 1e-11);
  }
  CHECK(fast.envelope.max_pos_err == 2 && fast.envelope.max_tilt == sc.envelope.max_tilt);
  CHECK(load_ok("scenarios/hover-arm.yaml", NULL, 0, &sc) == 0);
  CHECK(!sc.envelope.set && isinf(sc.envelope.max_tilt) && sc.arm_speed == 1);
}

static void test_string(void)
{
  static hx_scenario sc;
  char err[ERRLEN];
  const char *t1 = "base: x.yaml\nname: a\n";
  CHECK(hx_scenario_load_string(t1, strlen(t1), "RunParams", &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "RunParams:1: base: not allowed in a scenario given as text (flatten it first)");
  const char *t2 = "";
  CHECK(hx_scenario_load_string(t2, 0, "RunParams", &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "RunParams:1: (root): expected a mapping, got an empty document");
  const char *t3 = "- 1\n- 2\n";
  CHECK(hx_scenario_load_string(t3, strlen(t3), "RunParams", &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "RunParams:1: (root): expected a mapping, got a sequence");
  // infinities only where allowed
  // a text over the loader's size limit is refused before it is parsed
  size_t big = (size_t)HX_YTEXT_MAX + 1;
  char *t4 = malloc(big + 1);
  if (t4) {
    memset(t4, '#', big);
    t4[big] = '\0';
    CHECK(hx_scenario_load_string(t4, big, "RunParams", &sc, err, sizeof(err)) == -1);
    CHECK_STR(err, "RunParams:0: (syntax): 262145 bytes, more than the limit of 262144 bytes");
    free(t4);
  }
  const char *inf_set[] = {"controller.yaw.u_min=-.inf", "controller.yaw.u_max=.inf"};
  CHECK(load_ok("scenarios/paper-table7.yaml", inf_set, 2, &sc) == 0);
  CHECK(sc.pid.loop[HX_LOOP_YAW].u_min == -INFINITY && sc.pid.loop[HX_LOOP_YAW].u_max == INFINITY);
  const char *inf_bad[] = {"plant.gravity=.inf"};
  CHECK(hx_scenario_load("scenarios/paper-table7.yaml", inf_bad, 1, &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "--set:1: plant.gravity: must be finite (got .inf)");
}

/* text that is not UTF-8 is refused with its line, before the YAML parser, which loops forever
 * on some of it (tests/fuzz/corpus/scenario/hang-directive-not-utf8); UTF-8 text loads */
static void test_not_utf8(void)
{
  static hx_scenario sc;
  char err[ERRLEN];
  const char *t1 = "%!\x9b\x97";
  CHECK(hx_scenario_load_string(t1, strlen(t1), "RunParams", &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "RunParams:1: (syntax): not UTF-8 text (byte 0x9b)");
  const char *t2 = "name: a\n%\xed\xa0\x80\n";   // a UTF-16 surrogate, not a code point
  CHECK(hx_scenario_load_string(t2, strlen(t2), "RunParams", &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "RunParams:2: (syntax): not UTF-8 text (byte 0xed)");
  const char *bad_set[] = {"description=caf\xe9"};
  CHECK(hx_scenario_load("scenarios/paper-table7.yaml", bad_set, 1, &sc, err, sizeof(err)) == -1);
  CHECK_STR(err, "--set:1: description: not UTF-8 text (byte 0xe9)");
  const char *good_set[] = {"description=caf\xc3\xa9 \xf0\x9f\x9a\x81"};
  CHECK(load_ok("scenarios/paper-table7.yaml", good_set, 1, &sc) == 0);
  CHECK_STR(sc.description, "caf\xc3\xa9 \xf0\x9f\x9a\x81");
}

/* a long quoted text with escapes flattens without losing a space where a line would fold
 * (tests/fuzz/corpus/scenario/flatten-fold-space) */
static void test_flatten_long_quoted(void)
{
  const char *sets[] = {"description=\"Figure 14\x14\x14\x14\x14\x14\x14\x14\x14\x14\x14\x14\x14\x14\x14"
                        "\x14\x14\x14\x14\x14\x14:  a 2deg pitch step (a change of u_p) at t = 10 s while the arm moves\""};
  check_round_trip("scenarios/paper-fig-14.yaml", sets, 1);
}

int main(void)
{
  test_speed_envelope();
  test_shipped();
  test_paper_table7();
  test_manipulator();
  test_workspace_magnitudes();
  test_bad();
  test_base_merge();
  test_set();
  test_hover_arm();
  test_string();
  test_cascade_section();
  test_not_utf8();
  test_flatten_long_quoted();
  return hx_check_done();
}
