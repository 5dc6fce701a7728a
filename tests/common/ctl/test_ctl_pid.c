/* test_ctl_pid: the controller table's entry "pid" (common/ctl/hx_ctl_pid.c), through hx_ctl.
 *
 * - Each command holds for the scenario's controller period and answers the
 *   state of exactly the step it expects (k = 0, P, 2P, ...).
 * - Trimmed start (init.trim): with the vehicle at its references, the first
 *   command is the hover trim of step 0's mass properties (bumpless), which is
 *   computed here independently with hx_dyn_trim.
 * - A state of another step is refused with a message, and leaves the loops
 *   untouched.
 * - After the same start, a vehicle below its reference gets more thrust.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_check.h"
#include "hx_ctl.h"
#include "hx_dyn.h"

/* a state at step k, level at altitude h, nothing else */
static hx_vehicle_msg state_at(const hx_scenario *sc, int64_t k, double h)
{
  hx_vehicle_msg s;
  memset(&s, 0, sizeof(s));
  s.step = k;
  s.t = (double)k * sc->dt;
  s.altitude = h;
  s.quat[0] = 1;
  s.n_rotors = sc->plant.rotor.n;
  return s;
}

/* the first command at the references is the trim */
static void test_trim_start(const hx_scenario *sc)
{
  hx_ctl c;
  hx_cmd_msg cmd;
  hx_vehicle_msg s = state_at(sc, 0, 10.0);
  hx_massprops raw, mp;
  double u[4], omega[HX_MAX_ROTORS];
  char err[256];
  hx_armsim_massprops(sc, 0, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  CHECK(hx_dyn_trim(&sc->plant, &mp, u, omega) == 0);
  CHECK(hx_ctl_open(&c, "pid", sc, err, sizeof(err)) == 0);
  CHECK(c.hold == sc->ctrl_period);
  CHECK(hx_ctl_step(&c, sc, &s, &raw, &cmd, err, sizeof(err)) == 0);
  CHECK(cmd.step == 0 && cmd.hold_steps == sc->ctrl_period && cmd.n_rotors == sc->plant.rotor.n);
  for (int i = 0; i < 4; i++)
    CHECK_NEAR(cmd.u[i], u[i], 1e-9);
  for (int i = 0; i < sc->plant.rotor.n; i++)
    CHECK_NEAR(cmd.omega[i], omega[i], 1e-9);
  CHECK(cmd.clamped == 0);
  CHECK(c.next == sc->ctrl_period);
  hx_ctl_close(&c);
}

/* updates at 0, P, 2P; anything else is refused */
static void test_schedule(const hx_scenario *sc)
{
  hx_ctl c;
  hx_cmd_msg cmd;
  hx_massprops mp;
  char err[256] = "", before[4096];
  int p = hx_scenario_hold(sc);
  CHECK(hx_ctl_open(&c, "pid", sc, err, sizeof(err)) == 0);
  CHECK(c.entry->state_size <= sizeof(before));
  for (int64_t k = 0; k < 3 * p; k += p) {
    hx_vehicle_msg s = state_at(sc, k, 10.0 - 0.01 * (double)k);
    hx_armsim_massprops(sc, k, &mp);
    CHECK(hx_ctl_step(&c, sc, &s, &mp, &cmd, err, sizeof(err)) == 0);
    CHECK(cmd.step == k);
    CHECK(cmd.t == (double)k * sc->dt);
  }
  memcpy(before, c.state, c.entry->state_size);
  {
    hx_vehicle_msg s = state_at(sc, 3 * p + 1, 10.0);
    CHECK(hx_ctl_step(&c, sc, &s, &mp, &cmd, err, sizeof(err)) < 0);
    CHECK(strstr(err, "step") != NULL);
    CHECK(memcmp(before, c.state, c.entry->state_size) == 0);
    CHECK(c.next == 3 * p);
  }
  hx_ctl_close(&c);
}

/* after the same trimmed start, a lower altitude asks for more thrust */
static void test_direction(const hx_scenario *sc)
{
  hx_ctl a, b;
  hx_cmd_msg ca, cb;
  hx_massprops mp;
  char err[256];
  int p = hx_scenario_hold(sc);
  hx_vehicle_msg s0 = state_at(sc, 0, 10.0), on = state_at(sc, p, 10.0), below = state_at(sc, p, 9.0);
  hx_armsim_massprops(sc, 0, &mp);
  CHECK(hx_ctl_open(&a, "pid", sc, err, sizeof(err)) == 0);
  CHECK(hx_ctl_open(&b, "pid", sc, err, sizeof(err)) == 0);
  CHECK(hx_ctl_step(&a, sc, &s0, &mp, &ca, err, sizeof(err)) == 0);
  CHECK(hx_ctl_step(&b, sc, &s0, &mp, &cb, err, sizeof(err)) == 0);
  CHECK(hx_ctl_step(&a, sc, &on, &mp, &ca, err, sizeof(err)) == 0);
  CHECK(hx_ctl_step(&b, sc, &below, &mp, &cb, err, sizeof(err)) == 0);
  CHECK(cb.u[0] > ca.u[0]);
  hx_ctl_close(&a);
  hx_ctl_close(&b);
}

int main(void)
{
  static hx_scenario sc;
  char err[512];
  if (hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  test_trim_start(&sc);
  test_schedule(&sc);
  test_direction(&sc);
  return hx_check_done();
}
