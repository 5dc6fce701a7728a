/* hx_compare: figures that compare controllers on one scenario (see the header). */
#include "hx_compare.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_math.h"

#define CSV_MAX_FIELDS 128   /* columns of a run's CSV that are looked at, at most */
#define MOVING_RATE 1e-9     /* rad/s, a joint rate above this is motion */

void hx_compare_begin(const hx_compare_cfg *cfg, hx_compare_acc *acc)
{
  (void)cfg;
  memset(acc, 0, sizeof(*acc));
}

/* 1 if t is in the window */
static int in_window(const hx_compare_cfg *cfg, double t)
{
  return t >= cfg->t0 && t <= cfg->t1;
}

void hx_compare_state(const hx_compare_cfg *cfg, hx_compare_acc *acc, double t, const double pos[3],
                      const double pos_ref[3], const double q[4], const double q_ref[4])
{
  if (!in_window(cfg, t))
    return;
  double e2 = 0, dot = 0;
  for (int i = 0; i < 3; i++)
    e2 += (pos[i] - pos_ref[i]) * (pos[i] - pos_ref[i]);
  for (int i = 0; i < 4; i++)
    dot += q[i] * q_ref[i];
  double att = 2.0 * acos(fmin(fabs(dot), 1.0));
  double alt_err = fabs(pos[2] - pos_ref[2]);
  double tilt = acos(fmax(-1.0, fmin(1.0, 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]))));
  acc->sum_pos2 += e2;
  acc->sum_alt2 += alt_err * alt_err;
  acc->sum_att2 += att * att;
  acc->n_state++;
  acc->att_max = fmax(acc->att_max, att);
  acc->pos_max = fmax(acc->pos_max, sqrt(e2));
  acc->alt_max = fmax(acc->alt_max, alt_err);
  acc->tilt_max = fmax(acc->tilt_max, tilt);
}

/* effort and saturation of the held command over [its start, t], clipped to the window */
static void hold_until(const hx_compare_cfg *cfg, hx_compare_acc *acc, double t)
{
  if (!acc->have_cmd)
    return;
  double span = fmin(t, cfg->t1) - fmax(acc->t_cmd, cfg->t0);
  if (span > 0) {
    acc->effort += acc->cmd_effort * span;
    acc->sat_time += acc->cmd_sat ? span : 0;
  }
}

void hx_compare_cmd(const hx_compare_cfg *cfg, hx_compare_acc *acc, double t, const double *omega)
{
  hold_until(cfg, acc, t);
  acc->have_cmd = 1;
  acc->t_cmd = t;
  acc->cmd_effort = 0;
  acc->cmd_sat = 0;
  for (int i = 0; i < cfg->n_rotors; i++) {
    double r = omega[i] / cfg->omega_max;
    acc->cmd_effort += r * r;
    acc->cmd_sat |= omega[i] >= cfg->omega_max - cfg->sat_tol || omega[i] <= cfg->omega_min + cfg->sat_tol;
  }
}

void hx_compare_finish(const hx_compare_cfg *cfg, const hx_compare_acc *acc, hx_compare_metrics *m)
{
  hx_compare_acc end = *acc;
  hold_until(cfg, &end, cfg->t1);
  m->n_state = end.n_state;
  m->pos_rmse = end.n_state ? sqrt(end.sum_pos2 / (double)end.n_state) : NAN;
  m->alt_rmse = end.n_state ? sqrt(end.sum_alt2 / (double)end.n_state) : NAN;
  m->att_max = end.n_state ? end.att_max : NAN;
  m->att_rmse = end.n_state ? sqrt(end.sum_att2 / (double)end.n_state) : NAN;
  m->pos_max = end.n_state ? end.pos_max : NAN;
  m->alt_max = end.n_state ? end.alt_max : NAN;
  m->tilt_max = end.n_state ? end.tilt_max : NAN;
  m->effort = end.effort;
  m->sat_time = end.sat_time;
}

