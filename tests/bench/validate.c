/* bench/validate: what validating a sample costs (not a test; meson builds it, does not run it).
 *
 * Times hx_validate_command, hx_validate_vehicle and hx_validate_massprops on valid samples of
 * scenarios/hover-arm.yaml (the path every accepted sample takes: every check runs) and prints
 * ns per call. Run from the source root: build/tests/bench-validate [calls]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hx_armsim.h"
#include "hx_validate.h"

/* monotonic time, s */
static double bench_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
  static hx_scenario sc;
  char err[512];
  long n = argc > 1 ? atol(argv[1]) : 2000000;
  hx_cmd_msg c;
  hx_vehicle_msg v;
  hx_massprops mp;
  volatile int bad = 0;
  double t0, t1, t2, t3;
  if (n < 1 || hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "bench-validate: %s\n", n < 1 ? "calls must be >= 1" : err);
    return 1;
  }
  memset(&c, 0, sizeof(c));
  c.hold_steps = hx_scenario_hold(&sc);
  c.n_rotors = sc.plant.rotor.n;
  for (int i = 0; i < c.n_rotors; i++)
    c.omega[i] = 0.5 * sc.plant.rotor.omega_max;
  memset(&v, 0, sizeof(v));
  v.quat[0] = 1;
  v.n_rotors = sc.plant.rotor.n;
  hx_armsim_massprops(&sc, 100, &mp);
  t0 = bench_now();
  for (long i = 0; i < n; i++)
    bad += hx_validate_command(&sc, &c);
  t1 = bench_now();
  for (long i = 0; i < n; i++)
    bad += hx_validate_vehicle(&sc, &v);
  t2 = bench_now();
  for (long i = 0; i < n; i++)
    bad += hx_validate_massprops(&mp);
  t3 = bench_now();
  printf("%ld calls each: command %.1f ns, vehicle %.1f ns, massprops %.1f ns per call%s\n", n,
         1e9 * (t1 - t0) / (double)n, 1e9 * (t2 - t1) / (double)n, 1e9 * (t3 - t2) / (double)n,
         bad ? " (some rejected: the samples are wrong)" : "");
  return bad != 0;
}
