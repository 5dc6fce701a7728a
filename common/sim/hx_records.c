/* hx_records: the files of a run (see the header). */
#include "hx_records.h"
#include "hx_fmt.h"
#include "hx_install.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- rows ---- */

/* room left for text in r: the row's last byte is kept for its '\n' */
static size_t row_room(const hx_row *r)
{
  return r->n + 1 < HX_ROW_MAX ? HX_ROW_MAX - 1 - r->n : 0;
}

/* take in the k chars a snprintf-like call reported writing into row_room(r): as many as it
 * did write, should the text have been cut (rows are far shorter than HX_ROW_MAX, but the
 * count must never step past the buffer) */
static void row_took(hx_row *r, int k)
{
  size_t room = row_room(r), got = k > 0 ? (size_t)k : 0;
  r->n += room == 0 ? 0 : (got < room ? got : room - 1);
}

/* append the separator before a cell */
static void row_sep(hx_row *r)
{
  if (r->n && row_room(r) > 1)
    r->s[r->n++] = ',';
}

/* append a number: %.17g gives back the exact double (hx_fmt_g17: the same text, without
 * printf's cost at every logged step) */
static void row_num(hx_row *r, double v)
{
  row_sep(r);
  row_took(r, hx_fmt_g17(r->s + r->n, row_room(r), v));
}

/* append an integer */
static void row_int(hx_row *r, long long v)
{
  row_sep(r);
  row_took(r, snprintf(r->s + r->n, row_room(r), "%lld", v));
}

/* append n numbers */
static void row_nums(hx_row *r, const double *v, int n)
{
  for (int i = 0; i < n; i++)
    row_num(r, v[i]);
}

/* append the six independent elements of a symmetric 3x3 (row-major): xx yy zz xy xz yz */
static void row_sym(hx_row *r, const double *m)
{
  static const int idx[6] = {0, 4, 8, 1, 2, 5};
  for (int i = 0; i < 6; i++)
    row_num(r, m[idx[i]]);
}

/* append a header cell "name[unit]"; name may hold one %d (an index from 1) */
static void row_col(hx_row *r, const char *name, int idx, const char *unit)
{
  char cell[64];
  row_sep(r);
  snprintf(cell, sizeof(cell), name, idx);
  row_took(r, snprintf(r->s + r->n, row_room(r), "%s[%s]", cell, unit));
}

/* append header cells name_x, name_y, name_z */
static void row_col3(hx_row *r, const char *name, const char *unit)
{
  static const char *ax[3] = {"x", "y", "z"};
  char cell[64];
  for (int i = 0; i < 3; i++) {
    snprintf(cell, sizeof(cell), "%s_%s", name, ax[i]);
    row_col(r, cell, 0, unit);
  }
}

