/* test_ctl: the controller table (common/ctl/hx_ctl).
 *
 * - The table holds pid, cascade, openloop and template, each name once; hx_ctl_find finds
 *   each and nothing else.
 * - An unknown name is refused by hx_ctl_check and hx_ctl_open with a message naming it and
 *   listing every known name; the refused controller is left closed.
 * - Every entry opens from the default scenario (hover-arm), answers the plant's state 0 and
 *   the next updates with finite commands that the plant would accept (hx_validate_command),
 *   and refuses a state of another step.
 * - The entries are different controllers: after the same start, pid's and cascade's second
 *   commands differ; the cascade with use_massprops differs from the one without.
 * - Open loop: rotor and virtual hold the hover trim (rotor speeds equal to hx_ctl_trim's); the
 *   scenario's `openloop.table` (a path relative to the scenario file) adds its deviations; a
 *   table that cannot be read is refused with its key; a bad kind or key in `openloop:` is
 *   refused on loading with its file, line and key.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hx_armsim.h"
#include "hx_check.h"
#include "hx_ctl.h"
#include "hx_plantsim.h"
#include "hx_validate.h"

/* the plant's first state for the scenario; 0 or -1 */
static int first_state(const hx_scenario *sc, hx_vehicle_msg *s)
{
  hx_plantsim *p = calloc(1, sizeof(*p));
  hx_arm_motion m;
  hx_plantsim_out out;
  char err[256];
  int rc = -1;
  hx_armsim_motion(sc, 0, &m);
  if (p && hx_plantsim_init(sc, p, err, sizeof(err)) == 0 &&
      hx_plantsim_start(sc, p, &m, &out, err, sizeof(err)) == 0) {
    *s = out.state;
    rc = 0;
  }
  if (p)
    hx_plantsim_free(p);
  free(p);
  return rc;
}

/* 1 if every number of a command is finite */
static int finite_command(const hx_cmd_msg *c)
{
  for (int i = 0; i < HX_MAX_ROTORS; i++)
    if (!isfinite(c->omega[i]))
      return 0;
  for (int i = 0; i < 4; i++)
    if (!isfinite(c->u[i]))
      return 0;
  return 1;
}

/* names: each once, found, nothing else found */
static void test_names(void)
{
  static const char *const want[] = {"pid", "cascade", "openloop", "template"};
  CHECK(hx_ctl_count() >= 4);
  for (size_t i = 0; i < sizeof want / sizeof want[0]; i++)
    CHECK(hx_ctl_find(want[i]) && strcmp(hx_ctl_find(want[i])->name, want[i]) == 0);
  for (int i = 0; i < hx_ctl_count(); i++) {
    CHECK(hx_ctl_at(i)->init && hx_ctl_at(i)->step && hx_ctl_at(i)->summary);
    CHECK(hx_ctl_at(i)->summary && strlen(hx_ctl_at(i)->summary) <= 56);
    for (int j = i + 1; j < hx_ctl_count(); j++)
      CHECK(strcmp(hx_ctl_at(i)->name, hx_ctl_at(j)->name) != 0);
  }
  CHECK(hx_ctl_at(hx_ctl_count()) == NULL && hx_ctl_at(-1) == NULL);
  CHECK(hx_ctl_find("nope") == NULL && hx_ctl_find("") == NULL && hx_ctl_find(NULL) == NULL);
  CHECK(hx_ctl_find("PID") == NULL && hx_ctl_find("cascade-massprops") == NULL);
}

/* an unknown name: refused, the message names it and lists every known one */
static void test_unknown(const hx_scenario *sc)
{
  char err[512] = "";
  hx_ctl c;
  CHECK(hx_ctl_check("cascde", err, sizeof(err)) < 0);
  CHECK(strstr(err, "unknown controller 'cascde'") != NULL);
  for (int i = 0; i < hx_ctl_count(); i++)
    CHECK(strstr(err, hx_ctl_at(i)->name) != NULL);
  CHECK(hx_ctl_check("pid", err, sizeof(err)) == 0);
  err[0] = '\0';
  memset(&c, 0xff, sizeof(c));
  CHECK(hx_ctl_open(&c, "cascde", sc, err, sizeof(err)) < 0);
  CHECK(strstr(err, "unknown controller 'cascde' (known: pid, cascade") != NULL);
  CHECK(c.entry == NULL && c.state == NULL);
  hx_ctl_close(&c);
}

