/* cli_export: `hexsim export DIR --mcap`: a run's files as one MCAP file for the field's viewers.
 *
 * Channels (JSON messages, each with its JSON Schema):
 *   /hexsim/state, /hexsim/command, /hexsim/arm  every row of state.csv, command.csv, arm.csv
 *                                                as an object of its columns (units in the schema)
 *   /tf     foxglove.FrameTransform: map -> world (W, NED; map is W turned z-up for viewers),
 *           world -> airframe (O and the attitude of B), airframe -> each arm frame (joint k's
 *           origin and its rotation by q_k), at every logged state
 *   /scene  foxglove.SceneUpdate: the airframe (hub, arms, rotor discs) and the arm's bodies as
 *           primitives locked to their frames, once at t = 0
 * Log times are simulated time (ns from t = 0). The arm's geometry comes from scenario.yaml.
 */
#include "cli.h"
#include "cli_table.h"
#include "hx_install.h"
#include "hx_mcap.h"
#include "hx_math.h"
#include "hx_rotor.h"

#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define CMD "export"

/* a growing JSON text */
typedef struct {
  char *s;       /* text, NUL-terminated */
  size_t n, cap; /* length, allocated */
} jtext;

/* append printf-style */
static void jt(jtext *j, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void jt(jtext *j, const char *fmt, ...)
{
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(j->s ? j->s + j->n : NULL, j->s ? j->cap - j->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0)
      return;
    if (j->s && j->n + (size_t)k < j->cap) {
      j->n += (size_t)k;
      return;
    }
    size_t cap = j->cap ? j->cap : 1024;
    while (cap <= j->n + (size_t)k)
      cap *= 2;
    char *s = realloc(j->s, cap);
    if (!s)
      abort();
    j->s = s;
    j->cap = cap;
  }
}

/* append a number (null when not finite) */
static void jnum(jtext *j, double v)
{
  if (isfinite(v))
    jt(j, "%.17g", v);
  else
    jt(j, "null");
}

/* the export's open file and its channels */
typedef struct {
  hx_mcap *m;
  int ch_state, ch_cmd, ch_arm, ch_tf, ch_scene;   /* channel ids */
  int n_frames;                                    /* arm frames (one per joint) */
  char frame[HX_MAX_JOINTS + 1][HX_NAME_MAX + 8];  /* frame names: [0] airframe, [k] after joint k */
} exporter;

/* ---- schemas ---- */

/* the JSON Schema of a CSV file's rows: one number per column, its unit in the description */
static char *table_schema(const cli_table *t, const char *title)
{
  jtext j = {0};
  jt(&j, "{\"title\": \"%s\", \"type\": \"object\", \"properties\": {", title);
  for (int c = 0; c < t->n_cols; c++)
    jt(&j, "%s\"%s\": {\"type\": [\"number\", \"null\"], \"description\": \"unit: %s\"}",
       c ? ", " : "", t->name[c], t->unit[c]);
  jt(&j, "}, \"required\": [");
  for (int c = 0; c < t->n_cols; c++)
    jt(&j, "%s\"%s\"", c ? ", " : "", t->name[c]);
  jt(&j, "]}");
  return j.s;
}

#define J_TIME "{\"type\": \"object\", \"properties\": {\"sec\": {\"type\": \"integer\", \"minimum\": 0}, " \
               "\"nsec\": {\"type\": \"integer\", \"minimum\": 0, \"maximum\": 999999999}}}"
#define J_VEC3 "{\"type\": \"object\", \"properties\": {\"x\": {\"type\": \"number\"}, " \
               "\"y\": {\"type\": \"number\"}, \"z\": {\"type\": \"number\"}}}"
#define J_QUAT "{\"type\": \"object\", \"properties\": {\"x\": {\"type\": \"number\"}, " \
               "\"y\": {\"type\": \"number\"}, \"z\": {\"type\": \"number\"}, \"w\": {\"type\": \"number\"}}}"
