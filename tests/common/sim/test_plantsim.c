/* test_plantsim: the plant participant's step functions.
 *
 * - Start: the state at t_0 goes to the controller, O at the scenario's
 *   initial position, no record yet (the record of step 0 holds the command
 *   over step 0, not known before it).
 * - Which samples each step makes, over a 25-step run with the controller
 *   every 5 steps and a log row every 10: the state for the controller exactly
 *   where a command runs out (5, 10, 15, 20), a record at 0, 10, 20 holding
 *   the state at t_k and the command in force, and the final record 25
 *   without a command; the record's state is bit for bit the one the
 *   controller got for the same step.
 * - Hover: at the trim, with the arm held still (manipulator.yaml), the
 *   vehicle does not move: altitude and attitude stay put to round-off.
 * - Bad commands are refused with a message: none where one is due, one
 *   starting at another step, another number of rotors, no hold.
 * - Two plants fed the same inputs give the same bits.
 * - The logged O is p_c - R c with the CG at the same instant, under every arm hold.
 * - Preparing a step (hx_plantsim_prepare, as the plant does while it waits for the command)
 *   leaves every bit as it is and takes the arm's mass properties off the step: under RK4 the
 *   step evaluates none of them (2 per step without it); under CVODE only those of the state
 *   at the step's end.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_check.h"
#include "hx_dyn.h"
#include "hx_math.h"
#include "hx_plantsim.h"

#define ERRLEN 256

/* load a shipped scenario with settings, or fail the test */
static int load(const char *path, const char *const *sets, int n, hx_scenario *sc)
{
  char err[512];
  if (hx_scenario_load(path, sets, n, sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return -1;
  }
  return 0;
}

/* the hover-trim command of step 0's mass properties, starting at k and held for `hold` steps */
static hx_cmd_msg trim_cmd(const hx_scenario *sc, int64_t k, int hold)
{
  hx_cmd_msg c;
  hx_massprops raw, mp;
  memset(&c, 0, sizeof(c));
  hx_armsim_massprops(sc, 0, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  CHECK(hx_dyn_trim(&sc->plant, &mp, c.u, c.omega) == 0);
  c.step = k;
  c.t = (double)k * sc->dt;
  c.hold_steps = hold;
  c.n_rotors = sc->plant.rotor.n;
  return c;
}

/* start the plant with step 0's motion; 0 or -1 */
static int start(const hx_scenario *sc, hx_plantsim *p, hx_plantsim_out *out)
{
  char err[ERRLEN];
  hx_arm_motion m0;
  if (hx_plantsim_init(sc, p, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return -1;
  }
  hx_armsim_motion(sc, 0, &m0);
  CHECK(hx_plantsim_start(sc, p, &m0, out, err, sizeof(err)) == 0);
  return 0;
}

/* one step k with its own motion and, where due, a trim command of hold `hold` */
static int step(const hx_scenario *sc, hx_plantsim *p, int hold, hx_plantsim_out *out)
{
  char err[ERRLEN];
  hx_arm_motion m;
  hx_cmd_msg c = trim_cmd(sc, p->next, hold);
  int r;
  hx_armsim_motion(sc, p->next, &m);
  r = hx_plantsim_step(sc, p, &c, &m, out, err, sizeof(err));
  if (r < 0)
    fprintf(stderr, "%s\n", err);
  return r;
}

/* the start's outputs */
static void test_start(const hx_scenario *sc)
{
  hx_plantsim p;
  hx_plantsim_out out;
  if (start(sc, &p, &out) < 0)
    return;
  CHECK(out.send_state == 1);
  CHECK(out.n_records == 0);
  CHECK(out.state.step == 0 && out.state.t == 0);
  CHECK_NEAR(out.state.altitude, -sc->init_pos[2], 1e-12);
  CHECK(out.state.n_rotors == sc->plant.rotor.n);
  CHECK(hx_plantsim_needs_command(&p));
  hx_plantsim_free(&p);
}

/* which samples each step of a 25-step run makes (controller every 5, log every 10) */
static void test_schedule(void)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.025", "controller.period=5", "run.log_every=10"};
  hx_plantsim p;
  hx_plantsim_out out;
  hx_vehicle_msg sent[32];
  int n_sent = 0, n_rec = 0;
  int64_t rec_steps[8];
  if (load("scenarios/hover-arm.yaml", sets, 3, &sc) < 0 || start(&sc, &p, &out) < 0)
    return;
  CHECK(sc.steps == 25);
  sent[n_sent++] = out.state;
  for (int64_t k = 0; k < 25; k++) {
    CHECK(hx_plantsim_needs_command(&p) == (k % 5 == 0));
    if (step(&sc, &p, 5, &out) < 0) {
      CHECK(0);
      break;
    }
    CHECK(out.send_state == ((k + 1) % 5 == 0 && k + 1 < 25));
    if (out.send_state) {
      CHECK(out.state.step == k + 1);
      sent[n_sent++] = out.state;
    }
    for (int i = 0; i < out.n_records; i++) {
      const hx_plant_record *r = &out.record[i];
      rec_steps[n_rec < 8 ? n_rec : 7] = r->step;
      n_rec++;
      CHECK(r->state.step == r->step);
      CHECK(r->has_command == (r->step < 25));
      if (r->has_command)
        CHECK(r->command.step == r->step - r->step % 5 && r->command.hold_steps == 5);
      /* the controller got the state of every record's step (0, 10, 20), bit for bit */
      for (int j = 0; j < n_sent; j++)
        if (sent[j].step == r->step)
          CHECK(memcmp(&sent[j], &r->state, sizeof(sent[j])) == 0);
    }
  }
  CHECK(n_sent == 5);
  CHECK(n_rec == 4);
  CHECK(rec_steps[0] == 0 && rec_steps[1] == 10 && rec_steps[2] == 20 && rec_steps[3] == 25);
  CHECK(p.next == 25);
  {
    char err[ERRLEN];
    hx_arm_motion m;
    hx_armsim_motion(&sc, 24, &m);
    CHECK(hx_plantsim_step(&sc, &p, NULL, &m, &out, err, sizeof(err)) < 0);
  }
  hx_plantsim_free(&p);
}

/* at the trim with the arm held still the vehicle stays put */
static void test_hover(void)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.2"};
  hx_plantsim p;
  hx_plantsim_out out;
  hx_vehicle_msg last;
  if (load("scenarios/manipulator.yaml", sets, 1, &sc) < 0 || start(&sc, &p, &out) < 0)
    return;
  last = out.state;
  for (int64_t k = 0; k < sc.steps; k++) {
    if (step(&sc, &p, 1000, &out) < 0) {
      CHECK(0);
      break;
    }
    for (int i = 0; i < out.n_records; i++)
      last = out.record[i].state;
  }
  CHECK(last.step == sc.steps);
  CHECK_NEAR(last.altitude, 10.0, 1e-6);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(last.euler[i], 0, 1e-6);
    CHECK_NEAR(last.rates[i], 0, 1e-6);
  }
  CHECK(last.integ_failures == 0);
  hx_plantsim_free(&p);
}

