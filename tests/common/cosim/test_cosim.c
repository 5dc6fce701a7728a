/* test_cosim: a whole run in one process.
 *
 * - A short hover-arm run completes, and its files have one row per logged
 *   step (state.csv: 0..N, arm.csv and command.csv: 0..N-1).
 * - Two runs of the same scenario give byte-identical CSVs (the runner has no
 *   source of variation but the scenario). Byte identity with the distributed
 *   services is checked by tests/integration/inprocess-identical.sh.
 * - A run whose start fails (no hover trim within rotor limits set too low)
 *   returns -1 with the reason, and its summary.json says "aborted".
 * - The scenario's controller.name chooses the controller: cascade's commands
 *   are not pid's; an unknown name is a setup error that writes nothing.
 * - Every sample passed is validated as the services do: a controller whose
 *   command at its second update is not finite (or above omega_max) ends the
 *   run there, "plant: step P: no valid ActuatorCommand (1 rejected: 1
 *   nonfinite)", counted in summary.json's "rejected" under the plant.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hx_check.h"
#include "hx_cosim.h"

/* a fresh scratch directory under $TMPDIR (or /tmp) into buf; 0 or -1 */
static int scratch_dir(char *buf, size_t len, const char *tag)
{
  const char *tmp = getenv("TMPDIR");
  snprintf(buf, len, "%s/hx-test-%s.XXXXXX", tmp && *tmp ? tmp : "/tmp", tag);
  return mkdtemp(buf) ? 0 : -1;
}

/* the whole of dir/name into a malloc'd buffer (NUL-terminated), its length in *len */
static char *slurp(const char *dir, const char *name, size_t *len)
{
  char path[700];
  FILE *f;
  char *buf;
  long n;
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  if (!(f = fopen(path, "rb")))
    return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  rewind(f);
  buf = malloc((size_t)n + 1);
  *len = fread(buf, 1, (size_t)n, f);
  buf[*len] = 0;
  fclose(f);
  return buf;
}

/* lines in a text */
static long lines(const char *s)
{
  long n = 0;
  for (; *s; s++)
    n += *s == '\n';
  return n;
}

/* remove the files of a run and its directory */
static void remove_run(const char *dir)
{
  char path[700];
  for (const char *n = "state.csv\0arm.csv\0command.csv\0summary.json\0"; *n; n += strlen(n) + 1) {
    snprintf(path, sizeof(path), "%s/%s", dir, n);
    unlink(path);
  }
  rmdir(dir);
}

/* load hover-arm with settings, or fail the test */
static int load(const char *const *sets, int n, hx_scenario *sc)
{
  char err[512];
  if (hx_scenario_load("scenarios/hover-arm.yaml", sets, n, sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    CHECK(0);
    return -1;
  }
  return 0;
}

/* two runs: complete, the right rows, identical bytes */
static void test_runs(void)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.305", "run.log_every=10"};
  static const char *const files[] = {"state.csv", "arm.csv", "command.csv"};
  char a[512], b[512];
  hx_cosim_result ra, rb;
  if (load(sets, 2, &sc) < 0 || scratch_dir(a, sizeof(a), "cosim") < 0 ||
      scratch_dir(b, sizeof(b), "cosim") < 0) {
    CHECK(0);
    return;
  }
  CHECK(hx_cosim_run(&sc, "one", a, &ra) == 0);
  CHECK(hx_cosim_run(&sc, "two", b, &rb) == 0);
  CHECK(ra.completed && ra.steps == 305 && ra.reason[0] == 0);
  for (int i = 0; i < 3; i++) {
    size_t na = 0, nb = 0;
    char *ta = slurp(a, files[i], &na), *tb = slurp(b, files[i], &nb);
    CHECK(ta && tb && na == nb && na > 0 && memcmp(ta, tb, na) == 0);
    /* header + rows 0, 10, ..., 300 (state.csv: the final state 305 is not a multiple of 10) */
    CHECK(ta && lines(ta) == 1 + 31);
    free(ta);
    free(tb);
  }
  remove_run(a);
  remove_run(b);
}

/* a start that cannot trim: -1, the reason, an "aborted" summary */
static void test_abort(void)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.1", "plant.rotors.omega_max=60"};
  char dir[512];
  size_t n = 0;
  char *sum;
  hx_cosim_result r;
  if (load(sets, 2, &sc) < 0 || scratch_dir(dir, sizeof(dir), "cosim-abort") < 0) {
    CHECK(0);
    return;
  }
  CHECK(hx_cosim_run(&sc, NULL, dir, &r) < 0);
  CHECK(!r.completed && r.steps == 0);
  CHECK(strstr(r.reason, "trim") != NULL);
  sum = slurp(dir, "summary.json", &n);
  CHECK(sum && strstr(sum, "\"status\": \"aborted\"") && strstr(sum, "trim"));
  /* the same "rejected" keys as a distributed run's, nothing counted */
  CHECK(sum && strstr(sum, "    \"plant\": {\"nonfinite\": 0, \"range\": 0, \"run_id\": 0, \"duplicate\": 0, "
                           "\"stale\": 0, \"future\": 0, \"source\": 0, \"total\": 0},\n"));
  CHECK(sum && strstr(sum, "\"controller\": {") && strstr(sum, "\"clock\": {\"nonfinite\": 0"));
  free(sum);
  remove_run(dir);
}