#define J_POSE "{\"type\": \"object\", \"properties\": {\"position\": " J_VEC3 ", \"orientation\": " J_QUAT "}}"
#define J_COLOR "{\"type\": \"object\", \"properties\": {\"r\": {\"type\": \"number\"}, " \
                "\"g\": {\"type\": \"number\"}, \"b\": {\"type\": \"number\"}, \"a\": {\"type\": \"number\"}}}"
#define J_SHAPES "{\"type\": \"array\", \"items\": {\"type\": \"object\", \"properties\": {\"pose\": " \
                 J_POSE ", \"size\": " J_VEC3 ", \"color\": " J_COLOR "}}}"

static const char frame_transform_schema[] =
  "{\"title\": \"foxglove.FrameTransform\", \"description\": \"the pose of a child frame in its "
  "parent frame\", \"type\": \"object\", \"properties\": {\"timestamp\": " J_TIME ", "
  "\"parent_frame_id\": {\"type\": \"string\"}, \"child_frame_id\": {\"type\": \"string\"}, "
  "\"translation\": " J_VEC3 ", \"rotation\": " J_QUAT "}}";

static const char scene_update_schema[] =
  "{\"title\": \"foxglove.SceneUpdate\", \"description\": \"entities of a 3D scene\", \"type\": "
  "\"object\", \"properties\": {\"deletions\": {\"type\": \"array\"}, \"entities\": {\"type\": "
  "\"array\", \"items\": {\"type\": \"object\", \"properties\": {\"timestamp\": " J_TIME ", "
  "\"frame_id\": {\"type\": \"string\"}, \"id\": {\"type\": \"string\"}, \"lifetime\": " J_TIME ", "
  "\"frame_locked\": {\"type\": \"boolean\"}, \"metadata\": {\"type\": \"array\"}, "
  "\"arrows\": {\"type\": \"array\"}, \"cubes\": " J_SHAPES ", \"spheres\": " J_SHAPES ", "
  "\"cylinders\": " J_SHAPES ", \"lines\": {\"type\": \"array\"}, \"triangles\": {\"type\": \"array\"}, "
  "\"texts\": {\"type\": \"array\"}, \"models\": {\"type\": \"array\"}}}}}}";

/* ---- messages ---- */

/* ns of simulated time t (s) */
static uint64_t ns_of(double t)
{
  return t <= 0 ? 0 : (uint64_t)llround(t * 1e9);
}

/* a foxglove time object */
static void jtime(jtext *j, uint64_t ns)
{
  jt(j, "{\"sec\": %llu, \"nsec\": %llu}", (unsigned long long)(ns / 1000000000u),
     (unsigned long long)(ns % 1000000000u));
}

/* write one message of JSON text; 0 or -1 */
static int put_json(exporter *e, int ch, uint64_t t, jtext *j)
{
  int rc = hx_mcap_message(e->m, ch, t, j->s, j->n);
  j->n = 0;
  j->s[0] = '\0';
  return rc;
}

/* one CSV row as a JSON object of its columns */
static int put_row(exporter *e, int ch, const cli_table *tb, long row, jtext *j)
{
  jt(j, "{");
  for (int c = 0; c < tb->n_cols; c++) {
    jt(j, "%s\"%s\": ", c ? ", " : "", tb->name[c]);
    jnum(j, cli_table_at(tb, row, c));
  }
  jt(j, "}");
  int tc = cli_table_col(tb, "t");
  return put_json(e, ch, ns_of(tc >= 0 ? cli_table_at(tb, row, tc) : 0), j);
}

/* a JSON object {"K0": v[0], ...} of n numbers */
static void jobject(jtext *j, const char *const *keys, const double *v, int n)
{
  for (int i = 0; i < n; i++) {
    jt(j, "%s\"%s\": ", i ? ", " : "{", keys[i]);
    jnum(j, v[i]);
  }
  jt(j, "}");
}

