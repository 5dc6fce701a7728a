/* cli_report: `hexsim report DIR`, the plots and an HTML page of a run's output folder.
 *
 * It reads summary.json (common/yaml) and the CSV files' headers, finds every plotted column by
 * its header cell "name[unit]" (so a column's position does not matter, and its unit is
 * checked before it is scaled), scans the rows for each quantity's range, writes one gnuplot
 * script DIR/plots/plots.gp (re-runnable by hand: cd DIR/plots && gnuplot plots.gp), runs
 * gnuplot on it for PNG (pngcairo) and SVG, and writes DIR/report.html: the run, the
 * step-response figures, every plot, and the ranges, with relative links only.
 */
#include "cli.h"
#include "cli_yaml.h"
#include "hx_yoverlay.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define CMD "report"
#define RP_MAX_SERIES 8     /* lines in one panel */
#define RP_MAX_PANELS 2     /* panels in one plot */
#define RP_MAX_COLS 256     /* columns of a CSV file */
#define RP_MAX_POINTS 4000  /* points drawn per line, at most (rows are decimated beyond) */
#define RP_DEG 57.295779513082323
#define RP_N_FILES 3

/* the CSV files of a run */
enum { F_STATE, F_ARM, F_COMMAND };
static const char *const file_names[RP_N_FILES] = {"state.csv", "arm.csv", "command.csv"};

/* one line of a panel: a CSV column, scaled to the plotted unit */
typedef struct {
  int file;              /* F_STATE, F_ARM or F_COMMAND */
  const char *column;    /* header cell, "roll[rad]" */
  const char *label;     /* legend, gnuplot enhanced text ("u_T", "J_{xx}") */
  double scale;          /* plotted value = scale * column */
  int optional;          /* 1: left out when the column is absent (rotors 4-8, joints) */
} rp_series;

/* one panel of a plot */
typedef struct {
  const char *ylabel;    /* y axis, with its unit */
  int held;              /* 1: draw as steps (commands held between controller updates) */
  rp_series s[RP_MAX_SERIES];
} rp_panel;

/* one plot: a PNG and an SVG named after it */
typedef struct {
  const char *name;      /* file stem */
  const char *title;     /* title, gnuplot enhanced text */
  const char *caption;   /* one sentence for report.html */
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

/* a CSV file's header and what the scan found */
typedef struct {
  char path[PATH_MAX];       /* DIR/NAME.csv */
  char header[16384];        /* the header line, cut into cells */
  char *cell[RP_MAX_COLS];   /* header cells */
  int n_cols;
  int t_col;                 /* index of t[s] */
  long rows;                 /* data rows */
} rp_file;

/* a plotted line and its range over the run */
typedef struct {
  int col;                   /* column index in its file, -1 if absent (optional) */
  double min, max, last;     /* plotted units */
  long n;                    /* finite values seen */
} rp_line;

/* summary.json's figures */
typedef struct {
  char run_id[128], scenario[128], status[32], reason[512];
  char steps[32], steps_planned[32], dt[32], sim_time[32], wall_time[32], rate[32], log_every[32];
  hx_yld ld;                 /* owns the tree, kept for the metrics */
  hx_ynode *root;            /* summary.json as a tree */
} rp_summary;

/* everything one report needs */
typedef struct {
  const char *dir;
  rp_file file[RP_N_FILES];
  rp_line line[RP_N_PLOTS][RP_MAX_PANELS][RP_MAX_SERIES];
  int drawn[RP_N_PLOTS];     /* 1 if the plot has at least one line */
  rp_summary sum;
} rp_report;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim report DIR [--quiet]\n"
          "\n"
          "Plots and an HTML page of a run's output folder (the --out DIR of hexsim run):\n"
          "altitude, attitude, horizontal drift, control signals, rotor speeds, joint angles,\n"
          "composite CG, inertia, and the arm's disturbance wrench, each as DIR/plots/NAME.png\n"
          "(pngcairo) and DIR/plots/NAME.svg, drawn by gnuplot; and DIR/report.html with the\n"
          "run, the step-response figures of summary.json (angles in degrees) and every\n"
          "quantity's range. The page has relative links only, so the folder can be moved.\n"
          "DIR/plots/plots.gp is the gnuplot script (cd DIR/plots && gnuplot plots.gp redraws).\n"
          "\n"
          "  --quiet   no progress and no closing line (errors are still printed)\n"
          "\n"
          "Needs gnuplot with the pngcairo and svg terminals (Debian: gnuplot-nox). Columns are\n"
          "found by their header cells (\"roll[rad]\"); an error names the file and what is missing.\n");
}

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

