/* cli_report: `hexsim report DIR`, an HTML page of a run's output folder with interactive plots.
 *
 * It reads summary.json (libfyaml), scenario.yaml (the scenario as run: the references, the
 * controller's gains) and the CSV files, finds every plotted column by its header cell
 * "name[unit]" (so a column's position does not matter, and its unit is checked before it is
 * scaled), and writes DIR/report.html: a header saying what ran (scenario, controller and gains,
 * integrator, settings, hexsim version and commit, dates), the step-response figures of the
 * loops whose reference steps and the hold figures (largest and RMS error) of the others, every
 * plot as a dygraphs chart (zoom by dragging, double-click to reset, the values under the
 * cursor in its legend) with the references as dashed lines, and each quantity's range. The
 * data is inlined and dygraphs (Debian's libjs-dygraphs) is copied into DIR/dygraphs/, so the
 * page works offline from file://. Numbers are rounded to the digits that mean something.
 */
#include "cli.h"
#include "cli_table.h"
#include "cli_yaml.h"
#include "hx_yoverlay.h"
#include "hx_scenario.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define CMD "report"
#define RP_MAX_SERIES 8     /* lines in one panel */
#define RP_MAX_PANELS 2     /* panels in one plot */
#define RP_MAX_COLS 256     /* columns of a CSV file */
#define RP_MAX_POINTS 4000  /* points drawn per line, at most (rows are decimated beyond) */
#define RP_DEG 57.295779513082323
#define RP_N_FILES 3
#define RP_DYGRAPHS "/usr/share/javascript/dygraphs"   /* Debian's libjs-dygraphs */

/* the CSV files of a run */
enum { F_STATE, F_ARM, F_COMMAND };
static const char *const file_names[RP_N_FILES] = {"state.csv", "arm.csv", "command.csv"};
static const char *const loop_names[4] = {"altitude", "roll", "pitch", "yaw"};
static const char *const loop_columns[4] = {"altitude[m]", "roll[rad]", "pitch[rad]", "yaw[rad]"};

/* one line of a panel: a CSV column, scaled to the plotted unit */
typedef struct {
  int file;              /* F_STATE, F_ARM or F_COMMAND */
  const char *column;    /* header cell, "roll[rad]" */
  const char *label;     /* legend ("u_T", "J_{xx}": _ and ^ mark sub- and superscripts) */
  double scale;          /* plotted value = scale * column */
  int optional;          /* 1: left out when the column is absent (rotors 4-8, joints) */
} rp_series;

/* one panel of a plot */
typedef struct {
  const char *ylabel;    /* y axis, with its unit */
  int held;              /* 1: draw as steps (commands held between controller updates) */
  rp_series s[RP_MAX_SERIES];
} rp_panel;

/* one plot */
typedef struct {
  const char *name;      /* anchor and chart id */
  const char *title;     /* title */
  const char *caption;   /* one sentence under it */
  rp_panel panel[RP_MAX_PANELS];
} rp_plot;

#define S(f, c, l, k) {f, c, l, k, 0}
#define O(f, c, l, k) {f, c, l, k, 1}

static const rp_plot plots[] = {
  {"altitude", "Altitude", "Altitude h = -z of the airframe origin O (NED world frame).",
   {{"altitude (m)", 0, {S(F_STATE, "altitude[m]", "altitude of O", 1)}}}},
  {"attitude", "Attitude (ZYX Euler angles)", "Roll, pitch and yaw of the body frame B.",
   {{"angle (deg)", 0, {S(F_STATE, "roll[rad]", "roll", RP_DEG), S(F_STATE, "pitch[rad]", "pitch", RP_DEG),
                        S(F_STATE, "yaw[rad]", "yaw", RP_DEG)}}}},
  {"drift", "Horizontal position of O (NED)",
   "North (x) and east (y) position of the airframe origin O: the paper's controller has no position loop.",
   {{"position (m)", 0, {S(F_STATE, "pos_o_x[m]", "x (north)", 1),
                         S(F_STATE, "pos_o_y[m]", "y (east)", 1)}}}},
  {"control", "Control signals",
   "The four PID outputs as commanded (held between controller updates): u_T from altitude, "
   "u_p, u_r, u_y from pitch, roll, yaw.",
   {{"u_T (rad/s)", 1, {S(F_COMMAND, "u_T[rad/s]", "u_T", 1)}},
    {"u_p, u_r, u_y (rad/s)", 1, {S(F_COMMAND, "u_p[rad/s]", "u_p", 1), S(F_COMMAND, "u_r[rad/s]", "u_r", 1),
                                  S(F_COMMAND, "u_y[rad/s]", "u_y", 1)}}}},
  {"rotors", "Rotor speeds", "Speed of each rotor, after the motor lag.",
   {{"rotor speed (rad/s)", 0,
     {S(F_STATE, "rotor1[rad/s]", "rotor 1", 1), S(F_STATE, "rotor2[rad/s]", "rotor 2", 1),
      S(F_STATE, "rotor3[rad/s]", "rotor 3", 1), O(F_STATE, "rotor4[rad/s]", "rotor 4", 1),
      O(F_STATE, "rotor5[rad/s]", "rotor 5", 1), O(F_STATE, "rotor6[rad/s]", "rotor 6", 1),
      O(F_STATE, "rotor7[rad/s]", "rotor 7", 1), O(F_STATE, "rotor8[rad/s]", "rotor 8", 1)}}}},
  {"joints", "Arm joint angles", "The arm's prescribed joint angles.",
   {{"joint angle (deg)", 0,
     {O(F_ARM, "q1[rad]", "joint 1", RP_DEG), O(F_ARM, "q2[rad]", "joint 2", RP_DEG),
      O(F_ARM, "q3[rad]", "joint 3", RP_DEG), O(F_ARM, "q4[rad]", "joint 4", RP_DEG),
      O(F_ARM, "q5[rad]", "joint 5", RP_DEG), O(F_ARM, "q6[rad]", "joint 6", RP_DEG)}}}},
  {"cg", "Composite centre of gravity in B",
   "The CG of airframe plus arm in the body frame B (x forward, y right, z down; origin O at the "
   "airframe's own CG): the paper's Figure 5.",
   {{"CG (m)", 0, {S(F_ARM, "c_x[m]", "c_x", 1), S(F_ARM, "c_y[m]", "c_y", 1),
                   S(F_ARM, "c_z[m]", "c_z", 1)}}}},
  {"inertia", "Inertia about the composite CG, axes of B",
   "Moments and products (tensor elements) of the inertia about the composite CG: the paper's "
   "Figures 7 to 12.",
   {{"moments (kg m^2)", 0, {S(F_ARM, "J_c_xx[kg m^2]", "J_{xx}", 1), S(F_ARM, "J_c_yy[kg m^2]", "J_{yy}", 1),
                             S(F_ARM, "J_c_zz[kg m^2]", "J_{zz}", 1)}},
    {"products (kg m^2)", 0, {S(F_ARM, "J_c_xy[kg m^2]", "J_{xy}", 1),
                              S(F_ARM, "J_c_xz[kg m^2]", "J_{xz}", 1),
                              S(F_ARM, "J_c_yz[kg m^2]", "J_{yz}", 1)}}}},
  {"disturbance", "Disturbance wrench of the arm on the airframe (in B)",
   "Force and moment about O that the moving arm exerts on the airframe: the paper's Figure 13.",
   {{"force (N)", 0, {S(F_ARM, "F_dist_x[N]", "F_x", 1), S(F_ARM, "F_dist_y[N]", "F_y", 1),
                      S(F_ARM, "F_dist_z[N]", "F_z", 1)}},
    {"moment about O (N m)", 0, {S(F_ARM, "M_dist_x[N m]", "M_x", 1), S(F_ARM, "M_dist_y[N m]", "M_y", 1),
                         S(F_ARM, "M_dist_z[N m]", "M_z", 1)}}}},
};

