/* test_records: the run's files.
 *
 * - Every header cell is "name[unit]", and every row has as many cells as
 *   its header (for 6 rotors and 3 joints, as in hover-arm.yaml).
 * - Numbers are printed so that they read back as the very same doubles.
 * - hx_records_plant writes a state.csv row and a command.csv row only at the
 *   logged steps (the final state: a state row only, and only if logged), and
 *   feeds the step-response trackers with every record.
 * - The files hold whole lines only, also across the buffer's flushes; the
 *   summary says how the run ended.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hx_check.h"
#include "hx_records.h"

/* a fresh scratch directory under $TMPDIR (or /tmp) into buf; 0 or -1 */
static int scratch_dir(char *buf, size_t len, const char *tag)
{
  const char *tmp = getenv("TMPDIR");
  snprintf(buf, len, "%s/hx-test-%s.XXXXXX", tmp && *tmp ? tmp : "/tmp", tag);
  return mkdtemp(buf) ? 0 : -1;
}

/* cells of a row (commas + 1) */
static int cells(const hx_row *r)
{
  int n = 1;
  for (size_t i = 0; i < r->n; i++)
    n += r->s[i] == ',';
  return n;
}

/* 1 if every header cell looks like name[unit] */
static int all_units(const hx_row *r)
{
  char buf[HX_ROW_MAX + 1];
  memcpy(buf, r->s, r->n);
  buf[r->n] = 0;
  buf[strcspn(buf, "\n")] = 0;
  for (char *save = NULL, *c = strtok_r(buf, ",", &save); c; c = strtok_r(NULL, ",", &save)) {
    size_t n = strlen(c);
    if (n < 4 || c[n - 1] != ']' || !strchr(c, '['))
      return 0;
  }
  return 1;
}

/* a state with distinct awkward values */
static hx_vehicle_msg some_state(int64_t k)
{
  hx_vehicle_msg s;
  memset(&s, 0, sizeof(s));
  s.step = k;
  s.t = (double)k * 0.001;
  s.pos_c[0] = 0.1;
  s.vel_c[1] = -1.0 / 3.0;
  s.quat[0] = 1;
  s.euler[2] = 2.5e-300;
  s.altitude = 10.000000000000002;
  s.n_rotors = 6;
  for (int i = 0; i < 6; i++)
    s.rotor_speed[i] = 191.6 + i / 7.0;
  s.thrust = 333.3;
  s.integ_failures = 2;
  return s;
}

/* headers and rows agree, every header cell has a unit */
static void test_shapes(const hx_scenario *sc)
{
  hx_row h, r;
  hx_vehicle_msg s = some_state(10);
  hx_arm_msg a;
  hx_cmd_msg c;
  memset(&a, 0, sizeof(a));
  memset(&c, 0, sizeof(c));
  a.n_joints = sc->arm.n_joints;
  c.n_rotors = sc->plant.rotor.n;
  hx_records_head_state(sc, &h);
  hx_records_row_state(sc, &s, &r);
  CHECK(all_units(&h) && cells(&h) == cells(&r) && cells(&h) == 45);
  CHECK(r.s[r.n - 1] == '\n' && h.s[h.n - 1] == '\n');
  hx_records_head_arm(sc, &h);
  hx_records_row_arm(sc, &a, &r);
  CHECK(all_units(&h) && cells(&h) == cells(&r) && cells(&h) == 2 + 3 * 3 + 1 + 9 + 12 + 6 + 6);
  hx_records_head_cmd(sc, &h);
  hx_records_row_cmd(sc, 7, &c, &r);
  CHECK(all_units(&h) && cells(&h) == cells(&r) && cells(&h) == 8 + 6);
}

/* numbers read back exactly */
static void test_round_trip(const hx_scenario *sc)
{
  hx_vehicle_msg s = some_state(3);
  hx_row r;
  char buf[HX_ROW_MAX + 1], *p, *end;
  double v[64];
  int n = 0;
  hx_records_row_state(sc, &s, &r);
  memcpy(buf, r.s, r.n);
  buf[r.n] = 0;
  for (p = buf; *p && *p != '\n' && n < 64; p = *end ? end + 1 : end)
    v[n++] = strtod(p, &end);
  CHECK(n == 45);
  CHECK(v[0] == 3 && v[1] == s.t && v[2] == s.pos_c[0] && v[6] == s.vel_c[1]);
  CHECK(v[17] == s.euler[2] && v[24] == s.altitude && v[25] == s.rotor_speed[0] && v[30] == s.rotor_speed[5]);
  CHECK(v[41] == 2);
  /* the wind columns: the scenario's wind at the row's time */
  double wind[3];
  hx_wind_at(&sc->plant.wind, s.t, wind);
  CHECK(v[42] == wind[0] && v[43] == wind[1] && v[44] == wind[2]);
}