/* append the header cells of the six independent elements of a symmetric tensor */
static void row_col_sym(hx_row *r, const char *name, const char *unit)
{
  static const char *el[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  char cell[64];
  for (int i = 0; i < 6; i++) {
    snprintf(cell, sizeof(cell), "%s_%s", name, el[i]);
    row_col(r, cell, 0, unit);
  }
}

/* end a row */
static void row_end(hx_row *r)
{
  if (r->n < HX_ROW_MAX)
    r->s[r->n++] = '\n';
}

void hx_records_head_state(const hx_scenario *sc, hx_row *r)
{
  r->n = 0;
  row_col(r, "step", 0, "-");
  row_col(r, "t", 0, "s");
  row_col3(r, "pos_c", "m");
  row_col3(r, "vel_c", "m/s");
  row_col(r, "q_w", 0, "-");
  row_col(r, "q_x", 0, "-");
  row_col(r, "q_y", 0, "-");
  row_col(r, "q_z", 0, "-");
  row_col3(r, "rates", "rad/s");
  row_col(r, "roll", 0, "rad");
  row_col(r, "pitch", 0, "rad");
  row_col(r, "yaw", 0, "rad");
  row_col3(r, "pos_o", "m");
  row_col3(r, "vel_o", "m/s");
  row_col(r, "altitude", 0, "m");
  for (int i = 0; i < sc->plant.rotor.n; i++)
    row_col(r, "rotor%d", i + 1, "rad/s");
  row_col(r, "thrust", 0, "N");
  row_col3(r, "accel_c", "m/s^2");
  row_col3(r, "ang_accel", "rad/s^2");
  row_col3(r, "spec_force_o", "m/s^2");
  row_col(r, "integ_failures", 0, "-");
  row_col3(r, "wind", "m/s");
  row_end(r);
}

void hx_records_head_arm(const hx_scenario *sc, hx_row *r)
{
  int nj = sc->arm.n_joints;
  r->n = 0;
  row_col(r, "step", 0, "-");
  row_col(r, "t", 0, "s");
  for (int j = 0; j < nj; j++)
    row_col(r, "q%d", j + 1, "rad");
  for (int j = 0; j < nj; j++)
    row_col(r, "qd%d", j + 1, "rad/s");
  for (int j = 0; j < nj; j++)
    row_col(r, "qdd%d", j + 1, "rad/s^2");
  row_col(r, "mass", 0, "kg");
  row_col3(r, "c", "m");
  row_col3(r, "cd", "m/s");
  row_col3(r, "cdd", "m/s^2");
  row_col_sym(r, "J_c", "kg m^2");
  row_col_sym(r, "J_c_dot", "kg m^2/s");
  row_col3(r, "h_rel", "kg m^2/s");
  row_col3(r, "h_rel_dot", "kg m^2/s^2");
  row_col3(r, "F_dist", "N");
  row_col3(r, "M_dist", "N m");
  row_end(r);
}

void hx_records_head_cmd(const hx_scenario *sc, hx_row *r)
{
  r->n = 0;
  row_col(r, "step", 0, "-");
  row_col(r, "t", 0, "s");
  row_col(r, "ctrl_step", 0, "-");
  row_col(r, "u_T", 0, "rad/s");
  row_col(r, "u_p", 0, "rad/s");
  row_col(r, "u_r", 0, "rad/s");
  row_col(r, "u_y", 0, "rad/s");
  for (int i = 0; i < sc->plant.rotor.n; i++)
    row_col(r, "omega%d", i + 1, "rad/s");
  row_col(r, "clamped", 0, "-");
  row_end(r);
}

void hx_records_row_state(const hx_scenario *sc, const hx_vehicle_msg *s, hx_row *r)
{
  r->n = 0;
  row_int(r, (long long)s->step);
  row_num(r, s->t);
  row_nums(r, s->pos_c, 3);
  row_nums(r, s->vel_c, 3);
  row_nums(r, s->quat, 4);
  row_nums(r, s->rates, 3);
  row_nums(r, s->euler, 3);
  row_nums(r, s->pos_o, 3);
  row_nums(r, s->vel_o, 3);
  row_num(r, s->altitude);
  row_nums(r, s->rotor_speed, sc->plant.rotor.n);
  row_num(r, s->thrust);
  row_nums(r, s->accel_c, 3);
  row_nums(r, s->ang_accel, 3);
  row_nums(r, s->spec_force_o, 3);
  row_int(r, s->integ_failures);
  /* the wind is a function of t and the scenario (hx_wind), so the log recomputes the plant's */
  double wind[3];
  hx_wind_at(&sc->plant.wind, s->t, wind);
  row_nums(r, wind, 3);
  row_end(r);
}

void hx_records_row_arm(const hx_scenario *sc, const hx_arm_msg *a, hx_row *r)
{
  int nj = sc->arm.n_joints;
  r->n = 0;
  row_int(r, (long long)a->step);
  row_num(r, a->t);
  row_nums(r, a->q, nj);
  row_nums(r, a->qd, nj);
  row_nums(r, a->qdd, nj);
  row_num(r, a->mp.mass);
  row_nums(r, a->mp.c, 3);
  row_nums(r, a->mp.cd, 3);
  row_nums(r, a->mp.cdd, 3);
  row_sym(r, a->mp.J_c);
  row_sym(r, a->mp.J_c_dot);
  row_nums(r, a->mp.h_rel, 3);
  row_nums(r, a->mp.h_rel_dot, 3);
  row_nums(r, a->force, 3);
  row_nums(r, a->moment, 3);
  row_end(r);
}

void hx_records_row_cmd(const hx_scenario *sc, int64_t k, const hx_cmd_msg *c, hx_row *r)
{
  int n = c->n_rotors < 0 ? 0 : (c->n_rotors > HX_MAX_ROTORS ? HX_MAX_ROTORS : c->n_rotors);
  r->n = 0;
  row_int(r, (long long)k);
  row_num(r, (double)k * sc->dt);
  row_int(r, (long long)c->step);
  row_nums(r, c->u, 4);
  row_nums(r, c->omega, n);
  row_int(r, c->clamped);
  row_end(r);
}

/* ---- whole-row files ---- */

/* a write failed after off bytes of the buffer went out: cut the file back to its last whole row
 * (a short write ends mid-row) and write nothing more */
static void csv_fail(hx_csv *f, size_t off, int err_no)
{
  size_t whole = off;
  while (whole > 0 && f->buf[whole - 1] != '\n')
    whole--;
  f->size += (long long)whole;
  if (ftruncate(f->fd, (off_t)f->size) != 0)
    (void)0;   /* nothing better to do: the error below is reported either way */
  f->error = 1;
  f->err_no = err_no;
  f->len = 0;
}

int hx_csv_flush(hx_csv *f)
{
  size_t off = 0;
  if (f->error) {
    f->len = 0;
    return -1;
  }
  while (f->fd >= 0 && off < f->len) {
    ssize_t w = write(f->fd, f->buf + off, f->len - off);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      csv_fail(f, off, w < 0 ? errno : ENOSPC);
      return -1;
    }
    off += (size_t)w;
  }
  f->size += (long long)f->len;
  f->len = 0;
  return 0;
}

