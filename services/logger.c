/* hexsim-logger: every sample of a run to files.
 *
 * state.csv (VehicleState, k = 0..N), arm.csv (ArmState joined with
 * ArmWrench by step, k = 0..N-1) and command.csv (the ActuatorCommand in
 * force at each step, k = 0..N-1), one row every log_every steps, each
 * header naming the column and its unit. Rows are built whole and written
 * in whole-row blocks, so a file never holds a partial line, whatever
 * happens to any process. At the end, summary.json: status, abort reason,
 * steps, times and the step-response figures (hx_metrics) of the four loops
 * against the scenario's references, from every state sample. */
#include "svc.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define LG_BUF (1 << 16)   /* bytes of whole rows buffered per file */
#define LG_ROW 8192        /* longest row */

/* one CSV file written in whole rows */
typedef struct {
  int fd;                  /* open file, -1 if none */
  size_t len;              /* bytes buffered */
  char buf[LG_BUF];        /* whole rows not yet written */
} lg_csv;

/* one row being built */
typedef struct {
  size_t n;                /* characters so far */
  char s[LG_ROW];          /* text */
} lg_row;

typedef struct {
  svc_peer peer;                   /* protocol side */
  dds_entity_t rd_state, rd_arm, rd_wrench, rd_cmd; /* readers */
  char dir[HX_PATH_MAX];           /* output directory */
  lg_csv f_state, f_arm, f_cmd;    /* the files */
  int every;                       /* log_every */
  int64_t st_next;                 /* next VehicleState expected */
  int64_t arm_next;                /* next ArmState expected */
  int64_t wr_next;                 /* next ArmWrench expected (logged steps only) */
  int64_t row_next;                /* next arm.csv step to join */
  int64_t cmd_next;                /* step the next command must start at */
  hexsim_ArmState arm[SVC_RING];   /* ArmState by step (ring) */
  hexsim_ArmWrench wrench[SVC_RING]; /* ArmWrench by step (ring) */
  hx_metric_tracker mt[HX_NLOOPS]; /* step-response figures */
  int mt_on[HX_NLOOPS];            /* 1 once a tracker has begun */
  double t_step[HX_NLOOPS];        /* s, time of each reference's (last) change */
  double y_prev[HX_NLOOPS];        /* last measurement of each loop */
  int io_error;                    /* 1 after a write failed */
} logger;

/* write whole buffered rows out (the buffer only ever holds whole rows); 0 or -1 */
static int lg_flush(lg_csv *f)
{
  size_t off = 0;
  while (f->fd >= 0 && off < f->len) {
    ssize_t w = write(f->fd, f->buf + off, f->len - off);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return -1;
    off += (size_t)w;
  }
  f->len = 0;
  return 0;
}

/* add one whole row to a file's buffer, flushing whole rows first if it would not fit */
static void lg_put(logger *lg, lg_csv *f, const lg_row *r)
{
  if (f->len + r->n > LG_BUF && lg_flush(f) < 0)
    lg->io_error = 1;
  memcpy(f->buf + f->len, r->s, r->n);
  f->len += r->n;
}

/* append a number (or a header cell when name is set) */
static void lg_num(lg_row *r, double v)
{
  r->n += (size_t)snprintf(r->s + r->n, LG_ROW - r->n, r->n ? ",%.17g" : "%.17g", v);
}

/* append an integer */
static void lg_int(lg_row *r, long long v)
{
  r->n += (size_t)snprintf(r->s + r->n, LG_ROW - r->n, r->n ? ",%lld" : "%lld", v);
}

/* append n numbers */
static void lg_nums(lg_row *r, const double *v, int n)
{
  for (int i = 0; i < n; i++)
    lg_num(r, v[i]);
}

/* append a header cell "name[unit]"; name may hold one %d (index from 1) */
static void lg_col(lg_row *r, const char *name, int idx, const char *unit)
{
  char cell[64];
  if (r->n)
    r->s[r->n++] = ',';
  snprintf(cell, sizeof(cell), name, idx);
  r->n += (size_t)snprintf(r->s + r->n, LG_ROW - r->n, "%s[%s]", cell, unit);
}

/* append header cells name_x, name_y, name_z */
static void lg_col3(lg_row *r, const char *name, const char *unit)
{
  static const char *ax[3] = {"x", "y", "z"};
  char cell[64];
  for (int i = 0; i < 3; i++) {
    snprintf(cell, sizeof(cell), "%s_%s", name, ax[i]);
    lg_col(r, cell, 0, unit);
  }
}

