/* hx_cosim: a whole run in one process (see the header). */
#include "hx_cosim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hx_armsim.h"
#include "hx_ctl.h"
#include "hx_plantsim.h"
#include "hx_records.h"
#include "hx_validate.h"

/* the participants that take samples, in the order of summary.json's "rejected" */
enum { CS_PLANT, CS_ARM, CS_CONTROLLER, CS_LOGGER, CS_N };
static const char *const cs_name[CS_N] = {"plant", "arm", "controller", "logger"};

/* the participants of one run */
typedef struct {
  hx_plantsim plant;            /* the plant */
  hx_ctl ctl;                   /* the controller: the scenario's entry of the table */
  hx_records rec;               /* the logger's files */
  hx_vehicle_msg to_ctl;        /* the last state the plant sent the controller */
  hx_cmd_msg cmd;               /* the controller's last command */
  int64_t ctl_last;             /* step of the last state the controller took, -1 before */
  int64_t cmd_last;             /* step of the last command the plant took, -1 before */
  int64_t rec_last;             /* step of the last plant record taken, -1 before */
  int64_t arm_last;             /* step of the last arm record the logger took, -1 before */
  int64_t mp_last;              /* step of the last arm motion the plant took, -1 before */
  hx_val_counts val[CS_N];      /* each participant's verdicts on the samples it took */
} cosim;