/* one FrameTransform: translation p, rotation q = (w, x, y, z) */
static int put_tf(exporter *e, uint64_t t, const char *parent, const char *child, const double p[3],
                  const double q[4], jtext *j)
{
  static const char *const xyz[] = {"x", "y", "z"}, *const xyzw[] = {"x", "y", "z", "w"};
  const double rotation[4] = {q[1], q[2], q[3], q[0]};
  jt(j, "{\"timestamp\": ");
  jtime(j, t);
  jt(j, ", \"parent_frame_id\": \"%s\", \"child_frame_id\": \"%s\", \"translation\": ", parent, child);
  jobject(j, xyz, p, 3);
  jt(j, ", \"rotation\": ");
  jobject(j, xyzw, rotation, 4);
  jt(j, "}");
  return put_json(e, e->ch_tf, t, j);
}

/* the quaternion of a rotation by angle a about unit axis u */
static void quat_axis(const double u[3], double a, double q[4])
{
  double s = sin(a / 2);
  q[0] = cos(a / 2), q[1] = u[0] * s, q[2] = u[1] * s, q[3] = u[2] * s;
}

/* one primitive: pose (position p, orientation q), size, colour */
static void jshape(jtext *j, int first, const double p[3], const double q[4], const double size[3],
                   const double rgba[4], int cylinder)
{
  jt(j, "%s{\"pose\": {\"position\": {\"x\": %.9g, \"y\": %.9g, \"z\": %.9g}, \"orientation\": "
     "{\"x\": %.9g, \"y\": %.9g, \"z\": %.9g, \"w\": %.9g}}, \"size\": {\"x\": %.9g, \"y\": %.9g, "
     "\"z\": %.9g}, ", first ? "" : ", ", p[0], p[1], p[2], q[1], q[2], q[3], q[0], size[0], size[1],
     size[2]);
  if (cylinder)
    jt(j, "\"bottom_scale\": 1, \"top_scale\": 1, ");
  jt(j, "\"color\": {\"r\": %.3g, \"g\": %.3g, \"b\": %.3g, \"a\": %.3g}}", rgba[0], rgba[1], rgba[2],
     rgba[3]);
}

/* a scene entity's opening, up to its cubes */
static void jentity_open(jtext *j, int first, const char *frame, const char *id)
{
  jt(j, "%s{\"timestamp\": {\"sec\": 0, \"nsec\": 0}, \"frame_id\": \"%s\", \"id\": \"%s\", "
     "\"lifetime\": {\"sec\": 0, \"nsec\": 0}, \"frame_locked\": true, \"metadata\": [], "
     "\"arrows\": [], \"lines\": [], \"triangles\": [], \"texts\": [], \"models\": [], ",
     first ? "" : ", ", frame, id);
}

/* the airframe: a hub, one arm per rotor, the rotor discs (blue: +1 spin, orange: -1) */
static void scene_airframe(jtext *j, const hx_scenario *sc)
{
  const hx_rotor_cfg *rc = &sc->plant.rotor;
  static const double grey[4] = {0.35, 0.35, 0.4, 1}, blue[4] = {0.2, 0.45, 0.9, 0.6},
                      orange[4] = {0.95, 0.55, 0.15, 0.6}, up[4] = {1, 0, 0, 0};
  double l = rc->arm_length, hub[3] = {0, 0, rc->z}, hub_size[3] = {0.3 * l, 0.3 * l, 0.06 * l};
  jentity_open(j, 1, "airframe", "airframe");
  jt(j, "\"cylinders\": [");
  jshape(j, 1, hub, up, hub_size, grey, 1);
  for (int i = 0; i < rc->n; i++) {
    double p[3], d = 2 * (rc->radius > 0 ? rc->radius : 0.2 * l), disc[3] = {d, d, 0.01 * l};
    hx_rotor_pos(rc, i, p);
    jshape(j, 0, p, up, disc, rc->spin[i] > 0 ? blue : orange, 1);
  }
  jt(j, "], \"cubes\": [");
  for (int i = 0; i < rc->n; i++) {
    double p[3], q[4], z[3] = {0, 0, 1}, size[3] = {l, 0.04 * l, 0.03 * l};
    hx_rotor_pos(rc, i, p);
    hx_v3_scale(p, p, 0.5);
    quat_axis(z, rc->angle[i], q);
    jshape(j, i == 0, p, q, size, grey, 0);
  }
  jt(j, "], \"spheres\": []}");
}