int hx_compare_motion_window(const hx_scenario *sc, double *t0, double *t1)
{
  long first = -1, last = -1;
  for (long k = 0; k <= sc->steps; k++) {
    int moving = 0;
    for (int j = 0; j < sc->arm.n_joints && !moving; j++) {
      double q, qd;
      hx_traj_eval(&sc->joint[j], (double)k * sc->dt, &q, &qd, NULL);
      moving = fabs(qd) > MOVING_RATE;
    }
    if (moving) {
      first = first < 0 ? k : first;
      last = k;
    }
  }
  if (first < 0)
    return -1;
  *t0 = (double)first * sc->dt;
  *t1 = (double)last * sc->dt;
  return 0;
}

void hx_compare_reference(const hx_scenario *sc, double t, double pos_ref[3], double q_ref[4])
{
  double alt, e[3];
  hx_traj_eval(&sc->ref_ne[0], t, &pos_ref[0], NULL, NULL);
  hx_traj_eval(&sc->ref_ne[1], t, &pos_ref[1], NULL, NULL);
  hx_traj_eval(&sc->ref[HX_LOOP_ALT], t, &alt, NULL, NULL);
  pos_ref[2] = -alt;
  hx_traj_eval(&sc->ref[HX_LOOP_ROLL], t, &e[0], NULL, NULL);
  hx_traj_eval(&sc->ref[HX_LOOP_PITCH], t, &e[1], NULL, NULL);
  hx_traj_eval(&sc->ref[HX_LOOP_YAW], t, &e[2], NULL, NULL);
  hx_q_from_euler(q_ref, e[0], e[1], e[2]);
}

/* ------------------------------------------------------------ CSV files */

/* one CSV file of a run, read row by row */
typedef struct {
  char path[HX_PATH_MAX + 32];  /* the file, for messages */
  FILE *f;                      /* open file */
  char *line;                   /* current line (getline's buffer) */
  size_t cap;                   /* its size */
  long row;                     /* line number of the current line (header = 1) */
} csv_file;

/* split a line at commas in place; returns the number of fields (at most max) */
static int csv_split(char *line, char **field, int max)
{
  int n = 0;
  line[strcspn(line, "\r\n")] = 0;
  for (char *p = line; n < max; p++) {
    field[n++] = p;
    p = strchr(p, ',');
    if (!p)
      break;
    *p = 0;
  }
  return n;
}

/* open dir/name and find the columns "NAME[unit]" of names; returns 0, or -1 with a message */
static int csv_open(csv_file *c, const char *dir, const char *name, const char *const *names, int n,
                    int *col, char *err, size_t errlen)
{
  memset(c, 0, sizeof(*c));
  snprintf(c->path, sizeof(c->path), "%s/%s", dir, name);
  c->f = fopen(c->path, "r");
  if (!c->f) {
    snprintf(err, errlen, "%s: cannot read: %s", c->path, strerror(errno));
    return -1;
  }
  char *field[CSV_MAX_FIELDS];
  int nf = getline(&c->line, &c->cap, c->f) > 0 ? csv_split(c->line, field, CSV_MAX_FIELDS) : 0;
  c->row = 1;
  for (int i = 0; i < n; i++) {
    size_t len = strlen(names[i]);
    col[i] = -1;
    for (int j = 0; j < nf && col[i] < 0; j++)
      if (strncmp(field[j], names[i], len) == 0 && field[j][len] == '[')
        col[i] = j;
    if (col[i] < 0) {
      snprintf(err, errlen, "%s:1: no column %s in the header", c->path, names[i]);
      return -1;
    }
  }
  return 0;
}

/* the next row's values of the columns; returns 1, 0 at the end, or -1 with a message */
static int csv_next(csv_file *c, const int *col, int n, double *v, char *err, size_t errlen)
{
  char *field[CSV_MAX_FIELDS];
  if (getline(&c->line, &c->cap, c->f) <= 0)
    return 0;
  c->row++;
  int nf = csv_split(c->line, field, CSV_MAX_FIELDS);
  for (int i = 0; i < n; i++) {
    char *end = NULL;
    v[i] = col[i] < nf ? strtod(field[col[i]], &end) : NAN;
    if (col[i] >= nf || end == field[col[i]]) {
      snprintf(err, errlen, "%s:%ld: column %d: not a number or missing", c->path, c->row, col[i] + 1);
      return -1;
    }
  }
  return 1;
}

