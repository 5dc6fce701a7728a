/* test_coupling: the arm's coupling is as accurate as the integrator.
 *
 * arm-hard.yaml (a 12 kg load swung fast on tilted axes, full inertias) and hover-arm.yaml
 * (the arm sweeping its workspace), each under the scenario's PID loops, are run for 10 s
 * with the base step dt = 1 ms, dt/2, dt/4 and a fine reference at dt/32, the controller's period
 * and the log's kept the same in seconds, so that every run integrates the same
 * continuous-time system (the rotor commands change at the same instants, the joints follow
 * the same trajectories) and only the step differs. The error of a run is the largest
 * distance of the airframe's origin O from the reference's over the rows logged every 10 ms.
 * - RK4 in one sub-step per base step, exact arm hold: fourth order, so the error falls at
 *   least 12x per halving of dt (a first-order coupling gives 2x, whatever the integrator);
 *   checked on arm-hard at dt/2 and dt/4, on hover-arm at dt/2 (by dt/4 it is at round-off).
 * - CVODE at rtol 1e-10 (atol 1e-12), exact hold, dt = 1 ms: within 1e-6 m of the reference
 *   on hover-arm (printed for arm-hard, whose tumbling brings the global error of that
 *   tolerance close to the limit: 8e-7 m; it shrinks with the tolerance).
 * The same runs under the lower-order holds (zoh, foh) are printed for comparison, not checked.
 * HX_COUPLING_HOLD=zoh (or foh) in the environment runs the checks on that hold instead, to
 * see them fail for a first-order coupling.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_check.h"
#include "hx_ctl.h"
#include "hx_math.h"
#include "hx_plantsim.h"

#define DURATION 10.0          /* s */
#define ROW_DT 0.01            /* s, between compared rows */
#define MAX_ROWS 1001          /* rows over DURATION, both ends */
#define FINE 32                /* the reference's divisor of dt */

/* O's position (W, m) and the attitude (quaternion) at each compared row */
typedef struct {
  int n;                       /* rows */
  double p_o[MAX_ROWS][3];     /* m */
  double q[MAX_ROWS][4];       /* body to world */
} track;

/* run scenario `path` with dt / div under integrator `kind` and arm hold `hold` into tr; 0 or -1 */
static int run(const char *path, int div, const char *kind, const char *hold, track *tr)
{
  static hx_scenario sc;
  hx_plantsim p;
  hx_ctl c;
  hx_massprops mp;
  hx_plantsim_out out;
  hx_vehicle_msg to_ctl;
  hx_cmd_msg cmd;
  hx_arm_motion m;
  char sets[8][64], err[512];
  const char *setp[8];
  int ns = 0;
  snprintf(sets[ns++], 64, "run.duration=%g", DURATION);
  snprintf(sets[ns++], 64, "run.dt=%.17g", 1e-3 / div);
  snprintf(sets[ns++], 64, "run.log_every=%d", 10 * div);
  snprintf(sets[ns++], 64, "controller.period=%d", 50 * div);
  snprintf(sets[ns++], 64, "integrator.kind=%s", kind);
  snprintf(sets[ns++], 64, "plant.arm_hold=%s", hold);
  for (int i = 0; i < ns; i++)
    setp[i] = sets[i];
  if (hx_scenario_load(path, setp, ns, &sc, err, sizeof(err)) < 0 ||
      hx_plantsim_init(&sc, &p, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return -1;
  }
  memset(tr, 0, sizeof(*tr));
  hx_armsim_motion(&sc, 0, &m);
  if (hx_ctl_open(&c, "pid", &sc, err, sizeof(err)) < 0) {
    hx_plantsim_free(&p);
    goto fail_open;
  }
  if (hx_plantsim_start(&sc, &p, &m, &out, err, sizeof(err)) < 0)
    goto fail;
  to_ctl = out.state;
  for (int64_t k = 0; k < sc.steps; k++) {
    hx_armsim_massprops(&sc, k, &mp);
    if (hx_plantsim_needs_command(&p) && hx_ctl_step(&c, &sc, &to_ctl, &mp, &cmd, err, sizeof(err)) < 0)
      goto fail;
    hx_armsim_motion(&sc, k, &m);
    if (hx_plantsim_step(&sc, &p, &cmd, &m, &out, err, sizeof(err)) < 0)
      goto fail;
    if (out.send_state)
      to_ctl = out.state;
    for (int i = 0; i < out.n_records && tr->n < MAX_ROWS; i++) {
      memcpy(tr->p_o[tr->n], out.record[i].state.pos_o, sizeof(tr->p_o[0]));
      memcpy(tr->q[tr->n], out.record[i].state.quat, sizeof(tr->q[0]));
      tr->n++;
    }
  }
  hx_plantsim_free(&p);
  hx_ctl_close(&c);
  return 0;
fail:
  hx_plantsim_free(&p);
  hx_ctl_close(&c);
fail_open:
  fprintf(stderr, "%s\n", err);
  CHECK(0);
  return -1;
}

/* angle (rad) between two attitudes: from the vector part of a^-1 b, which keeps its digits
 * for small angles (an arc cosine of the dot product would lose half of them) */
static double quat_angle(const double a[4], const double b[4])
{
  double ai[4] = {a[0], -a[1], -a[2], -a[3]}, r[4];
  hx_q_mul(r, ai, b);
  return 2 * atan2(sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]), fabs(r[0]));
}

