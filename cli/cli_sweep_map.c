/* cli_sweep_map: the maps, sweep.html and the envelope document of a sweep's sweep.csv.
 *
 * A map is one controller's grid over two swept keys: each cell the worst (largest) envelope
 * margin of that controller's points there (over any other swept key), a point that did not
 * complete counted as MARGIN_CAP; the envelope's edge is the contour where the margin is 1,
 * drawn by gnuplot between the cells (linear interpolation). Without an envelope the cells hold
 * the largest tilt and no edge is drawn.
 */
#include "cli.h"
#include "hx_sweep.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define CMD "sweep"
#define PATH_BUF (PATH_MAX + 64)   /* a folder given by the user and a file name in it */
#define MAX_COLS 64
#define MAX_VALS HX_SWEEP_MAX_VALUES
#define MAX_CTL 32
#define MARGIN_CAP 2.0           /* the colour scale's top: twice the envelope, or did not complete */
#define RESULT_COLS 13           /* status .. pass: the columns after the controller */

/* the rows of sweep.csv, split */
typedef struct {
  int n_cols;                    /* header columns */
  char *col[MAX_COLS];           /* their names */
  int ctl_col;                   /* the controller's column; the swept keys are 1..ctl_col-1 */
  long n;                        /* rows */
  char ***cell;                  /* [n][n_cols] fields */
  char *text;                    /* the file (the fields point into it) */
} table;

/* the envelope's limits (envelope.txt); inf: none */
typedef struct {
  int set;                       /* 1 if the scenario has an envelope */
  double tilt_deg, pos_m, sat_s; /* limits */
  char scenario[128];            /* the scenario's name */
  int random;                    /* 1: the points were drawn at random (no grid to map) */
} limits;

/* one map: a controller's cells */
typedef struct {
  char label[HX_SWEEP_TEXT];     /* the controller */
  double z[MAX_VALS][MAX_VALS];  /* [ix][iy], NAN: no point */
  int ok[MAX_VALS][MAX_VALS];    /* 1: every point of the cell completed and passed */
  long row[MAX_VALS][MAX_VALS];  /* the worst row of the cell, -1: none */
} ctl_map;

/* ------------------------------------------------------------ reading */

/* read and split DIR/sweep.csv; 0, or -1 with a message */
static int table_read(const char *dir, table *t)
{
  char path[PATH_BUF];
  memset(t, 0, sizeof *t);
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) {
    cli_error(CMD, "cannot read %s: %s", path, strerror(errno));
    return -1;
  }
  long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
  rewind(f);
  t->text = size >= 0 ? malloc((size_t)size + 1) : NULL;
  size_t got = t->text ? fread(t->text, 1, (size_t)size, f) : 0;
  fclose(f);
  if (!t->text || (long)got != size)
    return (cli_error(CMD, "cannot read %s", path), -1);
  t->text[got] = '\0';
  long lines = 0;
  for (char *p = t->text; *p; p++)
    lines += *p == '\n';
  t->cell = calloc((size_t)(lines > 0 ? lines : 1), sizeof *t->cell);
  char *save = NULL, *line = strtok_r(t->text, "\n", &save);
  if (!line || !t->cell)
    return (cli_error(CMD, "%s: empty", path), -1);
  t->n_cols = hx_sweep_csv_split(line, t->col, MAX_COLS);
  t->ctl_col = -1;
  for (int i = 0; i < t->n_cols; i++)
    if (strcmp(t->col[i], "controller") == 0)
      t->ctl_col = i;
  if (t->ctl_col < 1 || t->n_cols != t->ctl_col + 1 + RESULT_COLS)
    return (cli_error(CMD, "%s:1: not the header of a sweep", path), -1);
  while ((line = strtok_r(NULL, "\n", &save))) {
    char **fields = calloc(MAX_COLS, sizeof *fields);
    if (!fields || hx_sweep_csv_split(line, fields, MAX_COLS) != t->n_cols) {
      free(fields);
      return (cli_error(CMD, "%s:%ld: not a row of %d columns", path, t->n + 2, t->n_cols), -1);
    }
    t->cell[t->n++] = fields;
  }
  return 0;
}

/* free a table */
static void table_free(table *t)
{
  for (long i = 0; i < t->n; i++)
    free(t->cell[i]);
  free(t->cell);
  free(t->text);
}

/* the field of row r in column name (the result columns by their offset after the controller) */
static const char *field(const table *t, long r, int result_col)
{
  return t->cell[r][t->ctl_col + 1 + result_col];
}