int hx_csv_put(hx_csv *f, const hx_row *r)
{
  if (f->len + r->n > HX_CSV_BUF && hx_csv_flush(f) < 0)
    return -1;
  if (f->error)
    return -1;
  memcpy(f->buf + f->len, r->s, r->n);
  f->len += r->n;
  return 0;
}

int hx_csv_open(hx_csv *f, const char *dir, const char *name, const hx_row *head, char *err,
                size_t errlen)
{
  char path[HX_PATH_MAX + 32];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  f->len = 0;
  f->error = 0;
  f->err_no = 0;
  f->size = 0;
  snprintf(f->name, sizeof(f->name), "%s", name);
  if ((f->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666)) < 0) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return -1;
  }
  hx_csv_put(f, head);
  if (hx_csv_flush(f) < 0) {
    snprintf(err, errlen, "%s: writing the header failed: %s", path, strerror(f->err_no));
    return -1;
  }
  return 0;
}

int hx_csv_close(hx_csv *f)
{
  int bad = hx_csv_flush(f);
  if (f->fd >= 0 && close(f->fd) != 0)
    bad = -1;
  f->fd = -1;
  return bad < 0 || f->error ? -1 : 0;
}

/* ---- the run's records ---- */

/* time of a reference's last change: the step the figures describe */
static double rec_step_time(const hx_traj *tr)
{
  if (tr->kind == HX_TRAJ_STEPS && tr->n >= 2)
    return tr->t0 + tr->t[tr->n - 1];
  if (tr->kind == HX_TRAJ_WAYPOINTS && tr->n >= 2)
    return tr->t0 + tr->t[tr->n - 2];
  return tr->t0;
}

int hx_records_mkdir(const char *dir, char *err, size_t errlen)
{
  struct stat st;
  if (mkdir(dir, 0777) < 0 && errno != EEXIST) {
    snprintf(err, errlen, "%s: %s", dir, strerror(errno));
    return -1;
  }
  if (stat(dir, &st) < 0 || !S_ISDIR(st.st_mode) || access(dir, W_OK) < 0) {
    snprintf(err, errlen, "%s: not a writable directory", dir);
    return -1;
  }
  return 0;
}

