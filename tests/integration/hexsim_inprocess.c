/* hexsim-inprocess: a whole scenario in one process (common/hx_cosim), for the
 * test that compares it with the distributed services byte for byte, until
 * `hexsim run --inprocess` exists.
 *
 * usage: hexsim-inprocess SCENARIO [--set KEY=VALUE]... [--out DIR] [--run-id ID]
 * Writes state.csv, arm.csv, command.csv and summary.json into DIR (default
 * "out") and prints the clock's final line. Exit status: 0 completed, 1 setup
 * error (bad option, scenario, directory), 2 the run failed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cosim.h"

#define MAX_SETS 64

/* the command line */
typedef struct {
  const char *scenario;          /* scenario file */
  const char *sets[MAX_SETS];    /* --set KEY=VALUE */
  int nsets;                     /* how many */
  const char *out;               /* output directory */
  const char *run_id;            /* run id for summary.json */
} opts;

/* parse argv; 0, or -1 after a message */
static int parse(opts *o, int argc, char **argv)
{
  memset(o, 0, sizeof(*o));
  o->out = "out";
  o->run_id = "inprocess";
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if ((!strcmp(a, "--set") || !strcmp(a, "--out") || !strcmp(a, "--run-id")) && i + 1 >= argc) {
      fprintf(stderr, "hexsim-inprocess: %s needs a value\n", a);
      return -1;
    }
    if (!strcmp(a, "--set") && o->nsets < MAX_SETS)
      o->sets[o->nsets++] = argv[++i];
    else if (!strcmp(a, "--out"))
      o->out = argv[++i];
    else if (!strcmp(a, "--run-id"))
      o->run_id = argv[++i];
    else if (a[0] != '-' && !o->scenario)
      o->scenario = a;
    else {
      fprintf(stderr, "hexsim-inprocess: unexpected argument \"%s\"\n"
              "usage: hexsim-inprocess SCENARIO [--set KEY=VALUE]... [--out DIR] [--run-id ID]\n", a);
      return -1;
    }
  }
  if (!o->scenario) {
    fprintf(stderr, "hexsim-inprocess: no scenario\n");
    return -1;
  }
  return 0;
}

int main(int argc, char **argv)
{
  static hx_scenario sc;
  char err[1024];
  hx_cosim_result r;
  opts o;
  if (parse(&o, argc, argv) < 0)
    return 1;
  if (hx_scenario_load(o.scenario, o.sets, o.nsets, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "hexsim-inprocess: %s\n", err);
    return 1;
  }
  if (hx_cosim_run(&sc, o.run_id, o.out, &r) < 0) {
    if (!r.started) {
      fprintf(stderr, "hexsim-inprocess: %s\n", r.reason);
      return 1;
    }
    printf("run %s aborted at step %lld: %s\n", o.run_id, (long long)r.steps, r.reason);
    return 2;
  }
  printf("run %s completed: %lld steps in %.3f s, %.1f steps/s, %.2f us/step\n", o.run_id,
         (long long)r.steps, r.wall_time, (double)r.steps / r.wall_time,
         1e6 * r.wall_time / (double)r.steps);
  return 0;
}