/* monotonic time, s */
static double cosim_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* participant who's verdict r on its sample of topic at step: counted as the services count
 * theirs; a rejected sample ends the run, since in process no other comes (over DDS the step
 * deadline would: the reason is the clock's); 0, or -1 with the reason in err */
static int cosim_take(cosim *c, int who, const char *topic, int64_t step, hx_val_reason r,
                      char *err, size_t errlen)
{
  char counts[160];
  hx_val_count(&c->val[who], r);
  if (r == HX_VAL_OK)
    return 0;
  hx_val_format(&c->val[who], counts, sizeof(counts));
  snprintf(err, errlen, "%s: step %lld: no valid %s (%s)", cs_name[who], (long long)step, topic,
           counts);
  return -1;
}

/* a plant record, as the arm and the logger each take it: valid, the next record step */
static hx_val_reason cosim_check_record(const hx_scenario *sc, const cosim *c,
                                        const hx_plant_record *pr)
{
  hx_val_reason r = hx_validate_record(sc, pr);
  return r != HX_VAL_OK ? r
                        : hx_validate_step(pr->step, hx_msg_record_next(sc, c->rec_last + 1), c->rec_last);
}

/* an arm record, as the logger takes it: valid, of a step of the run, the next arm record step */
static hx_val_reason cosim_check_arm(const hx_scenario *sc, const cosim *c, const hx_arm_msg *am)
{
  hx_val_reason r = hx_validate_arm(sc, am);
  if (r == HX_VAL_OK && (am->step < 0 || am->step >= sc->steps))
    r = HX_VAL_RANGE;
  return r != HX_VAL_OK ? r
                        : hx_validate_step(am->step, hx_msg_arm_next(sc, c->arm_last + 1), c->arm_last);
}

/* a write of the files failed: the run aborts at once, as the logger service's does, with the
 * file and the step (`no space left writing state.csv at step K`); -1 */
static int cosim_write_failed(const cosim *c, int64_t step, char *err, size_t errlen)
{
  char what[160] = "a write failed";
  hx_records_error(&c->rec, what, sizeof(what));
  snprintf(err, errlen, "%s at step %lld", what, (long long)step);
  return -1;
}

/* the records a plant step made, for the log, and the arm's record of each logged step from the
 * state in the plant's record; every one validated by whoever takes it; 0 or -1 */
static int cosim_log(const hx_scenario *sc, cosim *c, const hx_plantsim_out *out, char *err,
                     size_t errlen)
{
  for (int i = 0; i < out->n_records; i++) {
    const hx_plant_record *pr = &out->record[i];
    hx_val_reason r = cosim_check_record(sc, c, pr);
    if (cosim_take(c, CS_ARM, "PlantRecords", pr->step, r, err, errlen) < 0 ||
        cosim_take(c, CS_LOGGER, "PlantRecords", pr->step, r, err, errlen) < 0)
      return -1;
    c->rec_last = pr->step;
    if (hx_records_plant(sc, &c->rec, pr) < 0)
      return cosim_write_failed(c, pr->step, err, errlen);
    if (pr->step < sc->steps) {
      hx_arm_msg am;
      hx_armsim_record(sc, pr->step, &pr->state, &am);
      if (cosim_take(c, CS_LOGGER, "ArmStates", am.step, cosim_check_arm(sc, c, &am), err, errlen) < 0)
        return -1;
      c->arm_last = am.step;
      if (hx_records_arm(sc, &c->rec, &am) < 0)
        return cosim_write_failed(c, am.step, err, errlen);
    }
  }
  return 0;
}

/* the samples a plant step made: the state for the controller, validated as the controller
 * takes it, and the records; 0 or -1 */
static int cosim_deliver(const hx_scenario *sc, cosim *c, const hx_plantsim_out *out, char *err,
                         size_t errlen)
{
  if (out->send_state) {
    hx_val_reason r = hx_validate_vehicle(sc, &out->state);
    if (r == HX_VAL_OK)
      r = hx_validate_step(out->state.step, c->ctl.next, c->ctl_last);
    if (cosim_take(c, CS_CONTROLLER, "VehicleState", out->state.step, r, err, errlen) < 0)
      return -1;
    c->to_ctl = out->state;
    c->ctl_last = out->state.step;
  }
  return cosim_log(sc, c, out, err, errlen);
}

/* the arm's motion over step k, validated as the plant takes it (each step once: the start and
 * step 0 share theirs); 0 or -1 */
static int cosim_motion(const hx_scenario *sc, cosim *c, int64_t k, hx_arm_motion *m, char *err,
                        size_t errlen)
{
  hx_armsim_motion(sc, k, m);
  if (k <= c->mp_last)
    return 0;
  c->mp_last = k;
  return cosim_take(c, CS_PLANT, "ArmMotion", k, hx_validate_motion(sc, m), err, errlen);
}

/* the controller's command for step k (with the arm's mass properties at t_k, as the services'
 * controller computes them), validated as the plant takes it; 0 or -1 */
static int cosim_command(const hx_scenario *sc, cosim *c, int64_t k, char *err, size_t errlen)
{
  hx_val_reason r;
  hx_massprops mp;
  hx_armsim_massprops(sc, k, &mp);
  if (hx_ctl_step(&c->ctl, sc, &c->to_ctl, &mp, &c->cmd, err, errlen) < 0)
    return -1;
  r = hx_validate_command(sc, &c->cmd);
  if (r == HX_VAL_OK)
    r = hx_validate_step(c->cmd.step, k, c->cmd_last);
  if (cosim_take(c, CS_PLANT, "ActuatorCommand", k, r, err, errlen) < 0)
    return -1;
  c->cmd_last = c->cmd.step;
  return 0;
}

/* step k: the arm's motion, the controller where a command starts, the plant; 0 or -1 */
static int cosim_step(const hx_scenario *sc, cosim *c, int64_t k, char *err, size_t errlen)
{
  hx_arm_motion m;
  hx_plantsim_out out;
  if (cosim_motion(sc, c, k, &m, err, errlen) < 0)
    return -1;
  if (hx_plantsim_needs_command(&c->plant) && cosim_command(sc, c, k, err, errlen) < 0)
    return -1;
  if (hx_plantsim_step(sc, &c->plant, &c->cmd, &m, &out, err, errlen) < 0)
    return -1;
  return cosim_deliver(sc, c, &out, err, errlen);
}

/* start: step 0's motion, the plant's initial state; 0 or -1 */
static int cosim_start(const hx_scenario *sc, cosim *c, char *err, size_t errlen)
{
  hx_arm_motion m0;
  hx_plantsim_out out;
  c->ctl_last = c->cmd_last = c->rec_last = c->arm_last = c->mp_last = -1;
  if (hx_plantsim_init(sc, &c->plant, err, errlen) < 0 ||
      cosim_motion(sc, c, 0, &m0, err, errlen) < 0)
    return -1;
  if (hx_plantsim_start(sc, &c->plant, &m0, &out, err, errlen) < 0)
    return -1;
  return cosim_deliver(sc, c, &out, err, errlen);
}

/* the summary and the end of the files; 0, or -1 with a reason */
static int cosim_finish(const hx_scenario *sc, cosim *c, const char *run_id, hx_cosim_result *res)
{
  hx_run_summary sum = {run_id ? run_id : "inprocess", res->completed, res->reason, res->steps,
                        res->wall_time, 0, 0, {{0}}};
  int bad = hx_records_close(&c->rec);
  hx_records_services(&sum);
  for (int i = 0; i < CS_N; i++)
    sum.rejected[i].counts = c->val[i];
  if (hx_records_summary(sc, &c->rec, &sum) < 0)
    bad = -1;
  if (bad && res->completed) {
    res->completed = 0;
    snprintf(res->reason, sizeof(res->reason), "writing the files in %s failed", c->rec.dir);
  }
  return res->completed ? 0 : -1;
}

int hx_cosim_run(const hx_scenario *sc, const char *run_id, const char *out_dir, hx_cosim_result *res)
{
  memset(res, 0, sizeof(*res));
  if (hx_ctl_check(sc->controller, res->reason, sizeof(res->reason)) < 0)
    return -1;
  return hx_cosim_run_with(sc, hx_ctl_find(sc->controller), run_id, out_dir, res);
}

int hx_cosim_run_with(const hx_scenario *sc, const hx_ctl_entry *ctl, const char *run_id,
                      const char *out_dir, hx_cosim_result *res)
{
  cosim *c = calloc(1, sizeof(*c));
  char err[256] = "";
  double t0;
  int r;
  memset(res, 0, sizeof(*res));
  if (!c) {
    snprintf(res->reason, sizeof(res->reason), "out of memory");
    return -1;
  }
  /* the controller first: an unknown name or a law that cannot start leaves no files */
  if (hx_ctl_open_entry(&c->ctl, ctl, sc, err, sizeof(err)) < 0) {
    snprintf(res->reason, sizeof(res->reason), "controller: %.200s", err);
    free(c);
    return -1;
  }
  if (hx_records_open(sc, &c->rec, out_dir, err, sizeof(err)) < 0) {
    snprintf(res->reason, sizeof(res->reason), "%s", err);
    hx_records_close(&c->rec);
    hx_ctl_close(&c->ctl);
    free(c);
    return -1;
  }
  res->started = 1;
  t0 = cosim_now();
  r = cosim_start(sc, c, err, sizeof(err));
  for (int64_t k = 0; r == 0 && k < sc->steps; k++) {
    if ((r = cosim_step(sc, c, k, err, sizeof(err))) == 0)
      res->steps = k + 1;
  }
  res->wall_time = cosim_now() - t0;
  res->completed = r == 0;
  if (r < 0)
    snprintf(res->reason, sizeof(res->reason), "%s", err);
  r = cosim_finish(sc, c, run_id, res);
  hx_plantsim_free(&c->plant);
  hx_ctl_close(&c->ctl);
  free(c);
  return r;
}