/* the arm's bodies, each on its frame, as its shape (a point or a given inertia: a small sphere) */
static void scene_arm(jtext *j, const exporter *e, const hx_scenario *sc)
{
  static const double arm_rgba[4] = {0.85, 0.2, 0.2, 1};
  for (int b = 0; b < sc->arm.n_bodies; b++) {
    const hx_body_cfg *bd = &sc->arm.body[b];
    double q[4], size[3];
    int f = bd->frame >= 0 && bd->frame <= e->n_frames ? bd->frame : 0;
    char id[64];
    snprintf(id, sizeof id, "arm/%s", bd->name[0] ? bd->name : "body");
    hx_q_from_m3(q, bd->rot);
    jentity_open(j, 0, e->frame[f], id);
    const char *kind = "spheres";
    if (bd->shape == HX_SHAPE_BOX) {
      kind = "cubes";
      memcpy(size, bd->size, sizeof size);
    } else if (bd->shape == HX_SHAPE_CYLINDER) {
      kind = "cylinders";
      size[0] = size[1] = 2 * bd->size[0];
      size[2] = bd->size[1];
    } else {
      double d = bd->shape == HX_SHAPE_SPHERE ? 2 * bd->size[0] : 0.05;
      size[0] = size[1] = size[2] = d;
    }
    static const char *const kinds[] = {"cubes", "spheres", "cylinders"};
    for (int k = 0; k < 3; k++) {
      jt(j, "%s\"%s\": [", k ? ", " : "", kinds[k]);
      if (strcmp(kinds[k], kind) == 0)
        jshape(j, 1, bd->pos, q, size, arm_rgba, bd->shape == HX_SHAPE_CYLINDER);
      jt(j, "]");
    }
    jt(j, "}");
  }
}

/* the scene update of t = 0 */
static int put_scene(exporter *e, const hx_scenario *sc, jtext *j)
{
  jt(j, "{\"deletions\": [], \"entities\": [");
  scene_airframe(j, sc);
  scene_arm(j, e, sc);
  jt(j, "]}");
  return put_json(e, e->ch_scene, 0, j);
}

/* the transforms of one logged state (row) and the arm's angles then (arm row, or -1: zero) */
static int put_frames(exporter *e, const hx_scenario *sc, const cli_table *st, long row,
                      const cli_table *arm, long arow, jtext *j)
{
  static const double zero[3] = {0, 0, 0}, map_world[4] = {0, 1, 0, 0}; /* W turned z-up: 180 deg about x */
  uint64_t t = ns_of(cli_table_at(st, row, cli_table_col(st, "t")));
  double p[3], q[4];
  static const char *const pc[3] = {"pos_o_x", "pos_o_y", "pos_o_z"};
  static const char *const qc[4] = {"q_w", "q_x", "q_y", "q_z"};
  for (int i = 0; i < 3; i++)
    p[i] = cli_table_at(st, row, cli_table_col(st, pc[i]));
  for (int i = 0; i < 4; i++)
    q[i] = cli_table_at(st, row, cli_table_col(st, qc[i]));
  int rc = put_tf(e, t, "map", "world", zero, map_world, j);
  rc |= put_tf(e, t, "world", "airframe", p, q, j);
  for (int k = 0; k < e->n_frames; k++) {
    char col[16];
    snprintf(col, sizeof col, "q%d", k + 1);
    int c = cli_table_col(arm, col);
    double angle = arow >= 0 && c >= 0 ? cli_table_at(arm, arow, c) : 0, qk[4];
    quat_axis(sc->arm.joint[k].axis, angle, qk);
    rc |= put_tf(e, t, e->frame[k], e->frame[k + 1], sc->arm.joint[k].origin, qk, j);
  }
  return rc;
}