/* largest distance of O (m) and attitude difference (rad) of a from the reference over the rows */
static void error_of(const track *a, const track *ref, double *pos, double *att)
{
  *pos = *att = 0;
  CHECK(a->n == ref->n && a->n == MAX_ROWS);
  for (int i = 0; i < a->n && i < ref->n; i++) {
    double d[3];
    hx_v3_sub(d, a->p_o[i], ref->p_o[i]);
    *pos = fmax(*pos, hx_v3_norm(d));
    *att = fmax(*att, quat_angle(a->q[i], ref->q[i]));
  }
}

static track ref, runs[3];

/* errors of `hold` under RK4 at dt, dt/2, dt/4 against the reference: printed, into e[3] */
static void rk4_table(const char *path, const char *hold, double e[3])
{
  double att[3];
  for (int i = 0; i < 3; i++) {
    e[i] = att[i] = NAN;
    if (run(path, 1 << i, "rk4", hold, &runs[i]) < 0)
      return;
    error_of(&runs[i], &ref, &e[i], &att[i]);
  }
  printf("%s, RK4, arm_hold %-5s: max |O - O_ref| over 10 s: dt %.3e m, dt/2 %.3e m (x%.1f), "
         "dt/4 %.3e m (x%.1f); attitude %.2e, %.2e, %.2e rad\n", path, hold, e[0], e[1],
         e[0] / e[1], e[2], e[1] / e[2], att[0], att[1], att[2]);
}

/* CVODE (the scenario's tolerances) at dt against the reference; the error of O, m */
static double cvode_error(const char *path, const char *hold)
{
  double pos = NAN, att = NAN;
  if (run(path, 1, "cvode", hold, &runs[0]) == 0)
    error_of(&runs[0], &ref, &pos, &att);
  printf("%s, CVODE (rtol 1e-10, atol 1e-12), arm_hold %s, dt 1 ms: max |O - O_ref| %.3e m, "
         "attitude %.2e rad\n", path, hold, pos, att);
  return pos;
}

int main(void)
{
  const char *hold = getenv("HX_COUPLING_HOLD") ? getenv("HX_COUPLING_HOLD") : "exact";
  const char *hard = "scenarios/arm-hard.yaml", *hover = "scenarios/hover-arm.yaml";
  double e[3], ez[3];

  /* the fast, heavy arm: errors well above round-off down to dt/4 */
  if (run(hard, FINE, "rk4", "exact", &ref) == 0) {
    rk4_table(hard, hold, e);
    CHECK(e[0] / e[1] >= 12);
    CHECK(e[1] / e[2] >= 12);
    CHECK(e[2] > 1e-11);
    cvode_error(hard, hold);
    if (strcmp(hold, "exact") == 0) {
      rk4_table(hard, "zoh", ez);
      rk4_table(hard, "foh", ez);
    }
  }

  /* the shipped default: CVODE at its own tolerances (RK4 is at round-off by dt/4 here) */
  if (run(hover, FINE, "rk4", "exact", &ref) == 0) {
    rk4_table(hover, hold, e);
    CHECK(e[0] / e[1] >= 12);
    CHECK(cvode_error(hover, hold) <= 1e-6);
  }
  return hx_check_done();
}