/* append the six independent cells of a symmetric tensor */
static void lg_col_sym(lg_row *r, const char *name, const char *unit)
{
  static const char *el[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  char cell[64];
  for (int i = 0; i < 6; i++) {
    snprintf(cell, sizeof(cell), "%s_%s", name, el[i]);
    lg_col(r, cell, 0, unit);
  }
}

/* append the six independent elements of a symmetric 3x3 (row-major) */
static void lg_sym(lg_row *r, const double *m)
{
  static const int idx[6] = {0, 4, 8, 1, 2, 5};
  for (int i = 0; i < 6; i++)
    lg_num(r, m[idx[i]]);
}

/* end a row */
static void lg_end(lg_row *r)
{
  r->s[r->n++] = '\n';
}

/* header of state.csv */
static void lg_head_state(lg_row *r, int nr)
{
  lg_col(r, "step", 0, "-");
  lg_col(r, "t", 0, "s");
  lg_col3(r, "pos_c", "m");
  lg_col3(r, "vel_c", "m/s");
  lg_col(r, "q_w", 0, "-"); lg_col(r, "q_x", 0, "-"); lg_col(r, "q_y", 0, "-"); lg_col(r, "q_z", 0, "-");
  lg_col3(r, "rates", "rad/s");
  lg_col(r, "roll", 0, "rad"); lg_col(r, "pitch", 0, "rad"); lg_col(r, "yaw", 0, "rad");
  lg_col3(r, "pos_o", "m");
  lg_col3(r, "vel_o", "m/s");
  lg_col(r, "altitude", 0, "m");
  for (int i = 0; i < nr; i++)
    lg_col(r, "rotor%d", i + 1, "rad/s");
  lg_col(r, "thrust", 0, "N");
  lg_col3(r, "accel_c", "m/s^2");
  lg_col3(r, "ang_accel", "rad/s^2");
  lg_col3(r, "spec_force_o", "m/s^2");
  lg_col(r, "integ_failures", 0, "-");
  lg_end(r);
}

/* header of arm.csv */
static void lg_head_arm(lg_row *r, int nj)
{
  lg_col(r, "step", 0, "-");
  lg_col(r, "t", 0, "s");
  for (int j = 0; j < nj; j++) lg_col(r, "q%d", j + 1, "rad");
  for (int j = 0; j < nj; j++) lg_col(r, "qd%d", j + 1, "rad/s");
  for (int j = 0; j < nj; j++) lg_col(r, "qdd%d", j + 1, "rad/s^2");
  lg_col(r, "mass", 0, "kg");
  lg_col3(r, "c", "m");
  lg_col3(r, "cd", "m/s");
  lg_col3(r, "cdd", "m/s^2");
  lg_col_sym(r, "J_c", "kg m^2");
  lg_col_sym(r, "J_c_dot", "kg m^2/s");
  lg_col3(r, "h_rel", "kg m^2/s");
  lg_col3(r, "h_rel_dot", "kg m^2/s^2");
  lg_col3(r, "F_dist", "N");
  lg_col3(r, "M_dist", "N m");
  lg_end(r);
}

/* header of command.csv */
static void lg_head_cmd(lg_row *r, int nr)
{
  lg_col(r, "step", 0, "-");
  lg_col(r, "t", 0, "s");
  lg_col(r, "ctrl_step", 0, "-");
  lg_col(r, "u_T", 0, "rad/s"); lg_col(r, "u_p", 0, "rad/s"); lg_col(r, "u_r", 0, "rad/s");
  lg_col(r, "u_y", 0, "rad/s");
  for (int i = 0; i < nr; i++)
    lg_col(r, "omega%d", i + 1, "rad/s");
  lg_col(r, "clamped", 0, "-");
  lg_end(r);
}

/* one state.csv row */
static void lg_row_state(logger *lg, const hexsim_VehicleState *s)
{
  lg_row r = {0};
  lg_int(&r, (long long)s->step);
  lg_num(&r, s->t);
  lg_nums(&r, s->pos_c, 3);
  lg_nums(&r, s->vel_c, 3);
  lg_nums(&r, s->quat, 4);
  lg_nums(&r, s->rates, 3);
  lg_nums(&r, s->euler, 3);
  lg_nums(&r, s->pos_o, 3);
  lg_nums(&r, s->vel_o, 3);
  lg_num(&r, s->altitude);
  lg_nums(&r, s->rotor_speed, lg->peer.sc.plant.rotor.n);
  lg_num(&r, s->thrust);
  lg_nums(&r, s->accel_c, 3);
  lg_nums(&r, s->ang_accel, 3);
  lg_nums(&r, s->spec_force_o, 3);
  lg_int(&r, s->integ_failures);
  lg_end(&r);
  lg_put(lg, &lg->f_state, &r);
}

/* one arm.csv row from ArmState and ArmWrench of the same step */
static void lg_row_arm(logger *lg, const hexsim_ArmState *a, const hexsim_ArmWrench *w)
{
  lg_row r = {0};
  int nj = lg->peer.sc.arm.n_joints;
  lg_int(&r, (long long)a->step);
  lg_num(&r, a->t);
  lg_nums(&r, a->q, nj);
  lg_nums(&r, a->qd, nj);
  lg_nums(&r, a->qdd, nj);
  lg_num(&r, a->mass);
  lg_nums(&r, a->c, 3);
  lg_nums(&r, a->cd, 3);
  lg_nums(&r, a->cdd, 3);
  lg_sym(&r, a->J_c);
  lg_sym(&r, a->J_c_dot);
  lg_nums(&r, a->h_rel, 3);
  lg_nums(&r, a->h_rel_dot, 3);
  lg_nums(&r, w->force, 3);
  lg_nums(&r, w->moment, 3);
  lg_end(&r);
  lg_put(lg, &lg->f_arm, &r);
}

/* command.csv rows of every logged step the command holds for */
static void lg_rows_cmd(logger *lg, const hexsim_ActuatorCommand *c)
{
  int64_t end = c->step + c->hold_steps;
  if (end > lg->peer.steps)
    end = lg->peer.steps;
  for (int64_t k = c->step; k < end; k++) {
    lg_row r = {0};
    if (k % lg->every)
      continue;
    lg_int(&r, (long long)k);
    lg_num(&r, (double)k * lg->peer.dt);
    lg_int(&r, (long long)c->step);
    lg_nums(&r, c->u, 4);
    lg_nums(&r, c->omega, (int)c->n_rotors);
    lg_int(&r, c->clamped);
    lg_end(&r);
    lg_put(lg, &lg->f_cmd, &r);
  }
}

/* feed the step-response trackers with one state */
static void lg_metrics_add(logger *lg, const hexsim_VehicleState *s)
{
  const hx_scenario *sc = &lg->peer.sc;
  double y[HX_NLOOPS] = {s->altitude, s->euler[0], s->euler[1], s->euler[2]};
  double t_end = (double)lg->peer.steps * lg->peer.dt;
  for (int i = 0; i < HX_NLOOPS; i++) {
    if (!lg->mt_on[i] && s->t >= lg->t_step[i] - 1e-9) {
      double ref;
      hx_traj_eval(&sc->ref[i], t_end, &ref, NULL, NULL);
      hx_metric_begin(&lg->mt[i], lg->t_step[i], t_end, s->step > 0 ? lg->y_prev[i] : y[i], ref,
                      sc->metric_band[i]);
      lg->mt_on[i] = 1;
    }
    if (lg->mt_on[i])
      hx_metric_add(&lg->mt[i], s->t, y[i]);
    lg->y_prev[i] = y[i];
  }
}

/* time of a reference's last change: the step the figures describe */
static double lg_step_time(const hx_traj *tr)
{
  if (tr->kind == HX_TRAJ_STEPS && tr->n >= 2)
    return tr->t0 + tr->t[tr->n - 1];
  if (tr->kind == HX_TRAJ_WAYPOINTS && tr->n >= 2)
    return tr->t0 + tr->t[tr->n - 2];
  return tr->t0;
}

/* acknowledge whatever is now complete in every file (lock held) */
static void lg_progress(logger *lg)
{
  int64_t d = lg->st_next - 2;
  if (lg->row_next - 1 < d)
    d = lg->row_next - 1;
  if (lg->cmd_next - 1 < d)
    d = lg->cmd_next - 1;
  if (d > lg->peer.steps - 1)
    d = lg->peer.steps - 1;
  if (d > lg->peer.done)
    svc_peer_done(&lg->peer, d);
}

/* join ArmState and ArmWrench rows by step (lock held) */
static void lg_pump(void *arg)
{
  logger *lg = arg;
  while (lg->row_next < lg->arm_next) {
    int i = (int)(lg->row_next % SVC_RING);
    if (lg->row_next % lg->every == 0) {
      if (lg->row_next >= lg->wr_next)
        break;
      lg_row_arm(lg, &lg->arm[i], &lg->wrench[i]);
    }
    lg->row_next++;
  }
  lg_progress(lg);
}

/* listener: VehicleState */
static void lg_on_state(dds_entity_t rd, void *arg)
{
  logger *lg = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&lg->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data || !svc_peer_live(&lg->peer))
        continue;
      if (svc_peer_check(&lg->peer, buf[i].run_id, buf[i].step, lg->st_next, "VehicleState") < 0)
        break;
      if (buf[i].step % lg->every == 0)
        lg_row_state(lg, &buf[i]);
      lg_metrics_add(lg, &buf[i]);
      lg->st_next++;
    }
  lg_pump(lg);
  svc_peer_unlock(&lg->peer);
}