/* check the columns the transforms need; 0, or -1 with a message */
static int check_columns(const cli_table *st, const cli_table *arm, const hx_scenario *sc)
{
  static const char *const need[] = {"step", "t", "pos_o_x", "pos_o_y", "pos_o_z", "q_w", "q_x",
                                     "q_y", "q_z"};
  for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
    if (cli_table_col(st, need[i]) < 0) {
      cli_error(CMD, "state.csv has no column %s", need[i]);
      return -1;
    }
  if (cli_table_col(arm, "step") < 0 || (sc->arm.n_joints > 0 && cli_table_col(arm, "q1") < 0)) {
    cli_error(CMD, "arm.csv has no step or q1 column");
    return -1;
  }
  return 0;
}

/* the arm row of a step, searched forward from *from (rows in step order); -1 if none */
static long row_of_step(const cli_table *t, long *from, double step)
{
  int c = cli_table_col(t, "step");
  while (*from < t->n_rows && cli_table_at(t, *from, c) < step)
    (*from)++;
  return *from < t->n_rows && cli_table_at(t, *from, c) == step ? *from : -1;
}

/* the channels, each with its schema; 0 or -1 */
static int define_channels(exporter *e, const cli_table *st, const cli_table *cmd, const cli_table *arm)
{
  char *s1 = table_schema(st, "hexsim.VehicleState"), *s2 = table_schema(cmd, "hexsim.ActuatorCommand"),
       *s3 = table_schema(arm, "hexsim.ArmState");
  e->ch_state = hx_mcap_channel(e->m, "/hexsim/state", hx_mcap_schema(e->m, "hexsim.VehicleState",
                                "jsonschema", s1), "json");
  e->ch_cmd = hx_mcap_channel(e->m, "/hexsim/command", hx_mcap_schema(e->m, "hexsim.ActuatorCommand",
                              "jsonschema", s2), "json");
  e->ch_arm = hx_mcap_channel(e->m, "/hexsim/arm", hx_mcap_schema(e->m, "hexsim.ArmState",
                              "jsonschema", s3), "json");
  e->ch_tf = hx_mcap_channel(e->m, "/tf", hx_mcap_schema(e->m, "foxglove.FrameTransform",
                             "jsonschema", frame_transform_schema), "json");
  e->ch_scene = hx_mcap_channel(e->m, "/scene", hx_mcap_schema(e->m, "foxglove.SceneUpdate",
                                "jsonschema", scene_update_schema), "json");
  free(s1);
  free(s2);
  free(s3);
  return e->ch_state < 0 || e->ch_cmd < 0 || e->ch_arm < 0 || e->ch_tf < 0 || e->ch_scene < 0 ? -1 : 0;
}

/* every message in time order: the scene, then per logged state its transforms and rows */
static int write_messages(exporter *e, const hx_scenario *sc, const cli_table *st,
                          const cli_table *cmd, const cli_table *arm)
{
  jtext j = {0};
  long arm_from = 0, cmd_from = 0, arow = -1;
  int rc = 0;
  jt(&j, " ");
  j.n = 0;
  rc |= put_scene(e, sc, &j);
  int step_col = cli_table_col(st, "step");
  for (long r = 0; r < st->n_rows && rc == 0; r++) {
    double step = cli_table_at(st, r, step_col);
    long a = row_of_step(arm, &arm_from, step), c = row_of_step(cmd, &cmd_from, step);
    arow = a >= 0 ? a : arow;   /* the final state has no arm row: the arm as last logged */
    rc |= put_frames(e, sc, st, r, arm, arow, &j);
    rc |= put_row(e, e->ch_state, st, r, &j);
    if (c >= 0)
      rc |= put_row(e, e->ch_cmd, cmd, c, &j);
    if (a >= 0)
      rc |= put_row(e, e->ch_arm, arm, a, &j);
  }
  free(j.s);
  return rc;
}