/* the result columns' offsets */
enum { C_STATUS = 0, C_REASON, C_STEPS, C_TILT, C_POS_RMSE, C_POS_MAX, C_ATT_RMSE, C_ATT_MAX, C_ALT_MAX,
       C_SAT, C_EFFORT, C_MARGIN, C_PASS };

/* DIR/envelope.txt */
static void limits_read(const char *dir, limits *lim)
{
  char path[PATH_BUF], line[256];
  memset(lim, 0, sizeof *lim);
  lim->tilt_deg = lim->pos_m = lim->sat_s = INFINITY;
  snprintf(path, sizeof path, "%s/envelope.txt", dir);
  FILE *f = fopen(path, "r");
  while (f && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = '\0';
    lim->set |= sscanf(line, "max_tilt_deg=%lf", &lim->tilt_deg) == 1;
    sscanf(line, "max_position_error_m=%lf", &lim->pos_m);
    sscanf(line, "max_saturation_s=%lf", &lim->sat_s);
    lim->random |= strcmp(line, "points=random") == 0;
    if (strncmp(line, "scenario=", 9) == 0)
      snprintf(lim->scenario, sizeof lim->scenario, "%.127s", line + 9);
  }
  if (f)
    fclose(f);
}

/* ------------------------------------------------------------ maps */

/* the distinct values of column c in order, sorted by number when every one is a number */
static int axis_values(const table *t, int c, const char *vals[MAX_VALS])
{
  int n = 0;
  for (long r = 0; r < t->n; r++) {
    int seen = 0;
    for (int i = 0; i < n && !seen; i++)
      seen = strcmp(vals[i], t->cell[r][c]) == 0;
    if (!seen && n < MAX_VALS)
      vals[n++] = t->cell[r][c];
  }
  int numeric = 1;
  for (int i = 0; i < n && numeric; i++) {
    char *end;
    strtod(vals[i], &end);
    numeric = end != vals[i] && *end == '\0';
  }
  for (int i = 1; numeric && i < n; i++)   // insertion sort: a few values
    for (int j = i; j > 0 && strtod(vals[j - 1], NULL) > strtod(vals[j], NULL); j--) {
      const char *s = vals[j];
      vals[j] = vals[j - 1];
      vals[j - 1] = s;
    }
  return n;
}

/* index of text in vals, or -1 */
static int index_of(const char *const *vals, int n, const char *text)
{
  for (int i = 0; i < n; i++)
    if (strcmp(vals[i], text) == 0)
      return i;
  return -1;
}

/* the value a row puts in its cell: its margin (MARGIN_CAP if it did not complete), or without an
 * envelope its largest tilt */
static double cell_value(const table *t, long r, const limits *lim)
{
  const char *v = field(t, r, lim->set ? C_MARGIN : C_TILT);
  if (strcmp(field(t, r, C_STATUS), "completed") != 0 || !v[0])
    return lim->set ? MARGIN_CAP : NAN;
  double z = strtod(v, NULL);
  return lim->set ? fmin(z, MARGIN_CAP) : z;
}

/* the cells of controller label */
static void fill_map(const table *t, const limits *lim, int cx, int cy, const char *const *xv, int nx,
                     const char *const *yv, int ny, ctl_map *m)
{
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      m->z[i][j] = NAN;
      m->ok[i][j] = 1;
      m->row[i][j] = -1;
    }
  for (long r = 0; r < t->n; r++) {
    if (strcmp(t->cell[r][t->ctl_col], m->label) != 0)
      continue;
    int i = index_of(xv, nx, t->cell[r][cx]), j = index_of(yv, ny, t->cell[r][cy]);
    if (i < 0 || j < 0)
      continue;
    double z = cell_value(t, r, lim);
    if (m->row[i][j] < 0 || z > m->z[i][j] || isnan(z)) {
      m->z[i][j] = z;
      m->row[i][j] = r;
    }
    m->ok[i][j] &= strcmp(field(t, r, C_PASS), "yes") == 0;
  }
}