/* listener: ArmState */
static void lg_on_arm(dds_entity_t rd, void *arg)
{
  logger *lg = arg;
  hexsim_ArmState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&lg->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data || !svc_peer_live(&lg->peer))
        continue;
      if (svc_peer_check(&lg->peer, buf[i].run_id, buf[i].step, lg->arm_next, "ArmState") < 0)
        break;
      lg->arm[lg->arm_next++ % SVC_RING] = buf[i];
    }
  lg_pump(lg);
  svc_peer_unlock(&lg->peer);
}

/* listener: ArmWrench */
static void lg_on_wrench(dds_entity_t rd, void *arg)
{
  logger *lg = arg;
  hexsim_ArmWrench buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&lg->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data || !svc_peer_live(&lg->peer))
        continue;
      if (svc_peer_check(&lg->peer, buf[i].run_id, buf[i].step, lg->wr_next, "ArmWrench") < 0)
        break;
      lg->wrench[lg->wr_next % SVC_RING] = buf[i];
      lg->wr_next += lg->every;
    }
  lg_pump(lg);
  svc_peer_unlock(&lg->peer);
}

/* listener: ActuatorCommand */
static void lg_on_cmd(dds_entity_t rd, void *arg)
{
  logger *lg = arg;
  hexsim_ActuatorCommand buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n;
  svc_peer_lock(&lg->peer);
  while ((n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info)) > 0)
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data || !svc_peer_live(&lg->peer))
        continue;
      if (svc_peer_check(&lg->peer, buf[i].run_id, buf[i].step, lg->cmd_next, "ActuatorCommand") < 0)
        break;
      if (buf[i].hold_steps < 1 || buf[i].n_rotors < 0 || buf[i].n_rotors > hexsim_MAX_ROTORS) {
        svc_peer_fail(&lg->peer, "ActuatorCommand %lld: hold %d steps, %d rotors",
                      (long long)buf[i].step, (int)buf[i].hold_steps, (int)buf[i].n_rotors);
        break;
      }
      lg_rows_cmd(lg, &buf[i]);
      lg->cmd_next = buf[i].step + buf[i].hold_steps;
    }
  lg_pump(lg);
  svc_peer_unlock(&lg->peer);
}