/* bad commands are refused and leave the plant where it was */
static void test_bad_commands(const hx_scenario *sc)
{
  hx_plantsim p;
  hx_plantsim_out out;
  hx_arm_motion mp;
  hx_cmd_msg c;
  char err[ERRLEN];
  if (start(sc, &p, &out) < 0)
    return;
  hx_armsim_motion(sc, 0, &mp);
  CHECK(hx_plantsim_step(sc, &p, NULL, &mp, &out, err, sizeof(err)) < 0);
  CHECK(strstr(err, "needs a command") != NULL);
  c = trim_cmd(sc, 1, 10);
  CHECK(hx_plantsim_step(sc, &p, &c, &mp, &out, err, sizeof(err)) < 0);
  c = trim_cmd(sc, 0, 10);
  c.n_rotors = sc->plant.rotor.n - 1;
  CHECK(hx_plantsim_step(sc, &p, &c, &mp, &out, err, sizeof(err)) < 0);
  CHECK(strstr(err, "rotors") != NULL);
  c = trim_cmd(sc, 0, 0);
  CHECK(hx_plantsim_step(sc, &p, &c, &mp, &out, err, sizeof(err)) < 0);
  CHECK(p.next == 0);
  c = trim_cmd(sc, 0, 10);
  CHECK(hx_plantsim_step(sc, &p, &c, &mp, &out, err, sizeof(err)) == 0);
  CHECK(p.next == 1);
  hx_plantsim_free(&p);
}

/* two plants, same inputs, same bits */
static void test_deterministic(const hx_scenario *sc)
{
  hx_plantsim a, b;
  hx_plantsim_out oa, ob;
  if (start(sc, &a, &oa) < 0 || start(sc, &b, &ob) < 0)
    return;
  for (int k = 0; k < 120; k++) {
    CHECK(step(sc, &a, 7, &oa) == 0 && step(sc, &b, 7, &ob) == 0);
    CHECK(memcmp(a.x, b.x, sizeof(a.x)) == 0);
    CHECK(oa.send_state == ob.send_state && oa.n_records == ob.n_records);
    for (int i = 0; i < oa.n_records; i++)
      CHECK(memcmp(&oa.record[i], &ob.record[i], sizeof(oa.record[i])) == 0);
  }
  hx_plantsim_free(&a);
  hx_plantsim_free(&b);
}

/* the logged O is consistent with the CG at the same instant: p_O = p_c - R c(t_k), with c the
 * arm's at t_k itself, under every hold (zoh and foh used to place O from the held CG of the
 * step before: 0.4 mm off on hover-arm under zoh) */