/* the path of summary.json's temporary file */
static void rec_summary_tmp(const hx_records *rec, char *path, size_t len)
{
  snprintf(path, len, "%s/summary.json.tmp", rec->dir);
}

/* create summary.json.tmp with HX_SUMMARY_ROOM bytes allocated; 0, or -1 with a message */
static int rec_summary_room(hx_records *rec, char *err, size_t errlen)
{
  char path[HX_PATH_MAX + 40];
  int rc;
  rec_summary_tmp(rec, path, sizeof(path));
  if ((rec->summary_fd = open(path, O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0666)) < 0) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return -1;
  }
  if ((rc = posix_fallocate(rec->summary_fd, 0, HX_SUMMARY_ROOM)) != 0) {
    snprintf(err, errlen, "%s: setting aside %d bytes: %s", path, HX_SUMMARY_ROOM, strerror(rc));
    return -1;
  }
  return 0;
}

int hx_records_open(const hx_scenario *sc, hx_records *rec, const char *dir, char *err,
                    size_t errlen)
{
  hx_row head;
  memset(rec, 0, sizeof(*rec));
  rec->state.fd = rec->arm.fd = rec->cmd.fd = rec->summary_fd = -1;
  if (strlen(dir) >= sizeof(rec->dir)) {
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
  }
  snprintf(rec->dir, sizeof(rec->dir), "%s", dir);
  for (int i = 0; i < HX_NLOOPS; i++)
    rec->t_step[i] = rec_step_time(&sc->ref[i]);
  if (hx_records_mkdir(dir, err, errlen) < 0)
    return -1;
  hx_records_head_state(sc, &head);
  if (hx_csv_open(&rec->state, dir, "state.csv", &head, err, errlen) < 0)
    return -1;
  hx_records_head_arm(sc, &head);
  if (hx_csv_open(&rec->arm, dir, "arm.csv", &head, err, errlen) < 0)
    return -1;
  hx_records_head_cmd(sc, &head);
  if (hx_csv_open(&rec->cmd, dir, "command.csv", &head, err, errlen) < 0)
    return -1;
  return rec_summary_room(rec, err, errlen);
}

/* feed the step-response trackers with one state */
static void rec_metrics_add(const hx_scenario *sc, hx_records *rec, const hx_vehicle_msg *s)
{
  double y[HX_NLOOPS] = {s->altitude, s->euler[0], s->euler[1], s->euler[2]};
  double t_end = (double)sc->steps * sc->dt;
  for (int i = 0; i < HX_NLOOPS; i++) {
    if (!rec->mt_on[i] && s->t >= rec->t_step[i] - 1e-9) {
      double ref;
      hx_traj_eval(&sc->ref[i], t_end, &ref, NULL, NULL);
      hx_metric_begin(&rec->mt[i], rec->t_step[i], t_end, rec->n_states > 0 ? rec->y_prev[i] : y[i],
                      ref, sc->metric_band[i]);
      rec->mt_on[i] = 1;
    }
    if (rec->mt_on[i])
      hx_metric_add(&rec->mt[i], s->t, y[i]);
    rec->y_prev[i] = y[i];
  }
  rec->n_states++;
}

int hx_records_plant(const hx_scenario *sc, hx_records *rec, const hx_plant_record *pr)
{
  hx_row r;
  int bad = 0;
  if (hx_msg_logged(sc, pr->step)) {
    hx_records_row_state(sc, &pr->state, &r);
    bad |= hx_csv_put(&rec->state, &r) < 0;
    if (pr->has_command) {
      hx_records_row_cmd(sc, pr->step, &pr->command, &r);
      bad |= hx_csv_put(&rec->cmd, &r) < 0;
    }
  }
  rec_metrics_add(sc, rec, &pr->state);
  return bad ? -1 : 0;
}

int hx_records_arm(const hx_scenario *sc, hx_records *rec, const hx_arm_msg *a)
{
  hx_row r;
  hx_records_row_arm(sc, a, &r);
  return hx_csv_put(&rec->arm, &r);
}