/* the value of column col of a data row (strtod of that field; NAN if empty or absent) */
static double field(const char *row, int col)
{
  const char *p = row;
  for (int i = 0; i < col && p; i++) {
    p = strchr(p, ',');
    p = p ? p + 1 : NULL;
  }
  if (!p || *p == ',' || *p == '\n' || *p == '\0')
    return NAN;
  char *end;
  double v = strtod(p, &end);
  return end == p ? NAN : v;
}

/* fold one row of a file into the ranges of every line drawn from it */
static void fold_row(rp_report *r, int which, const char *row)
{
  for (int p = 0; p < RP_N_PLOTS; p++)
    for (int k = 0; k < RP_MAX_PANELS; k++)
      for (int i = 0; i < RP_MAX_SERIES && plots[p].panel[k].s[i].column; i++) {
        const rp_series *s = &plots[p].panel[k].s[i];
        rp_line *l = &r->line[p][k][i];
        if (s->file != which || l->col < 0)
          continue;
        double v = s->scale * field(row, l->col);
        if (!isfinite(v))
          continue;
        l->min = l->n ? fmin(l->min, v) : v;
        l->max = l->n ? fmax(l->max, v) : v;
        l->last = v;
        l->n++;
      }
}

/* scan a file's data rows; 0, or -1 with a message when it has none */
static int scan_file(rp_report *r, int which)
{
  rp_file *f = &r->file[which];
  FILE *in = fopen(f->path, "r");
  if (!in) {
    cli_error(CMD, "%s: cannot read: %s", f->path, strerror(errno));
    return -1;
  }
  char *row = NULL;
  size_t cap = 0;
  f->rows = 0;
  for (long n = 0; getline(&row, &cap, in) > 0; n++)
    if (n > 0) {
      fold_row(r, which, row);
      f->rows++;
    }
  free(row);
  fclose(in);
  if (f->rows == 0) {
    cli_error(CMD, "%s: no data rows below the header (did the run log anything?)", f->path);
    return -1;
  }
  return 0;
}

