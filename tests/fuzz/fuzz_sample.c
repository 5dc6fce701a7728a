/* fuzz_sample: libFuzzer target of sample validation (common/sim/hx_validate.c).
 *
 * Input: a kind byte and one sample's bytes (fuzz_sample.h), validated against FZ_SCENARIO the
 * way a service would. Checked on every input (an abort is a crash libFuzzer reports):
 *   - every verdict is a reason of hx_val_reason, and counting it moves the right counter;
 *   - an accepted sample has what its check promises (finite numbers, counts, limits, unit
 *     quaternion, symmetric inertia, the run id within its bytes);
 *   - an accepted command is safe to integrate: the plant takes it for one step from the hover
 *     trim and its state stays finite and passes hx_validate_vehicle;
 *   - an accepted arm motion is safe to integrate too: one plant step with it under the hover
 *     command either fails with a message (a counted fault) or leaves a finite state;
 *   - an accepted vehicle state gives a command that hx_validate_command accepts;
 *   - a step verdict is exactly the order the header defines.
 * The scenario is loaded once, at start-up (FZ_SCENARIO, relative to the working directory:
 * the project root), since each input must run in well under a millisecond.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_sample.h"
#include "hx_armsim.h"
#include "hx_ctl.h"
#include "hx_dyn.h"
#include "hx_plantsim.h"
#include "hx_validate.h"

#define FZ_ERRLEN 512

/* stop with a message: libFuzzer reports the abort with the input that caused it */
static void fz_fail(const char *what, const char *detail)
{
  fprintf(stderr, "fuzz_sample: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
  abort();
}

/* 1 if n numbers are all finite */
static int fz_finite(const double *v, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v[i])) {
      return 0;
    }
  }
  return 1;
}

/* the world, loaded on the first call; a setup failure is fatal */
static const fz_world *fz_get_world(void)
{
  static fz_world w;    // the one piece of state kept between inputs: read-only after this
  static int loaded;
  if (loaded) {
    return &w;
  }
  char err[FZ_ERRLEN];
  if (fz_world_load(&w, err, sizeof(err)) != 0) {
    fz_fail("cannot set up (run from the project root)", err);
  }
  loaded = 1;
  return &w;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  fz_get_world();
  return 0;
}

/* a verdict is a reason, and counting it adds one to its counter and nothing else */
static void fz_check_verdict(hx_val_reason r)
{
  if (r < HX_VAL_OK || r >= HX_VAL_N || strcmp(hx_val_reason_name(r), "unknown") == 0) {
    fz_fail("a verdict outside hx_val_reason", NULL);
  }
  hx_val_counts c;
  memset(&c, 0, sizeof(c));
  hx_val_count(&c, r);
  if (c.accepted != (r == HX_VAL_OK) || hx_val_rejected_total(&c) != (r != HX_VAL_OK) ||
      (r != HX_VAL_OK && c.rejected[r] != 1)) {
    fz_fail("a verdict counted wrong", hx_val_reason_name(r));
  }
}

/* the plant from the hover start, one step with cmd and the arm's motion m; rc of the step
 * (state in p, out) */
static int fz_plant_step(const fz_world *w, const hx_cmd_msg *cmd, const hx_arm_motion *m,
                         hx_plantsim *p, hx_plantsim_out *out, char *err)
{
  if (hx_plantsim_init(&w->sc, p, err, FZ_ERRLEN) < 0 ||
      hx_plantsim_start(&w->sc, p, &w->m0, out, err, FZ_ERRLEN) < 0) {
    fz_fail("the plant does not start", err);
  }
  hx_cmd_msg c = *cmd;
  c.step = 0;   // the step is the step check's business (hx_validate_step), not the command's
  err[0] = '\0';
  return hx_plantsim_step(&w->sc, p, &c, m, out, err, FZ_ERRLEN);
}