int hx_records_error(const hx_records *rec, char *msg, size_t len)
{
  const hx_csv *files[3] = {&rec->state, &rec->arm, &rec->cmd};
  for (int i = 0; i < 3; i++)
    if (files[i]->error) {
      snprintf(msg, len, "%s writing %s", files[i]->err_no == ENOSPC ? "no space left"
               : strerror(files[i]->err_no), files[i]->name);
      return 0;
    }
  return -1;
}

int hx_records_flush(hx_records *rec)
{
  int a = hx_csv_flush(&rec->state), b = hx_csv_flush(&rec->arm), c = hx_csv_flush(&rec->cmd);
  return a < 0 || b < 0 || c < 0 ? -1 : 0;
}

int hx_records_close(hx_records *rec)
{
  int a = hx_csv_close(&rec->state), b = hx_csv_close(&rec->arm), c = hx_csv_close(&rec->cmd);
  return a < 0 || b < 0 || c < 0 ? -1 : 0;
}

void hx_records_release(hx_records *rec)
{
  char tmp[HX_PATH_MAX + 40];
  hx_records_close(rec);
  if (rec->summary_fd >= 0) {
    close(rec->summary_fd);
    rec->summary_fd = -1;
    rec_summary_tmp(rec, tmp, sizeof(tmp));
    unlink(tmp);
  }
}

/* ---- summary.json ---- */

/* write a JSON number, or null when not finite */
static void json_num(FILE *f, double v)
{
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

void hx_json_str(FILE *f, const char *s)
{
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\')
      fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20)
      fprintf(f, "\\u%04x", (unsigned char)*s);
    else
      fputc(*s, f);
  }
  fputc('"', f);
}

/* the metrics object of summary.json */
static void json_metrics(FILE *f, const hx_records *rec)
{
  static const char *unit[HX_NLOOPS] = {"m", "rad", "rad", "rad"};
  fputs("  \"metrics\": {\n", f);
  for (int i = 0; i < HX_NLOOPS; i++) {
    hx_step_metrics m = {NAN, NAN, NAN, NAN, NAN};
    if (rec->mt_on[i])
      hx_metric_finish(&rec->mt[i], &m);
    fprintf(f, "    \"%s\": {\"response_time_s\": ", hx_loop_name(i));
    json_num(f, m.response_time);
    fputs(", \"overshoot\": ", f);
    json_num(f, m.overshoot);
    fputs(", \"steady_state_error\": ", f);
    json_num(f, m.steady_state_error);
    fputs(", \"rise_time_s\": ", f);
    json_num(f, m.rise_time);
    fputs(", \"max_abs_error\": ", f);
    json_num(f, m.max_abs_error);
    fputs(", \"t_step_s\": ", f);
    json_num(f, rec->t_step[i]);
    fprintf(f, ", \"unit\": \"%s\"}%s\n", unit[i], i + 1 < HX_NLOOPS ? "," : "");
  }
  fputs("  }\n", f);
}

/* "integrator": the plant's integrator and its settings */
static void json_integrator(FILE *f, const hx_integ_cfg *ic)
{
  fputs("  \"integrator\": {\"kind\": ", f);
  hx_json_str(f, hx_integ_name(ic->kind));
  fputs(", \"rtol\": ", f);
  json_num(f, ic->rtol);
  fputs(", \"atol\": ", f);
  json_num(f, ic->atol);
  fprintf(f, ", \"max_steps\": %d, \"substeps\": %d},\n", ic->max_steps, ic->substeps);
}

void hx_records_services(hx_run_summary *sum)
{
  static const char *const names[] = {"plant", "arm", "controller", "logger", "clock"};
  sum->n_services = 0;
  for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
    memset(&sum->rejected[i], 0, sizeof(sum->rejected[i]));
    sum->rejected[sum->n_services++].name = names[i];
  }
}