/* a scalar of summary.json at a path into buf ("-" when absent or null; numbers to 6 digits) */
static void summary_text(const hx_ynode *root, const char *path, char *buf, size_t len)
{
  const hx_ynode *n = hx_yat_path(root, path);
  double v;
  if (!cli_yaml_text(n, buf, len) || strcmp(buf, "null") == 0 || buf[0] == '\0')
    snprintf(buf, len, "-");
  else if (n->plain && cli_yaml_number(n, &v) == 0)
    snprintf(buf, len, "%.6g", v);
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
static int read_summary(const char *dir, rp_summary *s)
{
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  if (access(path, R_OK) != 0) {
    cli_error(CMD, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  char err[1024];
  hx_yld_init(&s->ld, err, sizeof err);
  const hx_ynode *root = s->root = hx_yload_file(&s->ld, path);
  s->ld.err = NULL;   // the message buffer is this function's; no message comes after loading
  if (!root) {
    cli_error(CMD, "%s", err);
    return -1;
  }
  static const char *const required[] = {"run_id", "scenario", "status", "metrics.altitude",
                                          "metrics.roll", "metrics.pitch", "metrics.yaw"};
  for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
    if (require_key(path, root, required[i]) != 0)
      return -1;
  summary_text(root, "run_id", s->run_id, sizeof s->run_id);
  summary_text(root, "scenario", s->scenario, sizeof s->scenario);
  summary_text(root, "status", s->status, sizeof s->status);
  summary_text(root, "abort_reason", s->reason, sizeof s->reason);
  summary_text(root, "steps", s->steps, sizeof s->steps);
  summary_text(root, "steps_planned", s->steps_planned, sizeof s->steps_planned);
  summary_text(root, "dt_s", s->dt, sizeof s->dt);
  summary_text(root, "sim_time_s", s->sim_time, sizeof s->sim_time);
  summary_text(root, "wall_time_s", s->wall_time, sizeof s->wall_time);
  summary_text(root, "steps_per_s", s->rate, sizeof s->rate);
  summary_text(root, "log_every", s->log_every, sizeof s->log_every);
  return 0;
}

/* mkdir, accepting an existing directory; 0 or -1 with a message */
static int make_dir(const char *path)
{
  if (mkdir(path, 0755) != 0 && errno != EEXIST) {
    cli_error(CMD, "cannot create %s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* quote text for a gnuplot single-quoted string */
static void gp_string(FILE *gp, const char *text)
{
  fputc('\'', gp);
  for (const char *c = text; *c; c++) {
    if (*c == '\'')
      fputc('\'', gp);
    fputc(*c, gp);
  }
  fputc('\'', gp);
}

/* the settings every plot shares */
static void gp_preamble(FILE *gp, const rp_report *r)
{
  fprintf(gp, "# Written by hexsim report from the run in the folder above this one.\n"
              "# Redraw with: cd plots && gnuplot plots.gp\n"
              "set datafile separator comma\n"
              "set encoding utf8\n"
              "set grid xtics ytics lw 1 lc rgb '#d8d8d8'\n"
              "set border lw 1 lc rgb '#404040'\n"
              "set key outside right top vertical Left reverse noautotitle spacing 1.2\n"
              "set autoscale xfix\n"
              "set offsets 0, 0, graph 0.05, graph 0.05\n"
              "set lmargin at screen 0.10\n"
              "set rmargin at screen 0.85\n"
              "set title font ',12'\n"
              "set xlabel 't (s)'\n");
  static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                        "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  for (int i = 0; i < 8; i++)
    fprintf(gp, "set linetype %d lc rgb '%s' lw 1.5 dt solid\n", i + 1, colours[i]);
  fprintf(gp, "# scenario %s, run %s\n", r->sum.scenario, r->sum.run_id);
}

/* rows to skip between drawn points of a file, so that no line has more than RP_MAX_POINTS */
static long every(const rp_file *f)
{
  return f->rows > RP_MAX_POINTS ? (f->rows + RP_MAX_POINTS - 1) / RP_MAX_POINTS : 1;
}

/* the plot command of one panel */
static void gp_panel(FILE *gp, const rp_report *r, int p, int k)
{
  const rp_panel *pn = &plots[p].panel[k];
  int first = 1;
  fprintf(gp, "set ylabel ");
  gp_string(gp, pn->ylabel);
  fprintf(gp, "\nplot ");
  for (int i = 0; i < RP_MAX_SERIES && pn->s[i].column; i++) {
    const rp_series *s = &pn->s[i];
    const rp_line *l = &r->line[p][k][i];
    if (l->col < 0)
      continue;
    const rp_file *f = &r->file[s->file];
    fprintf(gp, "%s'../%s' skip 1 every %ld using %d:", first ? "" : ", \\\n     ", file_names[s->file],
            every(f), f->t_col + 1);
    if (s->scale == 1.0)
      fprintf(gp, "%d", l->col + 1);
    else
      fprintf(gp, "(%.17g*$%d)", s->scale, l->col + 1);
    fprintf(gp, " with %s lt %d title ", pn->held ? "steps" : "lines", i + 1);
    gp_string(gp, s->label);
    first = 0;
  }
  fprintf(gp, "\n");
}

/* one plot in the current terminal: a single panel, or a multiplot of panels */
static void gp_body(FILE *gp, const rp_report *r, int p)
{
  int n = plots[p].panel[1].ylabel ? 2 : 1;
  char title[256];
  size_t used = (size_t)snprintf(title, sizeof title, "%s  (", plots[p].title);
  for (const char *c = r->sum.scenario; *c && used + 3 < sizeof title; c++) {
    if (strchr("_^{}@&~\\", *c))
      title[used++] = '\\';   /* a literal character in gnuplot's enhanced text */
    title[used++] = *c;
  }
  snprintf(title + used, sizeof title - used, ")");
  if (n == 1) {
    fprintf(gp, "set title ");
    gp_string(gp, title);
    fprintf(gp, "\n");
    gp_panel(gp, r, p, 0);
    return;
  }
  fprintf(gp, "set multiplot layout %d,1 title ", n);
  gp_string(gp, title);
  fprintf(gp, " font ',12'\nunset title\n");
  for (int k = 0; k < n; k++) {
    if (k < n - 1)
      fprintf(gp, "unset xlabel\n");
    else
      fprintf(gp, "set xlabel 't (s)'\n");
    gp_panel(gp, r, p, k);
  }
  fprintf(gp, "unset multiplot\nset xlabel 't (s)'\n");
}

/* write plots.gp: every drawn plot as PNG then SVG; 0 or -1 */
static int write_script(const rp_report *r, const char *path)
{
  FILE *gp = fopen(path, "w");
  if (!gp) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  gp_preamble(gp, r);
  for (int p = 0; p < RP_N_PLOTS; p++) {
    if (!r->drawn[p])
      continue;
    int height = plots[p].panel[1].ylabel ? 680 : 440;
    fprintf(gp, "\n# %s\n", plots[p].name);
    fprintf(gp, "set terminal pngcairo size 1000,%d enhanced font 'Sans,10' background '#ffffff'\n", height);
    fprintf(gp, "set output '%s.png'\n", plots[p].name);
    gp_body(gp, r, p);
    fprintf(gp, "set terminal svg size 1000,%d dynamic enhanced font 'Sans,10' "
                "background '#ffffff'\n", height);
    fprintf(gp, "set output '%s.svg'\n", plots[p].name);
    gp_body(gp, r, p);
    fprintf(gp, "unset output\n");
  }
  if (fclose(gp) != 0) {
    cli_error(CMD, "error writing %s", path);
    return -1;
  }
  return 0;
}

/* check that gnuplot wrote every image; 0, or -1 naming the first one missing */
static int check_images(const rp_report *r, const char *plots_dir)
{
  for (int p = 0; p < RP_N_PLOTS; p++)
    for (int e = 0; e < 2 && r->drawn[p]; e++) {
      char path[PATH_MAX + 32];
      struct stat st;
      snprintf(path, sizeof path, "%s/%s.%s", plots_dir, plots[p].name, e ? "svg" : "png");
      if (stat(path, &st) != 0 || st.st_size == 0) {
        cli_error(CMD, "%s: gnuplot did not write it (see %s/gnuplot.log)", path, plots_dir);
        return -1;
      }
    }
  return 0;
}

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

/* write a gnuplot enhanced-text label as HTML: "J_{xx}" -> J<sub>xx</sub>, "m^2" -> m<sup>2</sup> */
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

/* the page's head and style */
static void html_head(FILE *h, const rp_report *r)
{
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>hexsim report: ", h);
  html_text(h, r->sum.scenario);
  fputs(", run ", h);
  html_text(h, r->sum.run_id);
  fputs("</title>\n<style>\n"
        "body { font-family: sans-serif; color: #222; max-width: 1040px; margin: 2em auto;\n"
        "       padding: 0 1em; }\n"
        "table { border-collapse: collapse; margin: 0.5em 0 1.5em; }\n"
        "th, td { border: 1px solid #ccc; padding: 0.25em 0.7em; text-align: right; }\n"
        "th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }\n"
        "figure { margin: 1.5em 0 2.5em; } img { max-width: 100%; height: auto; border: 1px solid #eee; }\n"
        "figcaption { color: #555; font-size: 0.92em; margin-top: 0.3em; }\n"
        ".aborted { color: #b00; font-weight: bold; } .note { color: #555; font-size: 0.92em; }\n"
        "</style>\n</head>\n<body>\n", h);
}

/* one row "name | value" of the run table */
static void html_kv(FILE *h, const char *key, const char *value, const char *unit)
{
  fprintf(h, "<tr><th>%s</th><td>", key);
  html_text(h, value);
  fprintf(h, "%s%s</td></tr>\n", strcmp(value, "-") && unit[0] ? " " : "", strcmp(value, "-") ? unit : "");
}

/* the run table */
static void html_run(FILE *h, const rp_report *r)
{
  const rp_summary *s = &r->sum;
  fputs("<h1>hexsim run report: ", h);
  html_text(h, s->scenario);
  fputs("</h1>\n", h);
  if (strcmp(s->status, "completed") != 0) {
    fputs("<p class=\"aborted\">The run did not complete: ", h);
    html_text(h, s->reason);
    fputs(". The plots show what was logged.</p>\n", h);
  }
  fputs("<table>\n", h);
  html_kv(h, "scenario", s->scenario, "");
  html_kv(h, "run id", s->run_id, "");
  html_kv(h, "status", s->status, "");
  html_kv(h, "steps done", s->steps, "");
  html_kv(h, "steps planned", s->steps_planned, "");
  html_kv(h, "base step dt", s->dt, "s");
  html_kv(h, "simulated time", s->sim_time, "s");
  html_kv(h, "wall time", s->wall_time, "s");
  html_kv(h, "speed", s->rate, "steps/s");
  html_kv(h, "logged every", s->log_every, "steps");
  fputs("</table>\n", h);
}

/* one metric cell: the value scaled, or "-" */
static void html_metric(FILE *h, const hx_ynode *loop, const char *key, double scale, const char *fmt)
{
  double v;
  fputs("<td>", h);
  if (cli_yaml_number(hx_ymap_get(loop, key), &v) == 0)
    fprintf(h, fmt, scale * v);
  else
    fputs("-", h);
  fputs("</td>", h);
}

/* the step-response figures of summary.json, angles in degrees */
static void html_metrics(FILE *h, const rp_report *r)
{
  static const char *const loops[] = {"altitude", "roll", "pitch", "yaw"};
  const hx_ynode *metrics = hx_ymap_get(r->sum.root, "metrics");
  fputs("<h2>Step-response figures</h2>\n<p class=\"note\">From summary.json, in the layout of the "
        "paper's Table 6. Response time: 2 % settling; steady-state error: reference minus the mean "
        "of the last 10 % of the run; '-': the loop did not settle, or its step was zero.</p>\n"
        "<table>\n<tr><th>loop</th><th>unit</th><th>response time (s)</th><th>rise time (s)</th>"
        "<th>overshoot (%)</th><th>steady-state error</th><th>largest |error|</th>"
        "<th>step at (s)</th></tr>\n", h);
  for (int i = 0; i < 4; i++) {
    const hx_ynode *loop = hx_ymap_get(metrics, loops[i]);
    char unit[16];
    if (!cli_yaml_text(hx_ymap_get(loop, "unit"), unit, sizeof unit))
      snprintf(unit, sizeof unit, "?");
    int rad = strcmp(unit, "rad") == 0;
    fprintf(h, "<tr><td>%s</td><td>%s</td>", loops[i], rad ? "deg" : unit);
    html_metric(h, loop, "response_time_s", 1.0, "%.3f");
    html_metric(h, loop, "rise_time_s", 1.0, "%.3f");
    html_metric(h, loop, "overshoot", 100.0, "%.2f");
    html_metric(h, loop, "steady_state_error", rad ? RP_DEG : 1.0, "%.5g");
    html_metric(h, loop, "max_abs_error", rad ? RP_DEG : 1.0, "%.5g");
    html_metric(h, loop, "t_step_s", 1.0, "%.3g");
    fputs("</tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* one figure: the PNG, linked to the SVG, with its caption */
static void html_figure(FILE *h, int p)
{
  const rp_plot *pl = &plots[p];
  fprintf(h, "<figure id=\"%s\">\n<a href=\"plots/%s.svg\"><img src=\"plots/%s.png\" alt=\"", pl->name,
          pl->name, pl->name);
  html_text(h, pl->title);
  fprintf(h, "\" width=\"1000\"></a>\n<figcaption>");
  html_label(h, pl->caption);
  fprintf(h, " (<a href=\"plots/%s.svg\">SVG</a>, <a href=\"plots/%s.png\">PNG</a>)"
             "</figcaption>\n</figure>\n",
          pl->name, pl->name);
}

/* the ranges of every plotted quantity */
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
        char unit[64];
        const char *u = strchr(s->column, '[');
        snprintf(unit, sizeof unit, "%.*s", u ? (int)strcspn(u + 1, "]") : 1, u ? u + 1 : "-");
        fputs("<tr><td>", h);
        html_label(h, s->label);
        fprintf(h, "</td><td>%s</td>", s->scale == RP_DEG ? "deg" : unit);
        if (l->n)
          fprintf(h, "<td>%.6g</td><td>%.6g</td><td>%.6g</td>", l->min, l->max, l->last);
        else
          fputs("<td>-</td><td>-</td><td>-</td>", h);
        fprintf(h, "<td>%s</td></tr>\n", file_names[s->file]);
      }
  fputs("</table>\n", h);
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
  fputs("<h2>Plots</h2>\n<p>", h);
  for (int p = 0; p < RP_N_PLOTS; p++)
    if (r->drawn[p]) {
      fprintf(h, "<a href=\"#%s\">", plots[p].name);
      html_text(h, plots[p].name);
      fputs("</a> ", h);
    }
  fputs("</p>\n", h);
  for (int p = 0; p < RP_N_PLOTS; p++)
    if (r->drawn[p])
      html_figure(h, p);
  html_ranges(h, r);
  fputs("<p class=\"note\">Written by hexsim report. Plots: gnuplot, from state.csv, arm.csv and "
        "command.csv in this folder (plots/plots.gp redraws them).</p>\n</body>\n</html>\n", h);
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

/* read everything, draw, write the page */
static int report(rp_report *r, int quiet)
{
  char plots_dir[PATH_MAX], script[PATH_MAX + 16], html[PATH_MAX + 16];
  if (read_summary(r->dir, &r->sum) != 0)
    return -1;
  for (int i = 0; i < RP_N_FILES; i++)
    if (read_header(r->dir, i, &r->file[i]) != 0)
      return -1;
  if (resolve_all(r) != 0)
    return -1;
  for (int i = 0; i < RP_N_FILES; i++)
    if (scan_file(r, i) != 0)
      return -1;
  snprintf(plots_dir, sizeof plots_dir, "%s/plots", r->dir);
  snprintf(script, sizeof script, "%s/plots.gp", plots_dir);
  snprintf(html, sizeof html, "%s/report.html", r->dir);
  if (make_dir(plots_dir) != 0 || write_script(r, script) != 0)
    return -1;
  if (!quiet)
    fprintf(stderr, "hexsim report: drawing %d plots (PNG and SVG) with gnuplot ...\n", n_drawn(r));
  if (cli_gnuplot(CMD, plots_dir, "plots.gp") != 0 || check_images(r, plots_dir) != 0 ||
      write_html(r, html) != 0)
    return -1;
  char log[PATH_MAX + 16];
  snprintf(log, sizeof log, "%s/gnuplot.log", plots_dir);
  unlink(log);
  if (!quiet)
    printf("report: %s (%d plots in %s)\n", html, n_drawn(r), plots_dir);
  return 0;
}

/* the report of a run's output folder; see cli.h */
int cli_report_write(const char *dir, int quiet)
{
  rp_report *r = calloc(1, sizeof *r);
  if (!r) {
    cli_error(CMD, "out of memory");
    return -1;
  }
  char clean[PATH_MAX];
  snprintf(clean, sizeof clean, "%s", dir);
  for (size_t n = strlen(clean); n > 1 && clean[n - 1] == '/'; n--)
    clean[n - 1] = '\0';
  r->dir = clean;
  int rc = report(r, quiet);
  hx_yld_free(&r->sum.ld);
  free(r);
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
