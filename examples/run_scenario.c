/* run_scenario: run a scenario in process through libhexsim and print a few of its figures.
 *
 *   cc run_scenario.c $(pkg-config --cflags --libs hexsim) -o run_scenario
 *   ./run_scenario SCENARIO OUT_DIR [KEY=VALUE]...
 */
#include <hexsim.h>
#include <stdio.h>

int main(int argc, char **argv)
{
  char err[1024];
  double steps, max_err;
  if (argc < 3) {
    fprintf(stderr, "usage: %s SCENARIO OUT_DIR [KEY=VALUE]...\n", argv[0]);
    return 2;
  }
  hexsim_sim *sim = hexsim_open(argv[1], err, sizeof err);
  if (!sim) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  for (int i = 3; i < argc; i++)
    if (hexsim_set(sim, argv[i]) != 0) {
      fprintf(stderr, "%s\n", hexsim_error(sim));
      hexsim_close(sim);
      return 1;
    }
  int rc = hexsim_run(sim, argv[2], "c-example");
  if (rc < 0 || hexsim_summary_number(sim, "/steps", &steps) != 0 ||
      hexsim_summary_number(sim, "/metrics/altitude/max_abs_error", &max_err) != 0) {
    fprintf(stderr, "run failed: %s\n", hexsim_error(sim));
    hexsim_close(sim);
    return 1;
  }
  printf("hexsim %s: %s after %.0f steps; altitude max |error| %.4g m\n", hexsim_version(),
         rc == 0 ? "completed" : "aborted", steps, max_err);
  hexsim_close(sim);
  return rc == 0 ? 0 : 1;
}