#define RP_N_PLOTS ((int)(sizeof plots / sizeof plots[0]))

/* the references drawn dashed in a plot's first panel: loops 1 altitude .. 4 yaw, 0 ends */
static const struct {
  const char *plot;
  int loops[4];
} plot_refs[] = {{"altitude", {1}}, {"attitude", {2, 3, 4}}};

/* the reference loops of panel k of plot p (a list ending in 0) */
static const int *panel_refs(int p, int k)
{
  static const int none[4] = {0};
  for (size_t i = 0; k == 0 && i < sizeof plot_refs / sizeof plot_refs[0]; i++)
    if (strcmp(plot_refs[i].plot, plots[p].name) == 0)
      return plot_refs[i].loops;
  return none;
}

/* a CSV file's header and its rows */
typedef struct {
  char path[PATH_MAX];       /* DIR/NAME.csv */
  char header[16384];        /* the header line, cut into cells */
  char *cell[RP_MAX_COLS];   /* header cells */
  int n_cols;
  int t_col;                 /* index of t[s] */
  cli_table tab;             /* the rows */
} rp_file;

/* a plotted line and its range over the run */
typedef struct {
  int col;                   /* column index in its file, -1 if absent (optional) */
  double min, max, last;     /* plotted units */
  long n;                    /* finite values seen */
} rp_line;

/* what the figures of one loop say */
typedef struct {
  int has_step;              /* 1: its reference changes during the run */
  int rad;                   /* 1: an angle (shown in degrees) */
  double scale;              /* summary unit -> shown unit */
  double step;               /* shown unit, size of the step (0 without a scenario) */
  double t_step, response, rise, overshoot, sse, max_err; /* from summary.json, NAN if null */
  double rms;                /* shown unit, RMS error over the logged states from t_step, NAN if unknown */
  double ref_final;          /* shown unit, the reference at the end, NAN if unknown */
} rp_loop;

/* everything one report needs */
typedef struct {
  const char *dir;
  rp_file file[RP_N_FILES];
  rp_line line[RP_N_PLOTS][RP_MAX_PANELS][RP_MAX_SERIES];
  int drawn[RP_N_PLOTS];     /* 1 if the plot has at least one line */
  hx_yld sum_ld, scen_ld;    /* own the trees below */
  const hx_ynode *sum;       /* summary.json */
  const hx_ynode *scen;      /* scenario.yaml as a tree (the gains), or NULL */
  hx_scenario *sc;           /* scenario.yaml loaded (the references), or NULL without it */
  rp_loop loop[4];           /* the loops' figures */
} rp_report;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim report DIR [--quiet]\n"
          "\n"
          "An HTML page of a run's output folder (the --out DIR of hexsim run), DIR/report.html:\n"
          "what ran (scenario, controller and gains, integrator, settings, hexsim version and\n"
          "commit, dates), the step-response figures of the loops whose reference steps and the\n"
          "hold figures (largest and RMS error) of the others, interactive plots (dygraphs: drag\n"
          "to zoom, double-click to reset, values under the cursor) of altitude and attitude with\n"
          "their references, horizontal drift, control signals, rotor speeds, joint angles,\n"
          "composite CG, inertia and the arm's disturbance wrench, and every quantity's range.\n"
          "The data is inlined and dygraphs copied into DIR/dygraphs/: the page works offline.\n"
          "\n"
          "  --quiet   no closing line (errors are still printed)\n"
          "\n"
          "Needs Debian's libjs-dygraphs. Columns are found by their header cells (\"roll[rad]\");\n"
          "an error names the file and what is missing.\n");
}

/* ---- numbers ---- */

/* v with `decimals` decimals; values that round to zero are "0", never "-0" */
static void fmt_fixed(char *buf, size_t len, double v, int decimals)
{
  if (!isfinite(v)) {
    snprintf(buf, len, "-");
    return;
  }
  if (fabs(v) < 0.5 * pow(10, -decimals))
    v = 0;
  snprintf(buf, len, "%.*f", decimals, v);
  if (strspn(buf, "-0.") == strlen(buf) && buf[0] == '-')
    memmove(buf, buf + 1, strlen(buf));
}

/* decimals giving 4 significant digits of the larger of |a| and |b| (0..6) */
static int decimals_for(double a, double b)
{
  double m = fmax(fabs(a), fabs(b));
  if (!(m > 0) || !isfinite(m))
    return 0;
  int d = 3 - (int)floor(log10(m));
  return d < 0 ? 0 : (d > 6 ? 6 : d);
}

/* the resolution a loop's figures are shown at: 0.1 mm, 0.001 deg */
static int loop_decimals(int rad)
{
  return rad ? 3 : 4;
}

/* ---- input ---- */