/* "rejected": the samples each service rejected, by reason, and their total */
static void json_rejected(FILE *f, const hx_run_summary *sum)
{
  fputs("  \"rejected\": {", f);
  for (int i = 0; i < sum->n_services && i < HX_SUM_SERVICES; i++) {
    const hx_val_counts *c = &sum->rejected[i].counts;
    fprintf(f, "%s\n    ", i ? "," : "");
    hx_json_str(f, sum->rejected[i].name ? sum->rejected[i].name : "");
    fputs(": {", f);
    for (int r = HX_VAL_OK + 1; r < HX_VAL_N; r++)
      fprintf(f, "\"%s\": %llu, ", hx_val_reason_name((hx_val_reason)r), (unsigned long long)c->rejected[r]);
    fprintf(f, "\"total\": %llu}", (unsigned long long)hx_val_rejected_total(c));
  }
  fputs(sum->n_services > 0 ? "\n  },\n" : "},\n", f);
}

int hx_records_summary(const hx_scenario *sc, const hx_records *rec, const hx_run_summary *sum)
{
  char path[HX_PATH_MAX + 32], tmp[HX_PATH_MAX + 40];
  double wall = sum->wall_time;
  FILE *f;
  int fd;
  snprintf(path, sizeof(path), "%s/summary.json", rec->dir);
  rec_summary_tmp(rec, tmp, sizeof(tmp));
  /* into the room set aside at open (a full disk has none left), else a new file */
  fd = rec->summary_fd >= 0 ? dup(rec->summary_fd) : open(tmp, O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0 || lseek(fd, 0, SEEK_SET) != 0 || !(f = fdopen(fd, "w"))) {
    if (fd >= 0)
      close(fd);
    unlink(tmp);
    return -1;
  }
  fprintf(f, "{\n  \"schema_version\": %d,\n  \"hexsim\": {\"version\": ", HX_SUMMARY_SCHEMA);
  hx_json_str(f, hx_version());
  fputs(", \"commit\": ", f);
  hx_json_str(f, hx_commit());
  fputs("},\n  \"run_id\": ", f);
  hx_json_str(f, sum->run_id ? sum->run_id : "");
  fputs(",\n  \"scenario\": ", f);
  hx_json_str(f, sc->name);
  fprintf(f, ",\n  \"status\": \"%s\",\n  \"abort_reason\": ", sum->completed ? "completed" : "aborted");
  if (sum->completed)
    fputs("null", f);
  else
    hx_json_str(f, sum->reason && sum->reason[0] ? sum->reason : "unknown");
  fprintf(f, ",\n  \"steps\": %lld,\n  \"steps_planned\": %lld,\n  \"dt_s\": ", (long long)sum->steps,
          (long long)sc->steps);
  json_num(f, sc->dt);
  fputs(",\n  \"sim_time_s\": ", f);
  json_num(f, (double)sum->steps * sc->dt);
  fputs(",\n  \"wall_time_s\": ", f);
  json_num(f, wall);
  fputs(",\n  \"steps_per_s\": ", f);
  json_num(f, wall > 0 ? (double)sum->steps / wall : NAN);
  fprintf(f, ",\n  \"log_every\": %d,\n  \"window\": %d,\n", sc->log_every, sum->window);
  json_integrator(f, &sc->integ);
  json_rejected(f, sum);
  json_metrics(f, rec);
  fputs("}\n", f);
  long end = fflush(f) == 0 ? ftell(f) : -1;
  int bad = end < 0 || ferror(f) || ftruncate(fileno(f), end) != 0;
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    unlink(tmp);
    return -1;
  }
  return 0;
}

/* ---- provenance ---- */

/* write a JSON array of strings */
static void json_strs(FILE *f, const char *const *v, int n)
{
  fputc('[', f);
  for (int i = 0; i < n; i++) {
    if (i)
      fputs(", ", f);
    hx_json_str(f, v[i]);
  }
  fputc(']', f);
}

/* a whole file into a malloc'd NUL-terminated buffer, or NULL */
static char *read_all(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  long n;
  if (!f)
    return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
      (buf = malloc((size_t)n + 1)) && fread(buf, 1, (size_t)n, f) == (size_t)n) {
    buf[n] = '\0';
    *len = (size_t)n;
  } else {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  return buf;
}