static void test_o_at_cg(void)
{
  static const char *const holds[] = {"exact", "zoh", "foh"};
  for (int h = 0; h < 3; h++) {
    static hx_scenario sc;
    char set[64];
    const char *sets[2] = {"run.duration=2", set};
    hx_plantsim p;
    hx_plantsim_out out;
    double worst = 0, moved = 0;
    snprintf(set, sizeof(set), "plant.arm_hold=%s", holds[h]);
    if (load("scenarios/hover-arm.yaml", sets, 2, &sc) < 0 || start(&sc, &p, &out) < 0)
      return;
    for (int64_t k = 0; k < sc.steps; k++) {
      if (step(&sc, &p, 10000, &out) < 0) {
        CHECK(0);
        break;
      }
      for (int i = 0; i < out.n_records; i++) {
        const hx_vehicle_msg *st = &out.record[i].state;
        hx_massprops mp;
        double R[9], rc[3], po[3], d[3];
        hx_armsim_massprops(&sc, st->step, &mp);
        hx_q_to_m3(R, st->quat);
        hx_m3_mulv(rc, R, mp.c);
        hx_v3_sub(po, st->pos_c, rc);
        hx_v3_sub(d, po, st->pos_o);
        worst = fmax(worst, hx_v3_norm(d));
        hx_v3_sub(d, st->pos_c, po);
        moved = fmax(moved, hx_v3_norm(d));
      }
    }
    printf("arm_hold %s: logged O off p_c - R c(t_k) by at most %.2e m\n", holds[h], worst);
    CHECK(worst < 1e-12);
    CHECK(moved > 0.05);
    hx_plantsim_free(&p);
  }
}

/* two plants with the controller at every step, b prepared before each step as the service
 * does; arm evaluations of b's steps themselves, and of a's, per step */
static void prepared_run(const char *kind, double *evals_a, double *evals_b, int *same)
{
  static hx_scenario sc;
  char set[64];
  const char *sets[2] = {"run.duration=0.3", set};
  hx_plantsim a, b;
  hx_plantsim_out oa, ob;
  long in_a = 0, in_b = 0;
  *same = 1;
  snprintf(set, sizeof(set), "integrator.kind=%s", kind);
  if (load("scenarios/hover-arm.yaml", sets, 2, &sc) < 0 || start(&sc, &a, &oa) < 0 ||
      start(&sc, &b, &ob) < 0)
    return;
  for (int64_t k = 0; k < sc.steps; k++) {
    hx_arm_motion m;
    hx_armsim_motion(&sc, k, &m);
    hx_plantsim_prepare(&sc, &b, &m);
    long a0 = hx_integ_get_stats(a.ig)->arm_evals, b0 = hx_integ_get_stats(b.ig)->arm_evals;
    if (step(&sc, &a, 1, &oa) < 0 || step(&sc, &b, 1, &ob) < 0) {
      CHECK(0);
      break;
    }
    in_a += hx_integ_get_stats(a.ig)->arm_evals - a0;
    in_b += hx_integ_get_stats(b.ig)->arm_evals - b0;
    *same &= memcmp(a.x, b.x, sizeof(a.x)) == 0 && oa.send_state == ob.send_state &&
             memcmp(&oa.state, &ob.state, sizeof(oa.state)) == 0 && oa.n_records == ob.n_records;
    for (int i = 0; i < oa.n_records; i++)
      *same &= memcmp(&oa.record[i], &ob.record[i], sizeof(oa.record[i])) == 0;
  }
  *evals_a = (double)in_a / (double)sc.steps;
  *evals_b = (double)in_b / (double)sc.steps;
  hx_plantsim_free(&a);
  hx_plantsim_free(&b);
}

/* a prepared step gives the same bits and, under RK4, evaluates no mass properties itself */
static void test_prepare(void)
{
  double ea, eb;
  int same;
  prepared_run("rk4", &ea, &eb, &same);
  printf("rk4: arm evaluations per step %.3f, prepared %.3f\n", ea, eb);
  CHECK(same);
  /* mid-point and end; now and then the start or the state's time differs from the last
   * step's end in the last bit, which is one more */
  CHECK(ea >= 2.0 && ea < 2.2);
  CHECK(eb == 0);
  prepared_run("cvode", &ea, &eb, &same);
  printf("cvode: arm evaluations per step %.3f, prepared %.3f\n", ea, eb);
  CHECK(same);
  CHECK(eb <= ea);   /* only the state's time is evaluated ahead: CVODE picks its own */
}

int main(void)
{
  static hx_scenario sc;
  if (load("scenarios/hover-arm.yaml", NULL, 0, &sc) < 0)
    return hx_check_done();
  test_start(&sc);
  test_schedule();
  test_hover();
  test_bad_commands(&sc);
  test_deterministic(&sc);
  test_o_at_cg();
  test_prepare();
  return hx_check_done();
}
