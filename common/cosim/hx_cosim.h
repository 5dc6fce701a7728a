/* hx_cosim: a whole run in one process, over the very same step functions
 * as the distributed services.
 *
 * The services (services/) are thin adapters: each reads its samples, calls
 * its participant's step functions in common/ (hx_plantsim, hx_armsim,
 * the controller table hx_ctl, hx_records) and writes its samples. This runner calls the same
 * functions with the same data, in the order the step protocol defines
 * (docs/protocol.md):
 *   plant start (step 0's mass properties) -> state 0;
 *   step k: controller update on the state at t_k where a command starts ->
 *   arm mass properties of k -> plant step k -> the log records due (the
 *   plant's, and the arm's from the state at t_k) -> the next state.
 * Every sample passed is validated as the service taking it validates it
 * (hx_validate: the controller's states, the plant's commands and mass
 * properties, the arm's and the logger's records) and counted into
 * summary.json's "rejected"; a rejected one ends the run, since in process no
 * other comes (over DDS the step deadline would), with the reason
 * "PARTICIPANT: step K: no valid TOPIC (COUNTS)".
 * So its state.csv, arm.csv and command.csv are byte-identical to a
 * distributed run of the same scenario; summary.json differs only in the
 * run id, the window and the wall-clock figures. No DDS, no threads.
 */
#ifndef HX_COSIM_H
#define HX_COSIM_H

#include <stddef.h>
#include <stdint.h>
#include "hx_ctl.h"
#include "hx_scenario.h"

/* how a run in process ended */
typedef struct {
  int started;            /* 1 once the files are open and the run began (0: a setup error) */
  int completed;          /* 1: every step done */
  int64_t steps;          /* steps done */
  double wall_time;       /* s, wall-clock time of the steps */
  char reason[256];       /* why it stopped early ("" when completed) */
} hx_cosim_result;

/* run the scenario in process with its controller (sc->controller, an entry of hx_ctl's table),
 * writing the log files into out_dir (created) under run id run_id (NULL: "inprocess"); an
 * unknown controller or one that cannot start is a setup error (res->started 0, no files);
 * 0 when completed, -1 with res->reason when it failed (the files
 * then hold every complete row up to the failure and summary.json says "aborted") */
int hx_cosim_run(const hx_scenario *sc, const char *run_id, const char *out_dir, hx_cosim_result *res);

/* the same with the controller entry ctl (one of the table's, or a caller's own) in place of
 * the scenario's controller.name */
int hx_cosim_run_with(const hx_scenario *sc, const hx_ctl_entry *ctl, const char *run_id,
                      const char *out_dir, hx_cosim_result *res);

#endif