int cli_export_mcap(const char *dir, const char *out, int quiet)
{
  static hx_scenario sc;
  char path[1200], err[1024], lib[64];
  cli_table st, cmd, arm;
  snprintf(path, sizeof path, "%s/scenario.yaml", dir);
  if (hx_scenario_load(path, NULL, 0, &sc, err, sizeof err) != 0) {
    cli_error(CMD, "%s (the arm's geometry comes from the run's scenario.yaml)", err);
    return -1;
  }
  if (cli_table_load(CMD, dir, "state.csv", &st) != 0)
    return -1;
  if (cli_table_load(CMD, dir, "command.csv", &cmd) != 0 || cli_table_load(CMD, dir, "arm.csv", &arm) != 0 ||
      check_columns(&st, &arm, &sc) != 0) {
    cli_table_free(&st);
    cli_table_free(&cmd);
    return -1;
  }
  exporter e;
  memset(&e, 0, sizeof e);
  e.n_frames = sc.arm.n_joints;
  snprintf(e.frame[0], sizeof e.frame[0], "airframe");
  for (int k = 0; k < e.n_frames; k++)
    snprintf(e.frame[k + 1], sizeof e.frame[k + 1], "arm/%s",
             sc.arm.joint[k].name[0] ? sc.arm.joint[k].name : "joint");
  if (!out) {
    snprintf(path, sizeof path, "%s/run.mcap", dir);
    out = path;
  }
  snprintf(lib, sizeof lib, "hexsim %s", hx_version());
  int rc = -1;
  if ((e.m = hx_mcap_open(out, "zstd", lib, err, sizeof err)) == NULL) {
    cli_error(CMD, "%s", err);
  } else {
    int bad = define_channels(&e, &st, &cmd, &arm) != 0 || write_messages(&e, &sc, &st, &cmd, &arm) != 0;
    if (hx_mcap_close(e.m, err, sizeof err) != 0 || bad)
      cli_error(CMD, "%s: %s", out, bad ? "a message could not be written" : err);
    else
      rc = 0;
  }
  if (rc == 0 && !quiet)
    printf("wrote %s: %ld states, %ld commands, %ld arm states, %d arm frames\n", out, st.n_rows,
           cmd.n_rows, arm.n_rows, e.n_frames);
  cli_table_free(&st);
  cli_table_free(&cmd);
  cli_table_free(&arm);
  return rc;
}

/* print the usage */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim export DIR --mcap [--out FILE] [--quiet]\n"
          "\n"
          "Write a run's files (DIR: its output folder, with scenario.yaml) as one MCAP file\n"
          "(zstd-compressed chunks, JSON messages with JSON Schemas) for Foxglove and other viewers:\n"
          "/hexsim/state, /hexsim/command, /hexsim/arm (the CSV rows), /tf (foxglove.FrameTransform:\n"
          "map -> world -> airframe -> each arm frame) and /scene (foxglove.SceneUpdate: the\n"
          "vehicle and the arm as primitives), in simulated time.\n"
          "\n"
          "  --mcap         write MCAP (the one format so far)\n"
          "  --out FILE     the file (default DIR/run.mcap)\n"
          "  --quiet        no closing line\n");
}

typedef struct {
  int mcap, quiet;
  const char *out;
} export_opts;

/* one option */
static int export_option(int ch, const char *arg, void *ctx)
{
  export_opts *o = ctx;
  switch (ch) {
  case 'm': o->mcap = 1; return 0;
  case 'o': o->out = arg; return 0;
  case 'q': o->quiet = 1; return 0;
  case 'h': return 1;
  default: return -1;
  }
}

int cli_export_main(int argc, char **argv)
{
  static const struct option longopts[] = {{"mcap", no_argument, NULL, 'm'},
                                           {"out", required_argument, NULL, 'o'},
                                           {"quiet", no_argument, NULL, 'q'},
                                           {"help", no_argument, NULL, 'h'},
                                           {NULL, 0, NULL, 0}};
  export_opts o = {0};
  const char *dir = NULL;
  int rc = cli_getopt(CMD, argc, argv, longopts, export_option, &o, 1, &dir);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  if (!o.mcap) {
    cli_error(CMD, "say which format: --mcap");
    return CLI_EXIT_USAGE;
  }
  return cli_export_mcap(dir, o.out, o.quiet) == 0 ? CLI_EXIT_OK : CLI_EXIT_INPUT;
}