/* close a file opened by csv_open */
static void csv_close(csv_file *c)
{
  if (c->f)
    fclose(c->f);
  free(c->line);
}

/* one row of the error series: t, |p - p_ref|, attitude error in degrees */
static void series_row(FILE *series, double t, const double pos[3], const double ref[3],
                       const double q[4], const double q_ref[4])
{
  double e2 = 0, dot = 0;
  for (int i = 0; i < 3; i++)
    e2 += (pos[i] - ref[i]) * (pos[i] - ref[i]);
  for (int i = 0; i < 4; i++)
    dot += q[i] * q_ref[i];
  fprintf(series, "%.9g,%.9g,%.9g\n", t, sqrt(e2), hx_rad2deg(2.0 * acos(fmin(fabs(dot), 1.0))));
}

/* feed every state row of dir/state.csv (and write its errors to series) */
static int read_states(const hx_scenario *sc, const hx_compare_cfg *cfg, hx_compare_acc *acc,
                       const char *dir, FILE *series, char *err, size_t errlen)
{
  static const char *const names[] = {"t", "pos_o_x", "pos_o_y", "pos_o_z", "q_w", "q_x", "q_y", "q_z"};
  int col[8], rc;
  double v[8], ref[3], q_ref[4];
  csv_file c;
  rc = csv_open(&c, dir, "state.csv", names, 8, col, err, errlen);
  while (rc == 0 && (rc = csv_next(&c, col, 8, v, err, errlen)) > 0) {
    hx_compare_reference(sc, v[0], ref, q_ref);
    hx_compare_state(cfg, acc, v[0], &v[1], ref, &v[4], q_ref);
    if (series)
      series_row(series, v[0], &v[1], ref, &v[4], q_ref);
    rc = 0;
  }
  csv_close(&c);
  return rc;
}

/* feed every command row of dir/command.csv */
static int read_commands(const hx_compare_cfg *cfg, hx_compare_acc *acc, const char *dir, char *err,
                         size_t errlen)
{
  char names_buf[HX_MAX_ROTORS][16];
  const char *names[HX_MAX_ROTORS + 1];
  int col[HX_MAX_ROTORS + 1], n = cfg->n_rotors + 1, rc;
  double v[HX_MAX_ROTORS + 1];
  names[0] = "t";
  for (int i = 0; i < cfg->n_rotors; i++) {
    snprintf(names_buf[i], sizeof(names_buf[i]), "omega%d", i + 1);
    names[i + 1] = names_buf[i];
  }
  csv_file c;
  rc = csv_open(&c, dir, "command.csv", names, n, col, err, errlen);
  while (rc == 0 && (rc = csv_next(&c, col, n, v, err, errlen)) > 0) {
    hx_compare_cmd(cfg, acc, v[0], &v[1]);
    rc = 0;
  }
  csv_close(&c);
  return rc;
}

int hx_compare_run(const hx_scenario *sc, const hx_compare_cfg *cfg, const char *dir, FILE *series,
                   hx_compare_metrics *m, char *err, size_t errlen)
{
  hx_compare_acc acc;
  if (cfg->n_rotors < 1 || cfg->n_rotors > HX_MAX_ROTORS) {
    snprintf(err, errlen, "%s: %d rotors (1 to %d)", dir, cfg->n_rotors, HX_MAX_ROTORS);
    return -1;
  }
  hx_compare_begin(cfg, &acc);
  if (series)
    fprintf(series, "t[s],pos_err[m],att_err[deg]\n");
  if (read_states(sc, cfg, &acc, dir, series, err, errlen) < 0 || read_commands(cfg, &acc, dir, err, errlen) < 0)
    return -1;
  hx_compare_finish(cfg, &acc, m);
  return 0;
}