/* a file name of a label: letters, digits, '-', '_', '.' kept, others '_' */
static void file_name(const char *label, char *buf, size_t len)
{
  size_t k = 0;
  for (const char *p = label; *p && k + 1 < len; p++)
    buf[k++] = (char)((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
                      *p == '-' || *p == '_' || *p == '.' ? *p : '_');
  buf[k] = '\0';
}

/* gnuplot tics ("v0" 0, "v1" 1, ...) */
static void tics(FILE *f, const char *axis, const char *const *vals, int n)
{
  fprintf(f, "set %stics (", axis);
  for (int i = 0; i < n; i++)
    fprintf(f, "%s\"%s\" %d", i ? ", " : "", vals[i], i);
  fprintf(f, ")\n");
}

/* write maps/NAME.dat and maps/NAME.gp for one controller and run gnuplot; 0 or -1 */
static int draw_map(const char *dir, const ctl_map *m, const limits *lim, const char *kx, const char *ky,
                    const char *const *xv, int nx, const char *const *yv, int ny)
{
  char maps[PATH_BUF], name[HX_SWEEP_TEXT], path[PATH_BUF + HX_SWEEP_TEXT + 8];
  snprintf(maps, sizeof maps, "%s/maps", dir);
  file_name(m->label, name, sizeof name);
  snprintf(path, sizeof path, "%s/%s.dat", maps, name);
  FILE *f = fopen(path, "w");
  if (!f)
    return (cli_error(CMD, "cannot write %s: %s", path, strerror(errno)), -1);
  for (int i = 0; i < nx; i++) {
    for (int j = 0; j < ny; j++)
      fprintf(f, "%d %d %.6g\n", i, j, isnan(m->z[i][j]) ? (lim->set ? MARGIN_CAP : 0) : m->z[i][j]);
    fputc('\n', f);
  }
  if (fclose(f) != 0)
    return (cli_error(CMD, "cannot write %s", path), -1);
  snprintf(path, sizeof path, "%s/%s.gp", maps, name);
  if (!(f = fopen(path, "w")))
    return (cli_error(CMD, "cannot write %s: %s", path, strerror(errno)), -1);
  fprintf(f, "# drawn by hexsim sweep from %s.dat: one cell per point, the envelope's edge at margin 1\n", name);
  if (lim->set) {
    fprintf(f, "set contour base\nset cntrparam levels discrete 1\nunset surface\nset view map\n");
    fprintf(f, "set table '%s-edge.dat'\nsplot '%s.dat' using 1:2:3 with lines\nunset table\nunset contour\n",
            name, name);
    fprintf(f, "set cbrange [0:%g]\nset palette defined (0 '#1a9850', 0.5 '#91cf60', 1 '#fee08b', 1.01 '#fc8d59', "
            "%g '#d73027')\n", MARGIN_CAP, MARGIN_CAP);
    fprintf(f, "set cblabel 'envelope margin: largest figure / limit (> 1 outside; %g: did not complete)'\n",
            MARGIN_CAP);
  } else {
    fprintf(f, "set palette defined (0 '#1a9850', 1 '#fee08b', 2 '#d73027')\nset cblabel 'largest tilt (deg)'\n");
  }
  fprintf(f, "set xrange [-0.5:%g]\nset yrange [-0.5:%g]\n", nx - 0.5, ny - 0.5);
  tics(f, "x", xv, nx);
  tics(f, "y", yv, ny);
  fprintf(f, "set xlabel '%s' noenhanced\nset ylabel '%s' noenhanced\n", kx, ky);
  fprintf(f, "set title '%s: %s' noenhanced\nset key top left opaque\n", lim->scenario, m->label);
  for (int term = 0; term < 2; term++) {
    fprintf(f, term == 0 ? "set terminal pngcairo size 640,480 font 'Sans,9' background '#ffffff'\n"
                         : "set terminal svg size 640,480 font 'Sans,9' background '#ffffff'\n");
    fprintf(f, "set output '%s.%s'\n", name, term == 0 ? "png" : "svg");
    fprintf(f, "plot '%s.dat' using 1:2:3 with image notitle, '' using 1:2:(sprintf('%%.2f', $3)) with labels "
            "notitle", name);
    if (lim->set)
      fprintf(f, ", '%s-edge.dat' using 1:2 with lines lw 3 lc rgb 'black' title 'envelope edge (margin 1)'",
              name);
    fprintf(f, "\nunset output\n");
  }
  if (fclose(f) != 0)
    return (cli_error(CMD, "cannot write %s", path), -1);
  snprintf(path, sizeof path, "%s.gp", name);
  return cli_gnuplot(CMD, maps, path);
}

/* ------------------------------------------------------------ pages */

/* the envelope's limits as a sentence */
static void limits_text(const limits *lim, char *buf, size_t len)
{
  if (!lim->set) {
    snprintf(buf, len, "the scenario has no envelope");
    return;
  }
  snprintf(buf, len, "tilt at most %g deg, position error at most %g m, rotor saturation at most %g s",
           lim->tilt_deg, lim->pos_m, lim->sat_s);
}

/* DIR/sweep.html: the maps and every row */
static int write_html(const char *dir, const table *t, const limits *lim, char labels[][HX_SWEEP_TEXT],
                      int n_ctl, int maps)
{
  char path[PATH_BUF], name[HX_SWEEP_TEXT], lt[256];
  snprintf(path, sizeof path, "%s/sweep.html", dir);
  FILE *f = fopen(path, "w");
  if (!f)
    return (cli_error(CMD, "cannot write %s: %s", path, strerror(errno)), -1);
  limits_text(lim, lt, sizeof lt);
  fprintf(f, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sweep: %s</title>\n<style>"
          "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;font-size:85%%}"
          "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}.yes{background:#d9f0d3}"
          ".no{background:#f4cccc}.bad{background:#eeeeee}</style></head><body>\n", lim->scenario);
  fprintf(f, "<h1>Sweep of %s</h1>\n<p>%ld points. Envelope: %s.</p>\n", lim->scenario, t->n, lt);
  for (int c = 0; maps && c < n_ctl; c++) {
    file_name(labels[c], name, sizeof name);
    fprintf(f, "<a href=\"maps/%s.svg\"><img src=\"maps/%s.png\" alt=\"%s\"></a>\n", name, name, labels[c]);
  }
  fprintf(f, "<table>\n<tr>");
  for (int i = 0; i < t->n_cols; i++)
    fprintf(f, "<th>%s</th>", t->col[i]);
  fprintf(f, "</tr>\n");
  for (long r = 0; r < t->n; r++) {
    const char *pass = field(t, r, C_PASS), *st = field(t, r, C_STATUS);
    fprintf(f, "<tr class=\"%s\">", strcmp(st, "completed") != 0 ? "bad" : pass);
    for (int i = 0; i < t->n_cols; i++) {
      fputs("<td>", f);
      for (const char *p = t->cell[r][i]; *p; p++)
        fputs(*p == '<' ? "&lt;" : *p == '>' ? "&gt;" : *p == '&' ? "&amp;" : (char[2]){*p, 0}, f);
      fputs("</td>", f);
    }
    fprintf(f, "</tr>\n");
  }
  fprintf(f, "</table>\n</body></html>\n");
  if (fclose(f) != 0)
    return (cli_error(CMD, "cannot write %s", path), -1);
  return 0;
}

/* which limit a row's figures break first (the largest ratio), for the document */
static const char *binding_limit(const table *t, long r, const limits *lim)
{
  if (strcmp(field(t, r, C_STATUS), "completed") != 0)
    return field(t, r, C_STATUS);
  double rt = strtod(field(t, r, C_TILT), NULL) / lim->tilt_deg;
  double rp = strtod(field(t, r, C_POS_MAX), NULL) / lim->pos_m;
  double rs = lim->sat_s > 0 ? strtod(field(t, r, C_SAT), NULL) / lim->sat_s : INFINITY;
  return rt >= rp && rt >= rs ? "tilt" : rp >= rs ? "position error" : "saturation";
}

/* where a controller's envelope ends along x at each y: the last x of an unbroken run of passing
 * cells from the first */
static void doc_edge_table(FILE *f, const table *t, const limits *lim, const ctl_map *maps, int n_ctl,
                           const char *kx, const char *ky, const char *const *xv, int nx, const char *const *yv, int ny)
{
  fprintf(f, "| controller |");
  for (int j = 0; j < ny; j++)
    fprintf(f, " %s = %s |", ky, yv[j]);
  fprintf(f, "\n| --- |");
  for (int j = 0; j < ny; j++)
    fprintf(f, " --- |");
  fprintf(f, "\n");
  for (int c = 0; c < n_ctl; c++) {
    fprintf(f, "| %s |", maps[c].label);
    for (int j = 0; j < ny; j++) {
      int i = 0;
      while (i < nx && maps[c].row[i][j] >= 0 && maps[c].ok[i][j])
        i++;
      if (i == nx)
        fprintf(f, " holds to %s |", xv[nx - 1]);
      else if (maps[c].row[i][j] < 0)
        fprintf(f, " no point at %s |", xv[i]);
      else if (i == 0)
        fprintf(f, " breaks at %s already (%s) |", xv[0], binding_limit(t, maps[c].row[0][j], lim));
      else
        fprintf(f, " holds to %s, breaks at %s (%s) |", xv[i - 1], xv[i], binding_limit(t, maps[c].row[i][j], lim));
    }
    fprintf(f, "\n");
  }
  (void)kx;
}

/* the margins of one controller as a table, x across, y down: each cell's worst point, in bold
 * when the cell fails, its status when it did not complete */
static void doc_margin_table(FILE *f, const table *t, const ctl_map *m, const char *kx, const char *ky,
                             const char *const *xv, int nx, const char *const *yv, int ny)
{
  fprintf(f, "| %s \\\\ %s |", ky, kx);
  for (int i = 0; i < nx; i++)
    fprintf(f, " %s |", xv[i]);
  fprintf(f, "\n| --- |");
  for (int i = 0; i < nx; i++)
    fprintf(f, " --- |");
  fprintf(f, "\n");
  for (int j = 0; j < ny; j++) {
    fprintf(f, "| %s |", yv[j]);
    for (int i = 0; i < nx; i++) {
      long r = m->row[i][j];
      char text[64];
      if (r < 0 || strcmp(field(t, r, C_STATUS), "completed") != 0)
        snprintf(text, sizeof text, "%s", r < 0 ? "" : field(t, r, C_STATUS));
      else
        snprintf(text, sizeof text, "%.2f", strtod(field(t, r, C_MARGIN), NULL));
      fprintf(f, r >= 0 && !m->ok[i][j] ? " **%s** |" : " %s |", text);
    }
    fprintf(f, "\n");
  }
}

/* the Markdown document, its maps copied beside it into DOCDIR/DOCNAME/ */
static int write_doc(const char *dir, const char *doc, const table *t, const limits *lim, const ctl_map *maps,
                     int n_ctl, const char *kx, const char *ky, const char *const *xv, int nx,
                     const char *const *yv, int ny, char *const *args, int nargs)
{
  char base[PATH_BUF], sub[PATH_BUF], subname[PATH_BUF], from[PATH_BUF + 2 * HX_SWEEP_TEXT],
       to[PATH_BUF + 2 * HX_SWEEP_TEXT], name[HX_SWEEP_TEXT], lt[256];
  snprintf(base, sizeof base, "%s", doc);
  char *dot = strrchr(base, '.'), *slash = strrchr(base, '/');
  if (dot && (!slash || dot > slash))
    *dot = '\0';
  snprintf(sub, sizeof sub, "%s", base);
  snprintf(subname, sizeof subname, "%s", slash ? strrchr(base, '/') + 1 : base);
  if (cli_make_dirs(CMD, sub) < 0)
    return -1;
  for (int c = 0; c < n_ctl; c++)
    for (int e = 0; e < 2; e++) {
      file_name(maps[c].label, name, sizeof name);
      snprintf(from, sizeof from, "%s/maps/%s.%s", dir, name, e ? "svg" : "png");
      snprintf(to, sizeof to, "%s/%s.%s", sub, name, e ? "svg" : "png");
      if (cli_copy_file(CMD, from, to) < 0)
        return -1;
    }
  FILE *f = fopen(doc, "w");
  if (!f)
    return (cli_error(CMD, "cannot write %s: %s", doc, strerror(errno)), -1);
  limits_text(lim, lt, sizeof lt);
  fprintf(f, "# Stability envelope: %s\n\n", lim->scenario);
  fprintf(f, "Generated by `hexsim sweep` (do not edit; run the command below again instead):\n\n    hexsim");
  for (int i = 0; i < nargs; i++)
    fprintf(f, " %s", args[i]);
  fprintf(f, "\n\nEvery point is one run in process of the scenario with the point's settings; it passes "
          "when it completes and stays inside the scenario's envelope: %s, over the whole run. "
          "A point's *margin* is its largest figure divided by its limit (at most 1: inside). "
          "The figures of every point are in the sweep's `sweep.csv` and `sweep.html`.\n\n", lt);
  fprintf(f, "## Where each controller's envelope ends\n\n");
  fprintf(f, "Along `%s` at each `%s`: the last value of an unbroken run of passing points from the "
          "first, and the limit the first failing point breaks.\n\n", kx, ky);
  doc_edge_table(f, t, lim, maps, n_ctl, kx, ky, xv, nx, yv, ny);
  for (int c = 0; c < n_ctl; c++) {
    file_name(maps[c].label, name, sizeof name);
    fprintf(f, "\n## %s\n\n![%s](%s/%s.png)\n\n([SVG](%s/%s.svg)) Margins (the map's colours stop at %.0f), "
            "the failing points in bold:\n\n", maps[c].label, maps[c].label, subname, name, subname, name,
            MARGIN_CAP);
    doc_margin_table(f, t, &maps[c], kx, ky, xv, nx, yv, ny);
  }
  if (fclose(f) != 0)
    return (cli_error(CMD, "cannot write %s", doc), -1);
  printf("hexsim sweep: %s and its maps in %s/\n", doc, sub);
  return 0;
}

/* ------------------------------------------------------------ entry */

/* the columns of the map's two keys; 0, or -1 with a message */
static int map_columns(const table *t, const char *map, int *cx, int *cy)
{
  if (!map) {
    *cx = 1;
    *cy = 2;
    return t->ctl_col > 2 ? 0 : 1;
  }
  char kx[HX_SWEEP_TEXT];
  const char *comma = strchr(map, ',');
  snprintf(kx, sizeof kx, "%.*s", comma ? (int)(comma - map) : 0, map);
  *cx = *cy = -1;
  for (int i = 1; comma && i < t->ctl_col; i++) {
    if (strcmp(t->col[i], kx) == 0)
      *cx = i;
    if (strcmp(t->col[i], comma + 1) == 0)
      *cy = i;
  }
  if (*cx < 0 || *cy < 0 || *cx == *cy)
    return (cli_error(CMD, "--map takes two different swept keys KX,KY (got '%s')", map), -1);
  return 0;
}

int cli_sweep_report(const char *dir, const char *map, const char *doc, char *const *args, int nargs)
{
  table t;
  limits lim;
  char maps_dir[PATH_BUF], labels[MAX_CTL][HX_SWEEP_TEXT];
  const char *xv[MAX_VALS], *yv[MAX_VALS];
  int cx, cy, n_ctl = 0, rc = table_read(dir, &t);
  limits_read(dir, &lim);
  int no_map = rc == 0 ? (lim.random ? 1 : map_columns(&t, map, &cx, &cy)) : -1;
  if (rc < 0 || no_map < 0) {
    table_free(&t);
    return -1;
  }
  for (long r = 0; r < t.n && n_ctl < MAX_CTL; r++) {
    int seen = 0;
    for (int c = 0; c < n_ctl && !seen; c++)
      seen = strcmp(labels[c], t.cell[r][t.ctl_col]) == 0;
    if (!seen)
      snprintf(labels[n_ctl++], HX_SWEEP_TEXT, "%s", t.cell[r][t.ctl_col]);
  }
  ctl_map *maps = no_map ? NULL : calloc((size_t)(n_ctl > 0 ? n_ctl : 1), sizeof *maps);
  int nx = no_map ? 0 : axis_values(&t, cx, xv), ny = no_map ? 0 : axis_values(&t, cy, yv);
  snprintf(maps_dir, sizeof maps_dir, "%s/maps", dir);
  if (!no_map && (!maps || (mkdir(maps_dir, 0777) < 0 && errno != EEXIST)))
    rc = (cli_error(CMD, "cannot create %s", maps_dir), -1);
  for (int c = 0; rc == 0 && !no_map && c < n_ctl; c++) {
    memcpy(maps[c].label, labels[c], sizeof maps[c].label);
    fill_map(&t, &lim, cx, cy, xv, nx, yv, ny, &maps[c]);
    rc = draw_map(dir, &maps[c], &lim, t.col[cx], t.col[cy], xv, nx, yv, ny);
  }
  if (rc == 0)
    rc = write_html(dir, &t, &lim, labels, n_ctl, !no_map);
  if (rc == 0 && doc && no_map)
    rc = (cli_error(CMD, "--doc needs a map: two swept keys"), -1);
  if (rc == 0 && doc)
    rc = write_doc(dir, doc, &t, &lim, maps, n_ctl, t.col[cx], t.col[cy], xv, nx, yv, ny, args, nargs);
  if (rc == 0)
    printf("hexsim sweep: %s/sweep.html%s\n", dir, !no_map ? "" : lim.random ? " (no maps: random points)"
                                                                 : " (no maps: fewer than two swept keys)");
  free(maps);
  table_free(&t);
  return rc;
}