/* the plant's state after a step: finite, and what the controller would accept */
static void fz_check_plant_state(const fz_world *w, const hx_plantsim *p, const hx_plantsim_out *out)
{
  if (!fz_finite(p->x, (size_t)p->nx)) {
    fz_fail("the plant state is not finite", NULL);
  }
  if (out->send_state && hx_validate_vehicle(&w->sc, &out->state) != HX_VAL_OK) {
    fz_fail("the plant's state sample does not validate",
            hx_val_reason_name(hx_validate_vehicle(&w->sc, &out->state)));
  }
}

/* an accepted command: finite, the scenario's counts and limits, and integrable */
static void fz_command(const fz_world *w, const hx_cmd_msg *cmd)
{
  hx_val_reason r = hx_validate_command(&w->sc, cmd);
  fz_check_verdict(r);
  if (r != HX_VAL_OK) {
    return;
  }
  const hx_rotor_cfg *rc = &w->sc.plant.rotor;
  if (cmd->n_rotors != rc->n || cmd->hold_steps != hx_scenario_hold(&w->sc) ||
      !fz_finite(cmd->omega, HX_MAX_ROTORS) || !fz_finite(cmd->u, 4) || !isfinite(cmd->t)) {
    fz_fail("an accepted command with wrong counts or a non-finite number", NULL);
  }
  for (int i = 0; i < rc->n; i++) {
    if (!(cmd->omega[i] >= rc->omega_min && cmd->omega[i] <= rc->omega_max)) {
      fz_fail("an accepted command outside the rotor limits", NULL);
    }
  }
  hx_plantsim p;
  hx_plantsim_out out;
  char err[FZ_ERRLEN];
  if (fz_plant_step(w, cmd, &w->m0, &p, &out, err) != 0) {
    fz_fail("the plant refuses an accepted command", err);
  }
  fz_check_plant_state(w, &p, &out);
  hx_plantsim_free(&p);
}

/* an accepted arm motion: finite, within the joint limits, its mass properties valid; a plant
 * step with it fails cleanly or stays finite */
static void fz_motion(const fz_world *w, const hx_arm_motion *m)
{
  hx_val_reason r = hx_validate_motion(&w->sc, m);
  fz_check_verdict(r);
  if (r != HX_VAL_OK) {
    return;
  }
  hx_massprops mp;
  hx_arm_massprops(&w->sc.arm, m->q0, m->qd0, m->qdd0, &mp);
  if (!fz_finite(m->q0, HX_MAX_JOINTS) || !fz_finite(m->qdd1, HX_MAX_JOINTS) ||
      hx_validate_massprops(&mp) != HX_VAL_OK) {
    fz_fail("an accepted motion with a non-finite number or invalid mass properties", NULL);
  }
  hx_plantsim p;
  hx_plantsim_out out;
  char err[FZ_ERRLEN];
  if (fz_plant_step(w, &w->trim, m, &p, &out, err) == 0) {
    fz_check_plant_state(w, &p, &out);
  } else if (!err[0]) {
    fz_fail("a plant step failed without a message", NULL);
  }
  hx_plantsim_free(&p);
}

/* an accepted vehicle state: finite, unit quaternion, and the controller answers it with a
 * command that validates */
static void fz_vehicle(const fz_world *w, const hx_vehicle_msg *st)
{
  hx_val_reason r = hx_validate_vehicle(&w->sc, st);
  fz_check_verdict(r);
  if (r != HX_VAL_OK) {
    return;
  }
  double n2 = 0;
  for (int i = 0; i < 4; i++) {
    n2 += st->quat[i] * st->quat[i];
  }
  if (st->n_rotors != w->sc.plant.rotor.n || !fz_finite(st->pos_o, 3) || !fz_finite(st->euler, 3) ||
      !isfinite(st->altitude) || !(fabs(sqrt(n2) - 1) <= 1e-6)) {
    fz_fail("an accepted state with wrong counts, a non-finite number or no unit quaternion", NULL);
  }
  hx_cmd_msg cmd;
  hx_massprops mp;
  hx_vehicle_msg s = *st;
  char err[FZ_ERRLEN];
  s.step = 0;
  hx_armsim_massprops(&w->sc, 0, &mp);
  for (int i = 0; i < hx_ctl_count(); i++) {
    hx_ctl c;
    if (hx_ctl_open(&c, hx_ctl_at(i)->name, &w->sc, err, sizeof(err)) < 0)
      continue;
    if (hx_ctl_step(&c, &w->sc, &s, &mp, &cmd, err, sizeof(err)) == 0 &&
        hx_validate_command(&w->sc, &cmd) != HX_VAL_OK) {
      fz_fail("a controller answers an accepted state with a command that does not validate",
              hx_val_reason_name(hx_validate_command(&w->sc, &cmd)));
    }
    hx_ctl_close(&c);
  }
}