/* the controller named runs: cascade's command.csv is not pid's; an unknown one starts nothing */
static void test_controller(void)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.2"};
  char a[512], b[512];
  size_t na = 0, nb = 0;
  char *ta, *tb;
  hx_cosim_result r;
  if (load(sets, 1, &sc) < 0 || scratch_dir(a, sizeof(a), "cosim-pid") < 0 ||
      scratch_dir(b, sizeof(b), "cosim-cascade") < 0) {
    CHECK(0);
    return;
  }
  CHECK(hx_cosim_run(&sc, NULL, a, &r) == 0);
  snprintf(sc.controller, sizeof(sc.controller), "cascade");
  CHECK(hx_cosim_run(&sc, NULL, b, &r) == 0);
  ta = slurp(a, "command.csv", &na);
  tb = slurp(b, "command.csv", &nb);
  CHECK(ta && tb && na > 0 && nb > 0 && (na != nb || memcmp(ta, tb, na) != 0));
  free(ta);
  free(tb);
  remove_run(a);
  remove_run(b);
  snprintf(sc.controller, sizeof(sc.controller), "nope");
  snprintf(a + strlen(a), sizeof(a) - strlen(a), "-none");
  CHECK(hx_cosim_run(&sc, NULL, a, &r) < 0);
  CHECK(!r.started && strstr(r.reason, "unknown controller 'nope' (known: pid,") != NULL);
  CHECK(access(a, F_OK) != 0);
}

/* the rotor speed the bad law gives, rad/s: set by each test before its run */
static double bad_speed;

/* a law that answers its second update with a bad rotor speed (the first is the template's) */
static int bad_step(const hx_scenario *sc, void *state, const hx_vehicle_msg *s,
                    const hx_massprops *mp, hx_cmd_msg *cmd, char *err, size_t errlen)
{
  const double *bad = state;
  if (hx_ctl_template.step(sc, (char *)state + sizeof(double), s, mp, cmd, err, errlen) < 0)
    return -1;
  if (s->step > 0)
    cmd->omega[1] = *bad;
  return 0;
}

/* its state: the bad speed, then the template's */
static int bad_init(const hx_scenario *sc, void *state, char *err, size_t errlen)
{
  *(double *)state = bad_speed;
  return hx_ctl_template.init(sc, (char *)state + sizeof(double), err, errlen);
}

/* a rejected command ends the run at its step, counted under the plant with its reason */
static void test_rejected(double bad, const char *reason, const char *count)
{
  static hx_scenario sc;
  static const char *const sets[] = {"run.duration=0.3"};
  /* the state: the bad speed, then the template's */
  const hx_ctl_entry entry = {"bad", "a bad law", sizeof(double) + hx_ctl_template.state_size,
                              bad_init, bad_step, NULL};
  char dir[512], want[160];
  size_t n = 0;
  char *sum;
  hx_cosim_result r;
  int p;
  if (load(sets, 1, &sc) < 0 || scratch_dir(dir, sizeof(dir), "cosim-rejected") < 0) {
    CHECK(0);
    return;
  }
  p = hx_scenario_hold(&sc);
  bad_speed = bad;
  CHECK(hx_cosim_run_with(&sc, &entry, NULL, dir, &r) < 0);
  CHECK(r.started && !r.completed && r.steps == p);
  snprintf(want, sizeof(want), "plant: step %d: no valid ActuatorCommand (1 rejected: 1 %s)", p, reason);
  CHECK(strcmp(r.reason, want) == 0);
  if (strcmp(r.reason, want) != 0)
    fprintf(stderr, "  reason: %s\n  wanted: %s\n", r.reason, want);
  sum = slurp(dir, "summary.json", &n);
  CHECK(sum && strstr(sum, "\"status\": \"aborted\"") && strstr(sum, count));
  CHECK(sum && strstr(sum, "\"controller\": {\"nonfinite\": 0, \"range\": 0"));
  free(sum);
  remove_run(dir);
}

int main(void)
{
  test_runs();
  test_abort();
  test_controller();
  test_rejected(NAN, "nonfinite", "\"plant\": {\"nonfinite\": 1, \"range\": 0, \"run_id\": 0, "
                "\"duplicate\": 0, \"stale\": 0, \"future\": 0, \"source\": 0, \"total\": 1}");
  test_rejected(1e4, "range", "\"plant\": {\"nonfinite\": 0, \"range\": 1, \"run_id\": 0, "
                "\"duplicate\": 0, \"stale\": 0, \"future\": 0, \"source\": 0, \"total\": 1}");
  return hx_check_done();
}