/* open one CSV and write its header; 0 or -1 with a message */
static int lg_open(logger *lg, lg_csv *f, const char *name, const lg_row *head)
{
  char path[HX_PATH_MAX + 32];
  snprintf(path, sizeof(path), "%s/%s", lg->dir, name);
  f->len = 0;
  if ((f->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666)) < 0) {
    svc_log(lg->peer.args->prog, "fatal: %s: %s", path, strerror(errno));
    return -1;
  }
  lg_put(lg, f, head);
  return lg_flush(f);
}

/* the three files with their headers; 0 or -1 */
static int lg_open_all(logger *lg)
{
  const hx_scenario *sc = &lg->peer.sc;
  lg_row h1 = {0}, h2 = {0}, h3 = {0};
  lg_head_state(&h1, sc->plant.rotor.n);
  lg_head_arm(&h2, sc->arm.n_joints);
  lg_head_cmd(&h3, sc->plant.rotor.n);
  return lg_open(lg, &lg->f_state, "state.csv", &h1) < 0 || lg_open(lg, &lg->f_arm, "arm.csv", &h2) < 0 ||
                 lg_open(lg, &lg->f_cmd, "command.csv", &h3) < 0
             ? -1
             : 0;
}

/* write a JSON number, or null when not finite */
static void lg_json_num(FILE *f, double v)
{
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

/* write a JSON string with escapes */
static void lg_json_str(FILE *f, const char *s)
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
static void lg_json_metrics(FILE *f, const logger *lg)
{
  static const char *unit[HX_NLOOPS] = {"m", "rad", "rad", "rad"};
  fputs("  \"metrics\": {\n", f);
  for (int i = 0; i < HX_NLOOPS; i++) {
    hx_step_metrics m = {NAN, NAN, NAN, NAN, NAN};
    if (lg->mt_on[i])
      hx_metric_finish(&lg->mt[i], &m);
    fprintf(f, "    \"%s\": {\"response_time_s\": ", hx_loop_name(i));
    lg_json_num(f, m.response_time);
    fputs(", \"overshoot\": ", f);
    lg_json_num(f, m.overshoot);
    fputs(", \"steady_state_error\": ", f);
    lg_json_num(f, m.steady_state_error);
    fputs(", \"rise_time_s\": ", f);
    lg_json_num(f, m.rise_time);
    fputs(", \"max_abs_error\": ", f);
    lg_json_num(f, m.max_abs_error);
    fprintf(f, ", \"t_step_s\": ");
    lg_json_num(f, lg->t_step[i]);
    fprintf(f, ", \"unit\": \"%s\"}%s\n", unit[i], i + 1 < HX_NLOOPS ? "," : "");
  }
  fputs("  }\n", f);
}

/* summary.json, written to a temporary name and renamed into place; 0 or -1 */
static int lg_summary(logger *lg, int completed)
{
  char path[HX_PATH_MAX + 32], tmp[HX_PATH_MAX + 40];
  const svc_peer *p = &lg->peer;
  int64_t steps = completed ? p->steps : p->done + 1;
  double wall = p->wall_time > 0 ? p->wall_time : (p->t_first > 0 ? svc_now() - p->t_first : 0);
  FILE *f;
  snprintf(path, sizeof(path), "%s/summary.json", lg->dir);
  snprintf(tmp, sizeof(tmp), "%s.tmp", path);
  if (!(f = fopen(tmp, "w")))
    return -1;
  fputs("{\n  \"run_id\": ", f);
  lg_json_str(f, p->args->run_id);
  fputs(",\n  \"scenario\": ", f);
  lg_json_str(f, p->sc.name);
  fprintf(f, ",\n  \"status\": \"%s\",\n  \"abort_reason\": ", completed ? "completed" : "aborted");
  if (completed)
    fputs("null", f);
  else
    lg_json_str(f, p->reason[0] ? p->reason : "unknown");
  fprintf(f, ",\n  \"steps\": %lld,\n  \"steps_planned\": %lld,\n  \"dt_s\": ", (long long)steps,
          (long long)p->steps);
  lg_json_num(f, p->dt);
  fputs(",\n  \"sim_time_s\": ", f);
  lg_json_num(f, (double)steps * p->dt);
  fputs(",\n  \"wall_time_s\": ", f);
  lg_json_num(f, wall);
  fputs(",\n  \"steps_per_s\": ", f);
  lg_json_num(f, wall > 0 ? (double)steps / wall : NAN);
  fprintf(f, ",\n  \"log_every\": %d,\n  \"window\": %d,\n", lg->every, p->window);
  lg_json_metrics(f, lg);
  fputs("}\n", f);
  if (fclose(f) != 0)
    return -1;
  return rename(tmp, path);
}

/* data endpoints and what they must match before "ready" */
static int lg_endpoints(logger *lg)
{
  const svc_args *a = lg->peer.args;
  dds_entity_t pp = lg->peer.pp;
  struct { dds_entity_t *rd; const dds_topic_descriptor_t *desc; const char *name; dds_on_data_available_fn fn; } t[4] = {
    {&lg->rd_state, &hexsim_VehicleState_desc, "hexsim_VehicleState", lg_on_state},
    {&lg->rd_arm, &hexsim_ArmState_desc, "hexsim_ArmState", lg_on_arm},
    {&lg->rd_wrench, &hexsim_ArmWrench_desc, "hexsim_ArmWrench", lg_on_wrench},
    {&lg->rd_cmd, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand", lg_on_cmd}};
  svc_match m[4];
  for (int i = 0; i < 4; i++) {
    dds_listener_t *l = svc_data_listener(t[i].fn, lg);
    *t[i].rd = svc_reader(a, pp, svc_topic(a, pp, t[i].desc, t[i].name, SVC_QOS_STREAM), SVC_QOS_STREAM, l);
    dds_delete_listener(l);
  }
  m[0] = (svc_match){lg->rd_state, 0, {"plant", NULL}, "VehicleState"};
  m[1] = (svc_match){lg->rd_arm, 0, {"arm", NULL}, "ArmState"};
  m[2] = (svc_match){lg->rd_wrench, 0, {"arm", NULL}, "ArmWrench"};
  m[3] = (svc_match){lg->rd_cmd, 0, {"controller", NULL}, "ActuatorCommand"};
  return svc_peer_ready(&lg->peer, m, 4);
}

/* create the output directory (one level); 0 or -1 with a message */
static int lg_mkdir(logger *lg, const char *dir)
{
  struct stat st;
  snprintf(lg->dir, sizeof(lg->dir), "%s", dir);
  if (mkdir(dir, 0777) < 0 && errno != EEXIST) {
    svc_log(lg->peer.args->prog, "fatal: --out %s: %s", dir, strerror(errno));
    return -1;
  }
  if (stat(dir, &st) < 0 || !S_ISDIR(st.st_mode) || access(dir, W_OK) < 0) {
    svc_log(lg->peer.args->prog, "fatal: --out %s: not a writable directory", dir);
    return -1;
  }
  return 0;
}

/* set up from the run's scenario; 0 or -1 */
static int lg_setup(logger *lg)
{
  const hx_scenario *sc = &lg->peer.sc;
  lg->every = sc->log_every > 0 ? sc->log_every : 1;
  for (int i = 0; i < HX_NLOOPS; i++)
    lg->t_step[i] = lg_step_time(&sc->ref[i]);
  if (lg_open_all(lg) < 0)
    return -1;
  return lg_endpoints(lg);
}

/* flush the files and write the summary; returns the exit code */
static int lg_finish(logger *lg, int code)
{
  int bad = 0;
  svc_peer_lock(&lg->peer);
  bad |= lg_flush(&lg->f_state) | lg_flush(&lg->f_arm) | lg_flush(&lg->f_cmd);
  if (lg->io_error || bad) {
    svc_log(lg->peer.args->prog, "error: writing the CSV files in %s failed", lg->dir);
    code = SVC_EXIT_ABORT;
  }
  if (code != SVC_EXIT_OK && !lg->peer.reason[0])
    snprintf(lg->peer.reason, sizeof(lg->peer.reason), "the logger stopped");
  if (lg_summary(lg, code == SVC_EXIT_OK) < 0) {
    svc_log(lg->peer.args->prog, "error: writing %s/summary.json failed", lg->dir);
    code = SVC_EXIT_ABORT;
  }
  svc_peer_unlock(&lg->peer);
  return code;
}

int main(int argc, char **argv)
{
  svc_args a;
  logger *lg;
  int r = svc_args_parse(&a, argc, argv, SVC_OPT_OUT,
                         "The hexsim logger: state.csv, arm.csv, command.csv and summary.json\n"
                         "of one run in --out DIR.");
  if (r)
    return r > 0 ? SVC_EXIT_OK : SVC_EXIT_SETUP;
  svc_signals_install();
  lg = calloc(1, sizeof(*lg));
  lg->f_state.fd = lg->f_arm.fd = lg->f_cmd.fd = -1;
  lg->peer.args = &a;
  if (lg_mkdir(lg, a.out_dir) < 0) {
    free(lg);
    return SVC_EXIT_SETUP;
  }
  svc_peer_init(&lg->peer, &a, "logger", lg_pump, lg);
  if (svc_peer_params(&lg->peer) < 0 || lg_setup(lg) < 0) {
    svc_peer_fini(&lg->peer);
    free(lg);
    return SVC_EXIT_SETUP;
  }
  r = svc_peer_run(&lg->peer);
  r = lg_finish(lg, r);
  svc_peer_fini(&lg->peer);
  close(lg->f_state.fd);
  close(lg->f_arm.fd);
  close(lg->f_cmd.fd);
  free(lg);
  return r;
}