/* an accepted arm record: finite, the arm's joint count */
static void fz_arm(const fz_world *w, const hx_arm_msg *arm)
{
  hx_val_reason r = hx_validate_arm(&w->sc, arm);
  fz_check_verdict(r);
  if (r == HX_VAL_OK && (arm->n_joints != w->sc.arm.n_joints || !fz_finite(arm->q, HX_MAX_JOINTS) ||
                         !fz_finite(arm->force, 3) || !fz_finite(arm->moment, 3) ||
                         hx_validate_massprops(&arm->mp) != HX_VAL_OK)) {
    fz_fail("an accepted arm record with a wrong count or a non-finite number", NULL);
  }
}

/* a step verdict is the header's order: duplicate, stale, future, ok */
static void fz_step(const fz_step_triple *s)
{
  hx_val_reason r = hx_validate_step(s->step, s->expected, s->last_taken);
  fz_check_verdict(r);
  hx_val_reason want = s->step <= s->last_taken ? HX_VAL_DUPLICATE
                       : s->step < s->expected  ? HX_VAL_STALE
                       : s->step > s->expected  ? HX_VAL_FUTURE
                                                : HX_VAL_OK;
  if (r != want) {
    fz_fail("a step verdict out of order", hx_val_reason_name(r));
  }
}

/* run id bytes: accepted only when NUL-terminated within them and equal to the run's */
static void fz_run_id(const uint8_t *data, size_t size)
{
  // an exact-size copy, so that ASan catches a read past the sample's bytes
  char *got = malloc(size ? size : 1);
  if (!got) {
    return;
  }
  memcpy(got, data, size);
  hx_val_reason r = hx_validate_run_id(got, size, FZ_RUN_ID);
  fz_check_verdict(r);
  int same = memchr(got, 0, size) && strcmp(got, FZ_RUN_ID) == 0;
  if ((r == HX_VAL_OK) != same) {
    fz_fail("a run id verdict disagrees with the bytes", hx_val_reason_name(r));
  }
  free(got);
}

/* the bytes over a zeroed struct of n bytes */
static void fz_fill(void *dst, size_t n, const uint8_t *data, size_t size)
{
  memset(dst, 0, n);
  memcpy(dst, data, size < n ? size : n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1) {
    return 0;
  }
  const fz_world *w = fz_get_world();
  fz_kind kind = (fz_kind)(data[0] % FZ_KIND_N);
  data++;
  size--;
  union {
    hx_cmd_msg cmd;
    hx_vehicle_msg st;
    hx_arm_motion motion;
    hx_arm_msg arm;
    fz_step_triple step;
  } u;
  switch (kind) {
  case FZ_COMMAND:
    fz_fill(&u.cmd, sizeof(u.cmd), data, size);
    fz_command(w, &u.cmd);
    break;
  case FZ_VEHICLE:
    fz_fill(&u.st, sizeof(u.st), data, size);
    fz_vehicle(w, &u.st);
    break;
  case FZ_MOTION:
    fz_fill(&u.motion, sizeof(u.motion), data, size);
    fz_motion(w, &u.motion);
    break;
  case FZ_ARM:
    fz_fill(&u.arm, sizeof(u.arm), data, size);
    fz_arm(w, &u.arm);
    break;
  case FZ_STEP:
    fz_fill(&u.step, sizeof(u.step), data, size);
    fz_step(&u.step);
    break;
  default:
    fz_run_id(data, size);
    break;
  }
  return 0;
}