/* lines of a file, and whether it ends in a newline */
static int count_lines(const char *path, int *whole)
{
  FILE *f = fopen(path, "r");
  int c, last = '\n', n = 0;
  if (!f)
    return -1;
  while ((c = fgetc(f)) != EOF) {
    n += c == '\n';
    last = c;
  }
  fclose(f);
  *whole = last == '\n';
  return n;
}

/* the files of a 25-step run logged every 10, and its summary */
static void test_files(hx_scenario *sc)
{
  static hx_records rec;
  char dir[512], path[600], err[512];
  hx_run_summary sum = {"test", 1, NULL, 25, 0.5, 4, 0, {{0}}};
  int whole = 0;
  FILE *f;
  char text[8192];
  size_t len;
  sc->steps = 25;
  sc->log_every = 10;
  CHECK(scratch_dir(dir, sizeof(dir), "records") == 0);
  CHECK(hx_records_open(sc, &rec, dir, err, sizeof(err)) == 0);
  for (int64_t k = 0; k <= 25; k = k == 20 ? 25 : k + 10) {
    hx_plant_record pr;
    hx_arm_msg a;
    memset(&pr, 0, sizeof(pr));
    memset(&a, 0, sizeof(a));
    pr.step = k;
    pr.state = some_state(k);
    pr.has_command = k < 25;
    pr.command.n_rotors = 6;
    hx_records_plant(sc, &rec, &pr);
    if (k < 25) {
      a.step = k;
      a.n_joints = sc->arm.n_joints;
      hx_records_arm(sc, &rec, &a);
    }
  }
  CHECK(rec.n_states == 4);
  CHECK(hx_records_close(&rec) == 0);
  /* the five services, the plant with rejections */
  hx_records_services(&sum);
  CHECK(sum.n_services == 5);
  sum.rejected[0].counts.rejected[HX_VAL_NONFINITE] = 2;
  sum.rejected[0].counts.rejected[HX_VAL_SOURCE] = 1;
  sum.rejected[0].counts.accepted = 1000;
  CHECK(hx_records_summary(sc, &rec, &sum) == 0);
  snprintf(path, sizeof(path), "%s/state.csv", dir);
  CHECK(count_lines(path, &whole) == 1 + 3 && whole);
  snprintf(path, sizeof(path), "%s/command.csv", dir);
  CHECK(count_lines(path, &whole) == 1 + 3 && whole);
  snprintf(path, sizeof(path), "%s/arm.csv", dir);
  CHECK(count_lines(path, &whole) == 1 + 3 && whole);
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  f = fopen(path, "r");
  CHECK(f != NULL);
  if (f) {
    len = fread(text, 1, sizeof(text) - 1, f);
    text[len] = 0;
    fclose(f);
    CHECK(strstr(text, "\"status\": \"completed\"") != NULL);
    CHECK(strstr(text, "\"steps\": 25,") != NULL);
    CHECK(strstr(text, "\"window\": 4,") != NULL);
    CHECK(strstr(text, "\"altitude\": {\"response_time_s\": ") != NULL);
    CHECK(strstr(text, "\"rejected\": {\n    \"plant\": {\"nonfinite\": 2, \"range\": 0, \"run_id\": 0, "
                       "\"duplicate\": 0, \"stale\": 0, \"future\": 0, \"source\": 1, \"total\": 3},\n") != NULL);
    CHECK(strstr(text, "    \"clock\": {\"nonfinite\": 0, \"range\": 0, \"run_id\": 0, \"duplicate\": 0, "
                       "\"stale\": 0, \"future\": 0, \"source\": 0, \"total\": 0}\n  },\n") != NULL);
    CHECK(strstr(text, "\"arm\": {") && strstr(text, "\"controller\": {") && strstr(text, "\"logger\": {"));
  }
  for (const char *n = "state.csv\0arm.csv\0command.csv\0summary.json\0"; *n; n += strlen(n) + 1) {
    snprintf(path, sizeof(path), "%s/%s", dir, n);
    unlink(path);
  }
  rmdir(dir);
}