/* split a header line in place into cells; returns the count, or -1 if there are too many */
static int split_header(char *line, char **cell)
{
  int n = 0;
  line[strcspn(line, "\r\n")] = '\0';
  for (char *p = line;; p++) {
    if (n >= RP_MAX_COLS)
      return -1;
    cell[n++] = p;
    p += strcspn(p, ",");
    if (*p == '\0')
      return n;
    *p = '\0';
  }
}

/* index of the cell equal to name, or -1 */
static int find_col(const rp_file *f, const char *name)
{
  for (int i = 0; i < f->n_cols; i++)
    if (strcmp(f->cell[i], name) == 0)
      return i;
  return -1;
}

/* index of a cell with the same name as "name[unit]" but another unit, or -1 */
static int find_other_unit(const rp_file *f, const char *column)
{
  size_t n = strcspn(column, "[");
  for (int i = 0; i < f->n_cols; i++)
    if (strncmp(f->cell[i], column, n) == 0 && f->cell[i][n] == '[')
      return i;
  return -1;
}

/* open a CSV file and read its header; 0, or -1 with a message */
static int read_header(const char *dir, int which, rp_file *f)
{
  snprintf(f->path, sizeof f->path, "%s/%s", dir, file_names[which]);
  FILE *in = fopen(f->path, "r");
  if (!in) {
    cli_error(CMD, "%s: cannot read: %s (is %s the output folder of a run?)", f->path, strerror(errno), dir);
    return -1;
  }
  int ok = fgets(f->header, sizeof f->header, in) != NULL;
  fclose(in);
  if (!ok || !strchr(f->header, '\n')) {
    cli_error(CMD, "%s: %s", f->path, ok ? "header line too long" : "empty file (no header line)");
    return -1;
  }
  f->n_cols = split_header(f->header, f->cell);
  f->t_col = f->n_cols > 0 ? find_col(f, "t[s]") : -1;
  if (f->n_cols < 0 || f->t_col < 0) {
    cli_error(CMD, "%s: %s", f->path,
              f->n_cols < 0 ? "more than 256 columns" : "no column 't[s]' in the header");
    return -1;
  }
  return 0;
}

/* find the column of one series; 0, or -1 with a message naming the file and the column */
static int resolve_series(const rp_report *r, const rp_series *s, rp_line *l)
{
  const rp_file *f = &r->file[s->file];
  l->col = find_col(f, s->column);
  l->n = 0;
  if (l->col >= 0 || s->optional)
    return 0;
  int other = find_other_unit(f, s->column);
  if (other >= 0)
    cli_error(CMD, "%s: column '%s' is in another unit than '%s'", f->path, f->cell[other], s->column);
  else
    cli_error(CMD, "%s: no column '%s' in the header", f->path, s->column);
  return -1;
}

/* find every series' column; 0 or -1 */
static int resolve_all(rp_report *r)
{
  for (int p = 0; p < RP_N_PLOTS; p++) {
    r->drawn[p] = 0;
    for (int k = 0; k < RP_MAX_PANELS; k++)
      for (int i = 0; i < RP_MAX_SERIES && plots[p].panel[k].s[i].column; i++) {
        rp_line *l = &r->line[p][k][i];
        if (resolve_series(r, &plots[p].panel[k].s[i], l) != 0)
          return -1;
        r->drawn[p] |= l->col >= 0;
      }
  }
  return 0;
}

/* the rows of every file and the range of every line; 0, or -1 with a message */
static int read_rows(rp_report *r)
{
  for (int i = 0; i < RP_N_FILES; i++) {
    if (cli_table_load(CMD, r->dir, file_names[i], &r->file[i].tab) != 0)
      return -1;
    if (r->file[i].tab.n_rows == 0 || r->file[i].tab.n_cols != r->file[i].n_cols) {
      cli_error(CMD, "%s: no data rows below the header (did the run log anything?)", r->file[i].path);
      return -1;
    }
  }
  for (int p = 0; p < RP_N_PLOTS; p++)
    for (int k = 0; k < RP_MAX_PANELS; k++)
      for (int i = 0; i < RP_MAX_SERIES && plots[p].panel[k].s[i].column; i++) {
        const rp_series *s = &plots[p].panel[k].s[i];
        rp_line *l = &r->line[p][k][i];
        const cli_table *t = &r->file[s->file].tab;
        for (long row = 0; l->col >= 0 && row < t->n_rows; row++) {
          double v = s->scale * cli_table_at(t, row, l->col);
          if (!isfinite(v))
            continue;
          l->min = l->n ? fmin(l->min, v) : v;
          l->max = l->n ? fmax(l->max, v) : v;
          l->last = v;
          l->n++;
        }
      }
  return 0;
}

/* 0 if the dotted key is in the document, else -1 with "FILE:LINE: KEY: missing key", LINE that
 * of the mapping that lacks it (1 for the top level) */
static int require_key(const char *path, const hx_ynode *root, const char *key)
{
  const hx_ynode *node = root;
  int line = 1;
  for (const char *p = key; node && *p;) {
    char name[64];
    size_t n = strcspn(p, ".");
    snprintf(name, sizeof name, "%.*s", (int)n, p);
    int at = line, i = hx_ymap_find(node, name);
    if (i < 0) {
      cli_error(CMD, "%s:%d: %s: missing key", path, at, key);
      return -1;
    }
    line = node->key_line[i];
    node = node->item[i];
    p += n + (p[n] == '.');
  }
  return 0;
}