/* the first n updates of controller name on the state s0 at every update (its time and step
 * moved on); every command finite and valid; the commands into cmd[0..n-1] */
static void run_updates(const hx_scenario *sc, const char *name, const hx_vehicle_msg *s0, int n,
                        hx_cmd_msg *cmd)
{
  hx_ctl c;
  hx_massprops mp;
  char err[512] = "";
  int ok = hx_ctl_open(&c, name, sc, err, sizeof(err)) == 0;
  CHECK(ok);
  if (!ok) {
    fprintf(stderr, "  %s: %s\n", name, err);
    return;
  }
  for (int u = 0; u < n; u++) {
    hx_vehicle_msg s = *s0;
    s.step = (int64_t)u * c.hold;
    s.t = (double)s.step * sc->dt;
    s.altitude -= 0.05 * u;        /* sinking a little: something for the loops to answer */
    s.pos_o[2] += 0.05 * u;
    hx_armsim_massprops(sc, s.step, &mp);
    CHECK(hx_ctl_step(&c, sc, &s, &mp, &cmd[u], err, sizeof(err)) == 0);
    CHECK(cmd[u].step == s.step && cmd[u].hold_steps == hx_scenario_hold(sc));
    CHECK(cmd[u].n_rotors == sc->plant.rotor.n);
    CHECK(finite_command(&cmd[u]));
    CHECK(hx_validate_command(sc, &cmd[u]) == HX_VAL_OK);
  }
  {
    hx_vehicle_msg s = *s0;
    s.step = c.next + 1;
    CHECK(hx_ctl_step(&c, sc, &s, &mp, &cmd[0], err, sizeof(err)) < 0);
    CHECK(strstr(err, "step") != NULL);
  }
  hx_ctl_close(&c);
  CHECK(c.state == NULL && c.entry == NULL);
}

/* 1 if two commands' rotor speeds differ */
static int speeds_differ(const hx_cmd_msg *a, const hx_cmd_msg *b)
{
  return memcmp(a->omega, b->omega, sizeof(a->omega)) != 0;
}

/* every entry steps; the entries differ from each other */
static void test_every_entry(const hx_scenario *sc, const hx_vehicle_msg *s0)
{
  enum { N = 4 };
  hx_cmd_msg cmd[8][N];
  static hx_scenario mp_on;
  char err[256];
  CHECK(hx_ctl_count() <= 8);
  for (int i = 0; i < hx_ctl_count() && i < 8; i++)
    run_updates(sc, hx_ctl_at(i)->name, s0, N, cmd[i]);
  /* pid and cascade are different laws */
  CHECK(speeds_differ(&cmd[0][N - 1], &cmd[1][N - 1]));
  /* cascade with and without the arm's mass properties fed forward */
  mp_on = *sc;
  CHECK(mp_on.n_cascade < HX_CASC_MAX_SETTINGS);
  snprintf(mp_on.cascade[mp_on.n_cascade].key, sizeof(mp_on.cascade[0].key), "use_massprops");
  mp_on.cascade[mp_on.n_cascade].nv = 1;
  mp_on.cascade[mp_on.n_cascade].v[0] = 1;
  mp_on.n_cascade++;
  {
    hx_cmd_msg on[N];
    hx_ctl c;
    CHECK(hx_ctl_open(&c, "cascade", &mp_on, err, sizeof(err)) == 0);
    hx_ctl_close(&c);
    run_updates(&mp_on, "cascade", s0, N, on);
    CHECK(speeds_differ(&on[N - 1], &cmd[1][N - 1]));
  }
}

