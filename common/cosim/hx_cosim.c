/* hx_cosim: a whole run in one process (see the header). */
#include "hx_cosim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hx_armsim.h"
#include "hx_ctlsim.h"
#include "hx_plantsim.h"
#include "hx_records.h"

/* the participants of one run */
typedef struct {
  hx_plantsim plant;            /* the plant */
  hx_ctlsim ctl;                /* the controller */
  hx_records rec;               /* the logger's files */
  hx_vehicle_msg to_ctl;        /* the last state the plant sent the controller */
  hx_cmd_msg cmd;               /* the controller's last command */
} cosim;

/* monotonic time, s */
static double cosim_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the samples a plant step made: the state for the controller, the records for the log,
 * and the arm's record of each logged step from the state in the plant's record */
static void cosim_deliver(const hx_scenario *sc, cosim *c, const hx_plantsim_out *out)
{
  if (out->send_state)
    c->to_ctl = out->state;
  for (int i = 0; i < out->n_records; i++) {
    const hx_plant_record *pr = &out->record[i];
    hx_records_plant(sc, &c->rec, pr);
    if (pr->step < sc->steps) {
      hx_arm_msg am;
      hx_armsim_record(sc, pr->step, &pr->state, &am);
      hx_records_arm(sc, &c->rec, &am);
    }
  }
}

/* step k: the controller where a command starts, the arm's motion over the step, the plant; 0 or -1 */
static int cosim_step(const hx_scenario *sc, cosim *c, int64_t k, char *err, size_t errlen)
{
  hx_arm_motion m;
  hx_plantsim_out out;
  if (hx_plantsim_needs_command(&c->plant) &&
      hx_ctlsim_update(sc, &c->ctl, &c->to_ctl, &c->cmd, err, errlen) < 0)
    return -1;
  hx_armsim_motion(sc, k, &m);
  if (hx_plantsim_step(sc, &c->plant, &c->cmd, &m, &out, err, errlen) < 0)
    return -1;
  cosim_deliver(sc, c, &out);
  return 0;
}

/* start: step 0's motion, the plant's initial state; 0 or -1 */
static int cosim_start(const hx_scenario *sc, cosim *c, char *err, size_t errlen)
{
  hx_arm_motion m0;
  hx_plantsim_out out;
  hx_ctlsim_init(sc, &c->ctl);
  if (hx_plantsim_init(sc, &c->plant, err, errlen) < 0)
    return -1;
  hx_armsim_motion(sc, 0, &m0);
  if (hx_plantsim_start(sc, &c->plant, &m0, &out, err, errlen) < 0)
    return -1;
  cosim_deliver(sc, c, &out);
  return 0;
}

/* the summary and the end of the files; 0, or -1 with a reason */
static int cosim_finish(const hx_scenario *sc, cosim *c, const char *run_id, hx_cosim_result *res)
{
  hx_run_summary sum = {run_id ? run_id : "inprocess", res->completed, res->reason, res->steps,
                        res->wall_time, 0, 0, {{0}}};
  int bad = hx_records_close(&c->rec);
  hx_records_services(&sum);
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
  cosim *c = calloc(1, sizeof(*c));
  char err[256] = "";
  double t0;
  int r;
  memset(res, 0, sizeof(*res));
  if (!c) {
    snprintf(res->reason, sizeof(res->reason), "out of memory");
    return -1;
  }
  if (hx_records_open(sc, &c->rec, out_dir, err, sizeof(err)) < 0) {
    snprintf(res->reason, sizeof(res->reason), "%s", err);
    hx_records_close(&c->rec);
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
  free(c);
  return r;
}