/* read summary.json; 0, or -1 with a message naming the file and the missing key */
static int read_summary(rp_report *r)
{
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/summary.json", r->dir);
  if (access(path, R_OK) != 0) {
    cli_error(CMD, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  char err[1024];
  hx_yld_init(&r->sum_ld, err, sizeof err);
  const hx_ynode *root = r->sum = hx_yload_file(&r->sum_ld, path);
  r->sum_ld.err = NULL;   /* the message buffer is this function's; no message comes after loading */
  if (!root) {
    cli_error(CMD, "%s", err);
    return -1;
  }
  static const char *const required[] = {"run_id", "scenario", "status", "metrics.altitude",
                                          "metrics.roll", "metrics.pitch", "metrics.yaw"};
  for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
    if (require_key(path, root, required[i]) != 0)
      return -1;
  return 0;
}

/* scenario.yaml, if the folder has one (older runs do not): the references and the gains */
static int read_scenario(rp_report *r)
{
  char path[PATH_MAX], err[1024];
  snprintf(path, sizeof path, "%s/scenario.yaml", r->dir);
  if (access(path, R_OK) != 0)
    return 0;
  r->sc = calloc(1, sizeof *r->sc);
  if (!r->sc || hx_scenario_load(path, NULL, 0, r->sc, err, sizeof err) != 0) {
    cli_error(CMD, "%s", r->sc ? err : "out of memory");
    return -1;
  }
  hx_yld_init(&r->scen_ld, NULL, 0);
  r->scen = hx_yload_file(&r->scen_ld, path);
  return 0;
}

/* a scalar of summary.json by path, or NULL */
static const char *sum_text(const rp_report *r, const char *path, char *buf, size_t len)
{
  const hx_ynode *n = hx_yat_path(r->sum, path);
  if (!n || !cli_yaml_text(n, buf, len) || strcmp(buf, "null") == 0)
    return NULL;
  return buf;
}

/* a number of summary.json by path, NAN when absent or null */
static double sum_num(const rp_report *r, const char *path)
{
  double v;
  const hx_ynode *n = hx_yat_path(r->sum, path);
  return n && cli_yaml_number(n, &v) == 0 ? v : NAN;
}

/* the reference of loop i at t (shown unit) */
static double ref_at(const rp_report *r, int i, double t)
{
  double v;
  hx_traj_eval(&r->sc->ref[i], t, &v, NULL, NULL);
  return v * (i ? RP_DEG : 1.0);
}

/* the figures of every loop: summary.json's, the step's size and the RMS error from state.csv */
static void loop_figures(rp_report *r)
{
  const rp_file *st = &r->file[F_STATE];
  for (int i = 0; i < 4; i++) {
    rp_loop *f = &r->loop[i];
    char path[96], unit[16];
    snprintf(path, sizeof path, "metrics.%s.unit", loop_names[i]);
    f->rad = sum_text(r, path, unit, sizeof unit) && strcmp(unit, "rad") == 0;
    f->scale = f->rad ? RP_DEG : 1.0;
#define LOOP_NUM(field, key) \
    snprintf(path, sizeof path, "metrics.%s.%s", loop_names[i], key); \
    f->field = sum_num(r, path)
    LOOP_NUM(t_step, "t_step_s");
    LOOP_NUM(response, "response_time_s");
    LOOP_NUM(rise, "rise_time_s");
    LOOP_NUM(overshoot, "overshoot");
    LOOP_NUM(sse, "steady_state_error");
    LOOP_NUM(max_err, "max_abs_error");
#undef LOOP_NUM
    f->sse *= f->scale;
    f->max_err *= f->scale;
    f->rms = f->ref_final = NAN;
    f->step = 0;
    if (!r->sc) {
      f->has_step = isfinite(f->rise) || isfinite(f->overshoot);
      continue;
    }
    double t_end = (double)r->sc->steps * r->sc->dt;
    f->ref_final = ref_at(r, i, t_end);
    f->step = f->ref_final - ref_at(r, i, 0);
    f->has_step = fabs(f->step) > 1e-9;
    int col = find_col(st, loop_columns[i]);
    double sum = 0;
    long n = 0;
    for (long row = 0; col >= 0 && row < st->tab.n_rows; row++) {
      double t = cli_table_at(&st->tab, row, st->t_col);
      double e = ref_at(r, i, t) - f->scale * cli_table_at(&st->tab, row, col);
      if (t >= (isfinite(f->t_step) ? f->t_step : 0) - 1e-9 && isfinite(e)) {
        sum += e * e;
        n++;
      }
    }
    f->rms = n ? sqrt(sum / (double)n) : NAN;
  }
}

/* read everything the page and the table need; 0, or -1 with a message */
static int load(rp_report *r)
{
  if (read_summary(r) != 0 || read_scenario(r) != 0)
    return -1;
  for (int i = 0; i < RP_N_FILES; i++)
    if (read_header(r->dir, i, &r->file[i]) != 0)
      return -1;
  if (resolve_all(r) != 0 || read_rows(r) != 0)
    return -1;
  loop_figures(r);
  return 0;
}

/* ---- the page ---- */

/* write text HTML-escaped */
static void html_text(FILE *h, const char *text)
{
  for (const char *c = text; *c; c++) {
    switch (*c) {
    case '<': fputs("&lt;", h); break;
    case '>': fputs("&gt;", h); break;
    case '&': fputs("&amp;", h); break;
    case '"': fputs("&quot;", h); break;
    default: fputc(*c, h);
    }
  }
}

/* write n characters of text HTML-escaped */
static void html_text_n(FILE *h, const char *text, size_t n)
{
  char buf[256];
  snprintf(buf, sizeof buf, "%.*s", (int)(n < sizeof buf ? n : sizeof buf - 1), text);
  html_text(h, buf);
}

/* write a label as HTML: "J_{xx}" -> J<sub>xx</sub>, "m^2" -> m<sup>2</sup> */
static void html_label(FILE *h, const char *label)
{
  const char *c = label;
  while (*c) {
    if ((*c != '_' && *c != '^') || c[1] == '\0') {
      html_text_n(h, c++, 1);
      continue;
    }
    const char *tag = *c == '_' ? "sub" : "sup";
    const char *body = c + 1;
    int braced = *body == '{';
    body += braced;
    size_t n = braced ? strcspn(body, "}") : 1;
    fprintf(h, "<%s>", tag);
    html_text_n(h, body, n);
    fprintf(h, "</%s>", tag);
    c = body + n + (braced && body[n] == '}');
  }
}

/* a label as plain text for a chart legend: "J_{xx}" -> "J_xx" */
static void js_label(FILE *h, const char *label)
{
  fputc('"', h);
  for (const char *c = label; *c; c++)
    if (*c != '{' && *c != '}' && *c != '"' && *c != '\\')
      fputc(*c, h);
  fputc('"', h);
}

/* the page's head and style */
static void html_head(FILE *h, const rp_report *r)
{
  char id[128] = "", name[128] = "";
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>hexsim report: ", h);
  html_text(h, sum_text(r, "scenario", name, sizeof name) ? name : "?");
  fputs(", run ", h);
  html_text(h, sum_text(r, "run_id", id, sizeof id) ? id : "?");
  /* every script error is counted on the page (a browser test reads it back) */
  fputs("</title>\n<script>\ndocument.documentElement.dataset.jsErrors = 0;\n"
        "window.addEventListener('error', function (e) {\n"
        "  const d = document.documentElement.dataset;\n"
        "  d.jsErrors = Number(d.jsErrors) + 1;\n"
        "  d.jsError = String(e.message || e.type);\n"
        "}, true);\n</script>\n"
        "<link rel=\"stylesheet\" href=\"dygraphs/dygraph.min.css\">\n"
        "<script src=\"dygraphs/dygraph.min.js\"></script>\n<style>\n"
        "body { font-family: sans-serif; color: #222; max-width: 1040px; margin: 2em auto;\n"
        "       padding: 0 1em; }\n"
        "table { border-collapse: collapse; margin: 0.5em 0 1.5em; }\n"
        "th, td { border: 1px solid #ccc; padding: 0.25em 0.7em; text-align: right; vertical-align: top; }\n"
        "th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }\n"
        "table.run td { text-align: left; }\n"
        "figure { margin: 1.5em 0 2.5em; } .chart { width: 1000px; height: 320px; }\n"
        ".legend { font-size: 0.85em; min-height: 1.4em; margin: 0.2em 0 0.4em; }\n"
        "figcaption { color: #555; font-size: 0.92em; margin-top: 0.3em; }\n"
        ".aborted { color: #b00; font-weight: bold; } .note { color: #555; font-size: 0.92em; }\n"
        "code { font-size: 0.95em; }\n"
        "</style>\n</head>\n<body>\n", h);
}

/* one row "name | text" of the run table, the text escaped */
static void html_kv(FILE *h, const char *key, const char *text)
{
  fprintf(h, "<tr><th>%s</th><td>", key);
  html_text(h, text && text[0] ? text : "-");
  fputs("</td></tr>\n", h);
}

/* the scalars of a mapping as "key value, ..." (nested mappings as their own lines) */
static void html_section(FILE *h, const hx_ynode *map, const char *title)
{
  char val[128];
  int any = 0;
  fprintf(h, "<tr><th>%s</th><td>", title);
  for (int i = 0; i < map->n; i++) {
    const hx_ynode *v = map->item[i];
    if (v->kind == HX_YMAP) {
      fprintf(h, "%s<b>", any++ ? "<br>" : "");
      html_text(h, map->key[i]);
      fputs("</b>:", h);
      for (int j = 0; j < v->n; j++)
        if (cli_yaml_text(v->item[j], val, sizeof val)) {
          fputs(" ", h);
          html_text(h, v->key[j]);
          fputs(" <code>", h);
          html_text(h, val);
          fputs("</code>", h);
        }
    } else if (cli_yaml_text(v, val, sizeof val)) {
      fprintf(h, "%s", any++ ? ", " : "");
      html_text(h, map->key[i]);
      fputs(" <code>", h);
      html_text(h, val);
      fputs("</code>", h);
    }
  }
  fputs(any ? "</td></tr>\n" : "-</td></tr>\n", h);
}

/* the header: what ran, how, with what, when */
static void html_run(FILE *h, const rp_report *r)
{
  char b1[512], b2[512], b3[512], line[1400];
  fputs("<h1>hexsim run report: ", h);
  html_text(h, sum_text(r, "scenario", b1, sizeof b1) ? b1 : "?");
  fputs("</h1>\n", h);
  if (r->sc && r->sc->description[0]) {
    fputs("<p>", h);
    html_text(h, r->sc->description);
    fputs("</p>\n", h);
  }
  if (!sum_text(r, "status", b1, sizeof b1) || strcmp(b1, "completed") != 0) {
    fputs("<p class=\"aborted\">The run did not complete: ", h);
    html_text(h, sum_text(r, "abort_reason", b2, sizeof b2) ? b2 : "unknown reason");
    fputs(". The plots show what was logged.</p>\n", h);
  }
  fputs("<table class=\"run\">\n", h);
  html_kv(h, "scenario", sum_text(r, "scenario", b1, sizeof b1));
  html_kv(h, "run id", sum_text(r, "run_id", b1, sizeof b1));
  html_kv(h, "status", sum_text(r, "status", b1, sizeof b1));
  html_kv(h, "controller", sum_text(r, "controller", b1, sizeof b1));
  const hx_ynode *ctl = r->scen ? hx_ymap_get(r->scen, "controller") : NULL;
  if (ctl && ctl->kind == HX_YMAP)
    html_section(h, ctl, "gains and settings");
  const hx_ynode *casc = r->scen ? hx_ymap_get(r->scen, "cascade") : NULL;
  if (casc && casc->kind == HX_YMAP)
    html_section(h, casc, "cascade");
  if (sum_text(r, "integrator.kind", b1, sizeof b1)) {
    double rtol = sum_num(r, "integrator.rtol"), atol = sum_num(r, "integrator.atol");
    double sub = sum_num(r, "integrator.substeps");
    if (strcmp(b1, "cvode") == 0)
      snprintf(line, sizeof line, "CVODE (Adams-Moulton), rtol %.3g, atol %.3g", rtol, atol);
    else
      snprintf(line, sizeof line, "%s, %.0f substep%s per step", b1, sub, sub == 1 ? "" : "s");
    html_kv(h, "integrator", line);
  }
  const hx_ynode *sets = hx_ymap_get(r->sum, "settings");
  line[0] = '\0';
  for (int i = 0; sets && sets->kind == HX_YSEQ && i < sets->n; i++)
    if (cli_yaml_text(sets->item[i], b1, sizeof b1))
      snprintf(line + strlen(line), sizeof line - strlen(line), "%s--set %s", i ? " " : "", b1);
  html_kv(h, "settings", line[0] ? line : "none (the scenario as written)");
  const char *version = sum_text(r, "hexsim.version", b1, sizeof b1);
  const char *commit = sum_text(r, "hexsim.commit", b2, sizeof b2);
  snprintf(line, sizeof line, "hexsim %s, commit %.12s%s", version ? version : "?",
           commit ? commit : "?", commit && strstr(commit, "-dirty") ? " with local changes" : "");
  html_kv(h, "version", line);
  if (sum_text(r, "launch.mode", b1, sizeof b1)) {
    double domain = sum_num(r, "launch.domain");
    snprintf(line, sizeof line, "%s", strcmp(b1, "inprocess") == 0 ? "in one process" :
             "one process per service over DDS");
    if (strcmp(b1, "inprocess") != 0 && isfinite(domain))
      snprintf(line + strlen(line), sizeof line - strlen(line), " (domain %.0f)", domain);
    if (sum_text(r, "launch.hosts[0].host", b2, sizeof b2))
      snprintf(line + strlen(line), sizeof line - strlen(line), ", logger on %s", b2);
    if (sum_text(r, "launch.only", b3, sizeof b3))
      snprintf(line + strlen(line), sizeof line - strlen(line), " (--only %s)", b3);
    html_kv(h, "launch", line);
  }
  char stamp[32];
  time_t now = time(NULL);
  struct tm tm;
  gmtime_r(&now, &tm);
  strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S UTC", &tm);
  html_kv(h, "run finished", sum_text(r, "finished_utc", b1, sizeof b1));
  html_kv(h, "report written", stamp);
  double steps = sum_num(r, "steps"), planned = sum_num(r, "steps_planned"), dt = sum_num(r, "dt_s");
  snprintf(line, sizeof line, "%.0f of %.0f steps of %g s, %g s simulated; logged every %.0f steps",
           steps, planned, dt, sum_num(r, "sim_time_s"), sum_num(r, "log_every"));
  html_kv(h, "steps", line);
  double wall = sum_num(r, "wall_time_s"), rate = sum_num(r, "steps_per_s");
  fmt_fixed(b1, sizeof b1, wall, wall < 10 ? 2 : 1);
  snprintf(line, sizeof line, "%s s (%.0f steps/s)", b1, rate);
  html_kv(h, "wall time", line);
  fputs("</table>\n", h);
}

/* one figure cell: the value at the loop's resolution (or `decimals` if >= 0), or "-" */
static void html_fig(FILE *h, double v, int decimals)
{
  char buf[64];
  fmt_fixed(buf, sizeof buf, v, decimals);
  fprintf(h, "<td>%s</td>", buf);
}

/* the step-response figures of the loops that step, the hold figures of the others */
static void html_metrics(FILE *h, const rp_report *r)
{
  int n_step = 0;
  for (int i = 0; i < 4; i++)
    n_step += r->loop[i].has_step;
  if (n_step) {
    fputs("<h2>Step responses</h2>\n<p class=\"note\">From summary.json, in the layout of the "
          "paper's Table 6, for the loops whose reference steps. Response time: 2 % settling; "
          "rise time: 10 % to 90 %; steady-state error: reference minus the mean of the last 10 % of "
          "the run; '-': the loop did not settle or rise.</p>\n<table>\n<tr><th>loop</th><th>unit</th>"
          "<th>step</th><th>at (s)</th><th>response time (s)</th><th>rise time (s)</th>"
          "<th>overshoot (%)</th><th>steady-state error</th><th>largest |error|</th></tr>\n", h);
    for (int i = 0; i < 4; i++) {
      const rp_loop *f = &r->loop[i];
      if (!f->has_step)
        continue;
      int d = loop_decimals(f->rad);
      fprintf(h, "<tr><td>%s</td><td>%s</td>", loop_names[i], f->rad ? "deg" : "m");
      html_fig(h, r->sc ? f->step : NAN, d);
      html_fig(h, f->t_step, 3);
      html_fig(h, f->response, 3);
      html_fig(h, f->rise, 3);
      html_fig(h, 100 * f->overshoot, 2);
      html_fig(h, f->sse, d);
      html_fig(h, f->max_err, d);
      fputs("</tr>\n", h);
    }
    fputs("</table>\n", h);
  }
  if (n_step < 4) {
    fputs("<h2>Holds</h2>\n<p class=\"note\">The loops whose reference stays put: how far the output "
          "strays from it. Largest |error| from summary.json; RMS error over the logged states; final "
          "error: reference minus the mean of the last 10 % of the run.</p>\n<table>\n<tr><th>loop</th>"
          "<th>unit</th><th>reference</th><th>largest |error|</th><th>RMS error</th><th>final error</th>"
          "</tr>\n", h);
    for (int i = 0; i < 4; i++) {
      const rp_loop *f = &r->loop[i];
      if (f->has_step)
        continue;
      int d = loop_decimals(f->rad);
      fprintf(h, "<tr><td>%s</td><td>%s</td>", loop_names[i], f->rad ? "deg" : "m");
      html_fig(h, f->ref_final, d);
      html_fig(h, f->max_err, d);
      html_fig(h, f->rms, d);
      html_fig(h, f->sse, d);
      fputs("</tr>\n", h);
    }
    fputs("</table>\n", h);
  }
}

/* rows to skip between drawn points, so that no line has more than RP_MAX_POINTS */
static long every(long rows)
{
  return rows > RP_MAX_POINTS ? (rows + RP_MAX_POINTS - 1) / RP_MAX_POINTS : 1;
}

/* one panel as a chart: a div, its legend, and its data and options for the drawing script */
static void html_chart(FILE *h, const rp_report *r, int p, int k)
{
  const rp_panel *pn = &plots[p].panel[k];
  int file = pn->s[0].file;
  const rp_file *f = &r->file[file];
  fprintf(h, "<div class=\"chart\" id=\"chart-%s-%d\"></div><div class=\"legend\" id=\"legend-%s-%d\">"
          "</div>\n<script>\nhexsimCharts.push({id: \"%s-%d\", ylabel: ", plots[p].name, k, plots[p].name,
          k, plots[p].name, k);
  js_label(h, pn->ylabel);
  fprintf(h, ", stepPlot: %s, labels: [\"t (s)\"", pn->held ? "true" : "false");
  for (int i = 0; i < RP_MAX_SERIES && pn->s[i].column; i++)
    if (r->line[p][k][i].col >= 0) {
      fputs(", ", h);
      js_label(h, pn->s[i].label);
    }
  const int *refs = panel_refs(p, k);
  int n_ref = 0;
  for (int j = 0; r->sc && j < 4 && refs[j]; j++, n_ref++)
    fprintf(h, ", \"%s reference\"", loop_names[refs[j] - 1]);
  fputs("], refs: ", h);
  fprintf(h, "%d, data: [\n", n_ref);
  long step = every(f->tab.n_rows);
  for (long row = 0; row < f->tab.n_rows; row += step) {
    double t = cli_table_at(&f->tab, row, f->t_col);
    fprintf(h, "[%.9g", t);
    for (int i = 0; i < RP_MAX_SERIES && pn->s[i].column; i++) {
      int col = r->line[p][k][i].col;
      if (col < 0)
        continue;
      double v = pn->s[i].scale * cli_table_at(&f->tab, row, col);
      if (isfinite(v))
        fprintf(h, ",%.7g", v);
      else
        fputs(",null", h);
    }
    for (int j = 0; j < n_ref; j++)
      fprintf(h, ",%.7g", ref_at(r, refs[j] - 1, t));
    fputs(row + step < f->tab.n_rows ? "],\n" : "]\n", h);
  }
  fputs("]});\n</script>\n", h);
}

/* one plot: its panels as charts, with the caption */
static void html_figure(FILE *h, const rp_report *r, int p)
{
  const rp_plot *pl = &plots[p];
  fprintf(h, "<figure id=\"%s\">\n<h3>", pl->name);
  html_text(h, pl->title);
  fputs("</h3>\n", h);
  for (int k = 0; k < RP_MAX_PANELS && pl->panel[k].ylabel; k++)
    html_chart(h, r, p, k);
  fputs("<figcaption>", h);
  html_label(h, pl->caption);
  fputs("</figcaption>\n</figure>\n", h);
}

/* the ranges of every plotted quantity, each to 4 significant digits of its larger end */
static void html_ranges(FILE *h, const rp_report *r)
{
  fputs("<h2>Ranges over the run</h2>\n<table>\n<tr><th>quantity</th><th>unit</th><th>min</th>"
        "<th>max</th><th>final</th><th>file</th></tr>\n", h);
  for (int p = 0; p < RP_N_PLOTS; p++)
    for (int k = 0; k < RP_MAX_PANELS; k++)
      for (int i = 0; i < RP_MAX_SERIES && plots[p].panel[k].s[i].column; i++) {
        const rp_series *s = &plots[p].panel[k].s[i];
        const rp_line *l = &r->line[p][k][i];
        if (l->col < 0)
          continue;
        char unit[64], a[48], b[48], c[48];
        const char *u = strchr(s->column, '[');
        snprintf(unit, sizeof unit, "%.*s", u ? (int)strcspn(u + 1, "]") : 1, u ? u + 1 : "-");
        fputs("<tr><td>", h);
        html_label(h, s->label);
        fputs("</td><td>", h);
        html_label(h, s->scale == RP_DEG ? "deg" : unit);
        int d = decimals_for(l->min, l->max);
        fmt_fixed(a, sizeof a, l->n ? l->min : NAN, d);
        fmt_fixed(b, sizeof b, l->n ? l->max : NAN, d);
        fmt_fixed(c, sizeof c, l->n ? l->last : NAN, d);
        fprintf(h, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n", a, b, c, file_names[s->file]);
      }
  fputs("</table>\n", h);
}

/* the script that draws every chart, and checks that each one put ink on its canvas */
static void html_draw_script(FILE *h)
{
  fputs("<script>\n"
        "(function () {\n"
        "  const colours = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b',\n"
        "                   '#e377c2', '#17becf'];\n"
        "  let drawn = 0, inked = 0;\n"
        "  for (const c of hexsimCharts) {\n"
        "    const n = c.labels.length - 1, series = {};\n"
        "    const cols = [];\n"
        "    for (let i = 0; i < n; i++) {\n"
        "      const ref = i >= n - c.refs;\n"
        "      /* a reference: dashed, in the colour of the quantity it is for */\n"
        "      cols.push(colours[(ref ? i - (n - c.refs) : i) % colours.length]);\n"
        "      if (ref) series[c.labels[i + 1]] = {strokePattern: [7, 4], strokeWidth: 1.2};\n"
        "    }\n"
        "    const el = document.getElementById('chart-' + c.id);\n"
        "    const g = new Dygraph(el, c.data, {\n"
        "      labels: c.labels, ylabel: c.ylabel, xlabel: 't (s)', stepPlot: c.stepPlot,\n"
        "      colors: cols, series: series, strokeWidth: 1.5, legend: 'always',\n"
        "      labelsDiv: document.getElementById('legend-' + c.id), labelsSeparateLines: false,\n"
        "      digitsAfterDecimal: 4, axisLabelWidth: 60, connectSeparatedPoints: true});\n"
        "    drawn++;\n"
        "    /* the chart's ink: pixels of the plotted lines on its canvases */\n"
        "    let ink = 0;\n"
        "    for (const cv of el.querySelectorAll('canvas')) {\n"
        "      const px = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;\n"
        "      for (let i = 0; i < px.length; i += 4)\n"
        "        if (px[i + 3] > 0 && Math.max(px[i], px[i + 1], px[i + 2]) - Math.min(px[i], px[i + 1], px[i + 2]) > 60) ink++;\n"
        "    }\n"
        "    el.dataset.ink = ink;\n"
        "    inked += ink > 200;\n"
        "  }\n"
        "  document.body.dataset.charts = drawn;\n"
        "  document.body.dataset.chartsInked = inked;\n"
        "})();\n"
        "</script>\n", h);
}

/* dygraphs into DIR/dygraphs/, so the page needs nothing outside its folder; 0 or -1 */
static int copy_dygraphs(const char *dir)
{
  char d[PATH_MAX], to[PATH_MAX + 32];
  snprintf(d, sizeof d, "%s/dygraphs", dir);
  if (mkdir(d, 0755) != 0 && errno != EEXIST) {
    cli_error(CMD, "cannot create %s: %s", d, strerror(errno));
    return -1;
  }
  static const char *const files[] = {"dygraph.min.js", "dygraph.min.css"};
  for (int i = 0; i < 2; i++) {
    char from[PATH_MAX];
    snprintf(from, sizeof from, "%s/%s", RP_DYGRAPHS, files[i]);
    snprintf(to, sizeof to, "%s/%s", d, files[i]);
    if (access(from, R_OK) != 0) {
      cli_error(CMD, "%s: %s (install Debian's libjs-dygraphs)", from, strerror(errno));
      return -1;
    }
    if (cli_copy_file(CMD, from, to) != 0)
      return -1;
  }
  return 0;
}

/* write report.html; 0 or -1 */
static int write_html(const rp_report *r, const char *path)
{
  FILE *h = fopen(path, "w");
  if (!h) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  html_head(h, r);
  html_run(h, r);
  html_metrics(h, r);
  fputs("<h2>Plots</h2>\n<p class=\"note\">Drag across a chart to zoom (shift-drag to pan), "
        "double-click to zoom out; the legend shows the values under the cursor. Dashed: the "
        "references.</p>\n<p>", h);
  for (int p = 0; p < RP_N_PLOTS; p++)
    if (r->drawn[p]) {
      fprintf(h, "<a href=\"#%s\">", plots[p].name);
      html_text(h, plots[p].name);
      fputs("</a> ", h);
    }
  fputs("</p>\n<script>const hexsimCharts = [];</script>\n", h);
  for (int p = 0; p < RP_N_PLOTS; p++)
    if (r->drawn[p])
      html_figure(h, r, p);
  html_ranges(h, r);
  html_draw_script(h);
  fputs("<p class=\"note\">Written by hexsim report from summary.json, scenario.yaml, state.csv, "
        "arm.csv and command.csv in this folder; charts by dygraphs (dygraphs/).</p>\n"
        "</body>\n</html>\n", h);
  if (fclose(h) != 0) {
    cli_error(CMD, "error writing %s", path);
    return -1;
  }
  return 0;
}

/* number of plots drawn */
static int n_drawn(const rp_report *r)
{
  int n = 0;
  for (int p = 0; p < RP_N_PLOTS; p++)
    n += r->drawn[p];
  return n;
}

/* a report over dir with its trailing slashes cut; NULL when out of memory */
static rp_report *report_new(const char *dir, char *clean, size_t len)
{
  rp_report *r = calloc(1, sizeof *r);
  if (!r) {
    cli_error(CMD, "out of memory");
    return NULL;
  }
  snprintf(clean, len, "%s", dir);
  for (size_t n = strlen(clean); n > 1 && clean[n - 1] == '/'; n--)
    clean[n - 1] = '\0';
  r->dir = clean;
  return r;
}

/* free a report */
static void report_free(rp_report *r)
{
  for (int i = 0; i < RP_N_FILES; i++)
    cli_table_free(&r->file[i].tab);
  hx_yld_free(&r->sum_ld);   /* a loader never started is all zeros: nothing to free */
  hx_yld_free(&r->scen_ld);
  free(r->sc);
  free(r);
}

/* the report of a run's output folder; see cli.h */
int cli_report_write(const char *dir, int quiet)
{
  char clean[PATH_MAX], html[PATH_MAX + 16];
  rp_report *r = report_new(dir, clean, sizeof clean);
  if (!r)
    return -1;
  snprintf(html, sizeof html, "%s/report.html", r->dir);
  int rc = load(r) == 0 && copy_dygraphs(r->dir) == 0 && write_html(r, html) == 0 ? 0 : -1;
  if (rc == 0 && !quiet)
    printf("report: %s (%d plots)\n", html, n_drawn(r));
  report_free(r);
  return rc;
}

/* one figure of the closing table, right-aligned in width w */
static void text_fig(FILE *out, double v, int decimals, int w)
{
  char buf[64];
  fmt_fixed(buf, sizeof buf, v, decimals);
  fprintf(out, " %*s", w, buf);
}

int cli_report_table(const char *dir, FILE *out)
{
  char clean[PATH_MAX];
  rp_report *r = report_new(dir, clean, sizeof clean);
  if (!r)
    return -1;
  int rc = load(r);
  int n_step = 0;
  for (int i = 0; rc == 0 && i < 4; i++)
    n_step += r->loop[i].has_step;
  if (rc == 0 && n_step) {
    fprintf(out, "\n%-9s %4s %10s %8s %18s %14s %14s %19s %16s\n", "step", "unit", "step", "at (s)",
            "response time (s)", "rise time (s)", "overshoot (%)", "steady-state error",
            "largest |error|");
    for (int i = 0; i < 4; i++) {
      const rp_loop *f = &r->loop[i];
      if (!f->has_step)
        continue;
      int d = loop_decimals(f->rad);
      fprintf(out, "%-9s %4s", loop_names[i], f->rad ? "deg" : "m");
      text_fig(out, r->sc ? f->step : NAN, d, 10);
      text_fig(out, f->t_step, 3, 8);
      text_fig(out, f->response, 3, 18);
      text_fig(out, f->rise, 3, 14);
      text_fig(out, 100 * f->overshoot, 2, 14);
      text_fig(out, f->sse, d, 19);
      text_fig(out, f->max_err, d, 16);
      fputc('\n', out);
    }
  }
  if (rc == 0 && n_step < 4) {
    fprintf(out, "\n%-9s %4s %10s %16s %10s %12s\n", "hold", "unit", "reference", "largest |error|",
            "RMS error", "final error");
    for (int i = 0; i < 4; i++) {
      const rp_loop *f = &r->loop[i];
      if (f->has_step)
        continue;
      int d = loop_decimals(f->rad);
      fprintf(out, "%-9s %4s", loop_names[i], f->rad ? "deg" : "m");
      text_fig(out, f->ref_final, d, 10);
      text_fig(out, f->max_err, d, 16);
      text_fig(out, f->rms, d, 10);
      text_fig(out, f->sse, d, 12);
      fputc('\n', out);
    }
  }
  if (rc == 0)
    fprintf(out, "(as in report.html: response time 2 %% settling, '-' where a loop did not settle or "
                 "rise; final error: reference minus the mean of the last 10 %% of the run)\n");
  report_free(r);
  return rc;
}

/* `hexsim report`: see usage() */
int cli_report_main(int argc, char **argv)
{
  static const struct option longopts[] = {
    {"quiet", no_argument, NULL, 'q'}, {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
  int quiet = 0, ch;
  optind = 1;
  while ((ch = getopt_long(argc, argv, "hq", longopts, NULL)) != -1) {
    if (ch == 'h') {
      usage(stdout);
      return 0;
    }
    if (ch != 'q') {
      usage(stderr);
      return CLI_EXIT_USAGE;
    }
    quiet = 1;
  }
  if (optind != argc - 1) {
    cli_error(CMD, "expected one DIR, the output folder of a run");
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  return cli_report_write(argv[optind], quiet) == 0 ? 0 : 1;
}