int hx_records_scenario(const char *dir, const char *path, const char *const *sets, int nsets,
                        char *err, size_t errlen)
{
  char out[HX_PATH_MAX + 32];
  char *text = hx_scenario_flatten(path, sets, nsets, err, errlen);
  if (!text)
    return -1;
  snprintf(out, sizeof(out), "%s/scenario.yaml", dir);
  FILE *f = fopen(out, "w");
  size_t n = strlen(text);
  int bad = !f || fwrite(text, 1, n, f) != n;
  if (f && fclose(f) != 0)
    bad = 1;
  if (bad)
    snprintf(err, errlen, "%s: %s", out, strerror(errno));
  free(text);
  return bad ? -1 : 0;
}

int hx_records_runs(const char *only, const char *name)
{
  size_t len = strlen(name);
  if (!only)
    return 1;
  for (const char *p = only; *p;) {
    size_t n = strcspn(p, ",");
    if (n == len && strncmp(p, name, n) == 0)
      return 1;
    p += n;
    if (*p == ',')
      p++;
  }
  return 0;
}

/* "launch": the mode, the --only list, this host with the services it ran, the others' */
static void json_launch(FILE *f, const hx_provenance *pv)
{
  static const char *const all[] = {"logger", "plant", "arm", "controller", "clock"};
  const char *here[5], *elsewhere[5];
  int nh = 0, ne = 0;
  char host[256] = "";
  if (gethostname(host, sizeof(host) - 1) != 0)
    snprintf(host, sizeof(host), "unknown");
  for (int i = 0; i < 5; i++) {
    if (hx_records_runs(pv->only, all[i]))
      here[nh++] = all[i];
    else
      elsewhere[ne++] = all[i];
  }
  fprintf(f, ",\n  \"launch\": {\"mode\": \"%s\", ", pv->inprocess ? "inprocess" : "processes");
  if (pv->inprocess)
    fputs("\"domain\": null, ", f);
  else
    fprintf(f, "\"domain\": %d, ", pv->domain);
  fputs("\"only\": ", f);
  if (pv->only)
    hx_json_str(f, pv->only);
  else
    fputs("null", f);
  fputs(", \"hosts\": [{\"host\": ", f);
  hx_json_str(f, host);
  fputs(", \"services\": ", f);
  json_strs(f, here, nh);
  fputs("}], \"elsewhere\": ", f);
  json_strs(f, elsewhere, ne);
  fputs("}", f);
}

/* the provenance members, each line starting ",\n  " so they follow the summary's last member */
static void json_provenance(FILE *f, const hx_provenance *pv)
{
  fputs(",\n  \"controller\": ", f);
  hx_json_str(f, pv->controller ? pv->controller : "");
  fputs(",\n  \"settings\": ", f);
  json_strs(f, pv->sets, pv->nsets);
  char stamp[32];
  time_t now = time(NULL);
  struct tm tm;
  gmtime_r(&now, &tm);
  strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", &tm);
  fprintf(f, ",\n  \"finished_utc\": \"%s\"", stamp);
  json_launch(f, pv);
  fputs("\n}\n", f);
}

int hx_records_provenance(const char *dir, const hx_provenance *pv)
{
  char path[HX_PATH_MAX + 32], tmp[HX_PATH_MAX + 40];
  size_t len = 0;
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  snprintf(tmp, sizeof(tmp), "%s.tmp", path);
  char *text = read_all(path, &len);
  if (!text)
    return -1;
  /* the summary ends "}\n" after its last member: the provenance goes in before that brace */
  while (len > 0 && (text[len - 1] == '\n' || text[len - 1] == ' '))
    len--;
  if (len == 0 || text[len - 1] != '}' || strstr(text, "\n  \"settings\": ")) {
    free(text);
    return -1;
  }
  len--;
  while (len > 0 && (text[len - 1] == '\n' || text[len - 1] == ' '))
    len--;
  FILE *f = fopen(tmp, "w");
  if (!f) {
    free(text);
    return -1;
  }
  int bad = fwrite(text, 1, len, f) != len;
  free(text);
  json_provenance(f, pv);
  if (fclose(f) != 0 || bad)
    return -1;
  return rename(tmp, path);
}