/* many rows: the buffer is flushed only between whole rows */
static void test_whole_rows(const hx_scenario *sc)
{
  static hx_csv f;
  char dir[512], path[600], err[512];
  hx_row h, r;
  int whole = 0, rows = 5000;
  CHECK(scratch_dir(dir, sizeof(dir), "rows") == 0);
  hx_records_head_state(sc, &h);
  CHECK(hx_csv_open(&f, dir, "big.csv", &h, err, sizeof(err)) == 0);
  for (int k = 0; k < rows; k++) {
    hx_vehicle_msg s = some_state(k);
    hx_records_row_state(sc, &s, &r);
    hx_csv_put(&f, &r);
    if (k == rows / 2) {
      snprintf(path, sizeof(path), "%s/big.csv", dir);
      CHECK(count_lines(path, &whole) > 1 && whole);
    }
  }
  CHECK(hx_csv_close(&f) == 0);
  snprintf(path, sizeof(path), "%s/big.csv", dir);
  CHECK(count_lines(path, &whole) == rows + 1 && whole);
  unlink(path);
  rmdir(dir);
}

/* fill n doubles with the value whose %.17g text is the longest */
static void longest(double *v, size_t n)
{
  for (size_t i = 0; i < n; i++)
    v[i] = -2.2250738585072014e-308;
}

/* the longest rows the largest vehicle and arm can make, every number at its longest text,
 * fit a row (HX_ROW_MAX) with room to spare, and end in their newline */
static void test_longest_rows(const hx_scenario *base)
{
  static hx_scenario sc;
  hx_vehicle_msg st;
  hx_arm_msg am;
  hx_cmd_msg cmd;
  hx_row r;
  sc = *base;
  sc.plant.rotor.n = HX_MAX_ROTORS;
  sc.arm.n_joints = HX_MAX_JOINTS;
  memset(&st, 0, sizeof(st));
  memset(&am, 0, sizeof(am));
  memset(&cmd, 0, sizeof(cmd));
#define LONGEST(a) longest(a, sizeof(a) / sizeof(double))
  LONGEST(st.pos_c);
  LONGEST(st.vel_c);
  LONGEST(st.quat);
  LONGEST(st.rates);
  LONGEST(st.euler);
  LONGEST(st.pos_o);
  LONGEST(st.vel_o);
  LONGEST(st.rotor_speed);
  LONGEST(st.accel_c);
  LONGEST(st.ang_accel);
  LONGEST(st.spec_force_o);
  st.t = st.altitude = st.thrust = cmd.t = -2.2250738585072014e-308;
  st.integ_failures = -2147483647L;
  am.n_joints = HX_MAX_JOINTS;
  am.t = -2.2250738585072014e-308;
  LONGEST(am.q);
  LONGEST(am.qd);
  LONGEST(am.qdd);
  LONGEST(am.force);
  LONGEST(am.moment);
  longest((double *)&am.mp, sizeof(am.mp) / sizeof(double));   /* hx_massprops: doubles only */
  st.step = cmd.step = am.step = -9223372036854775807LL;
  st.n_rotors = cmd.n_rotors = HX_MAX_ROTORS;
  longest(cmd.u, 4);
  longest(cmd.omega, HX_MAX_ROTORS);
  hx_records_row_state(&sc, &st, &r);
  printf("longest state row %zu bytes (of %d)\n", r.n, HX_ROW_MAX);
  CHECK(r.n < HX_ROW_MAX / 2 && r.s[r.n - 1] == '\n');
  hx_records_row_cmd(&sc, cmd.step, &cmd, &r);
  CHECK(r.n < HX_ROW_MAX / 2 && r.s[r.n - 1] == '\n');
  hx_records_row_arm(&sc, &am, &r);
  printf("arm row %zu bytes\n", r.n);
  CHECK(r.n < HX_ROW_MAX / 2 && r.s[r.n - 1] == '\n');
  hx_records_head_state(&sc, &r);
  CHECK(r.n < HX_ROW_MAX / 2 && r.s[r.n - 1] == '\n');
}

int main(void)
{
  static hx_scenario sc;
  char err[512];
  if (hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  test_shapes(&sc);
  test_round_trip(&sc);
  /* and in wind: steady, a gust under way at the row's time, turbulence */
  static hx_scenario windy;
  const char *wind_set[] = {"plant.wind={steady: [1, -2, 0.5], turbulence: {level: light},"
                            " gusts: [{start: 0, length: 100, amplitude: [0, 3, 0]}]}"};
  CHECK(hx_scenario_load("scenarios/hover-arm.yaml", wind_set, 1, &windy, err, sizeof(err)) == 0);
  test_round_trip(&windy);
  test_whole_rows(&sc);
  test_files(&sc);
  test_longest_rows(&sc);
  return hx_check_done();
}