/* open loop: the trim in every kind; a table adds to it; a missing table is refused */
static void test_openloop(const hx_scenario *sc, const hx_vehicle_msg *s0)
{
  static hx_scenario o;
  double u[4], omega[HX_MAX_ROTORS];
  char err[512];
  hx_cmd_msg cmd[2];
  CHECK(hx_ctl_trim(sc, u, omega, err, sizeof(err)) == 0);
  for (int kind = HX_OL_ROTOR; kind <= HX_OL_WRENCH; kind++) {
    o = *sc;
    o.openloop_kind = (hx_ol_kind)kind;
    run_updates(&o, "openloop", s0, 2, cmd);
    /* the wrench's allocation spreads the same wrench over the rotors otherwise */
    for (int i = 0; kind != HX_OL_WRENCH && i < sc->plant.rotor.n; i++)
      CHECK_NEAR(cmd[0].omega[i], omega[i], 1e-9);
  }
  o = *sc;
  snprintf(o.openloop_table, sizeof(o.openloop_table), "no/such/table.txt");
  {
    hx_ctl c;
    CHECK(hx_ctl_open(&c, "openloop", &o, err, sizeof(err)) < 0);
    CHECK(strstr(err, "openloop.table no/such/table.txt") != NULL);
  }
}

/* a scenario over hover-arm in a scratch folder with `openloop:` naming table.txt beside it:
 * the path is resolved against that folder, and the table's deviation shows in the command */
static void test_openloop_table(const hx_vehicle_msg *s0)
{
  char dir[256], path[300], table[300], base[4096], err[1024];
  static hx_scenario sc;
  const char *tmp = getenv("TMPDIR");
  FILE *f;
  hx_cmd_msg cmd[2];
  double u[4], omega[HX_MAX_ROTORS];
  snprintf(dir, sizeof(dir), "%s/hx-test-ctl.XXXXXX", tmp && *tmp ? tmp : "/tmp");
  CHECK(mkdtemp(dir) != NULL && getcwd(base, sizeof(base) - 64) != NULL);
  strcat(base, "/scenarios/hover-arm.yaml");
  snprintf(path, sizeof(path), "%s/s.yaml", dir);
  snprintf(table, sizeof(table), "%s/table.txt", dir);
  CHECK((f = fopen(path, "w")) != NULL);
  fprintf(f, "base: %s\nopenloop:\n  kind: virtual\n  table: table.txt\n", base);
  fclose(f);
  CHECK((f = fopen(table, "w")) != NULL);
  fprintf(f, "# t u_T u_p u_r u_y\n0 3 0 0 0\n");
  fclose(f);
  CHECK(hx_scenario_load(path, NULL, 0, &sc, err, sizeof(err)) == 0);
  CHECK(sc.openloop_kind == HX_OL_VIRTUAL);
  CHECK(strcmp(sc.openloop_table, table) == 0);
  CHECK(hx_ctl_trim(&sc, u, omega, err, sizeof(err)) == 0);
  run_updates(&sc, "openloop", s0, 2, cmd);
  CHECK_NEAR(cmd[0].u[0], u[0] + 3, 1e-9);
  CHECK_NEAR(cmd[0].u[1], u[1], 1e-9);
  {
    /* a setting stays relative to the working directory */
    const char *set = "openloop.table=x/t.txt";
    CHECK(hx_scenario_load(path, &set, 1, &sc, err, sizeof(err)) == 0);
    CHECK(strcmp(sc.openloop_table, "x/t.txt") == 0);
  }
  /* a kind of no controller, an unknown key: refused with the file, line and key */
  CHECK((f = fopen(path, "w")) != NULL);
  fprintf(f, "base: %s\nopenloop:\n  kind: sideways\n", base);
  fclose(f);
  CHECK(hx_scenario_load(path, NULL, 0, &sc, err, sizeof(err)) < 0);
  CHECK(strstr(err, "s.yaml:3: openloop.kind: ") != NULL && strstr(err, "sideways") != NULL);
  CHECK((f = fopen(path, "w")) != NULL);
  fprintf(f, "base: %s\nopenloop:\n  tabel: x.txt\n", base);
  fclose(f);
  CHECK(hx_scenario_load(path, NULL, 0, &sc, err, sizeof(err)) < 0);
  CHECK(strstr(err, "s.yaml:3: openloop.tabel: unknown key") != NULL);
  unlink(table);
  unlink(path);
  rmdir(dir);
}

int main(void)
{
  static hx_scenario sc;
  hx_vehicle_msg s0;
  char err[512];
  if (hx_scenario_load("scenarios/hover-arm.yaml", NULL, 0, &sc, err, sizeof(err)) < 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  CHECK(first_state(&sc, &s0) == 0);
  test_names();
  test_unknown(&sc);
  test_every_entry(&sc, &s0);
  test_openloop(&sc, &s0);
  test_openloop_table(&s0);
  return hx_check_done();
}
