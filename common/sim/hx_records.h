/* hx_records: the files of a run, without DDS: state.csv, arm.csv,
 * command.csv and summary.json.
 *
 * One row every log_every steps: state.csv the state at t_k (k = 0..N),
 * arm.csv the arm's record (k = 0..N-1), command.csv the command in force at
 * step k (k = 0..N-1). Each header names every column with its unit as
 * "name[unit]"; numbers are printed with %.17g, so a row holds the exact
 * doubles. Every row's bytes come from one function (hx_records_row_*), and
 * the files are fed through hx_records_plant / hx_records_arm, which both
 * services/logger.c and the in-process runner (hx_cosim) call: the two write
 * byte-identical CSVs. Rows are built whole and written in blocks of whole
 * rows, so a file never holds a partial line.
 *
 * summary.json: its schema version (docs/summary.schema.json), the hexsim
 * version and commit, status, abort reason, steps and times, the integrator,
 * and the step-response figures (hx_metrics) of the four loops against the
 * scenario's references, computed from the states the log holds (every logged
 * step and the final state), so they can be recomputed from state.csv. The
 * launcher then adds what only it knows (hx_records_provenance): the
 * controller that ran, the --set list, and which host ran which service; and
 * it writes scenario.yaml, the flattened scenario as run.
 */
#ifndef HX_RECORDS_H
#define HX_RECORDS_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>
#include "hx_metrics.h"
#include "hx_msg.h"
#include "hx_pid.h"
#include "hx_scenario.h"
#include "hx_validate.h"

#define HX_ROW_MAX 8192            /* bytes of the longest row */
#define HX_CSV_BUF (1 << 16)       /* bytes of whole rows buffered per file */

/* one CSV row (or header) being built */
typedef struct {
  size_t n;                        /* characters so far */
  char s[HX_ROW_MAX];              /* text, ending in '\n' once complete (not NUL-terminated) */
} hx_row;

/* one CSV file written in whole rows: a write that fails part-way is cut back to the last whole
 * row, and nothing is written after a failure */
typedef struct {
  int fd;                          /* open file, -1 if none */
  int error;                       /* 1 after a write failed */
  int err_no;                      /* errno of the failed write (ENOSPC: the disk is full) */
  char name[32];                   /* file name, for messages ("state.csv") */
  long long size;                  /* bytes in the file, whole rows */
  size_t len;                      /* bytes buffered */
  char buf[HX_CSV_BUF];            /* whole rows not yet written */
} hx_csv;

/* the files of one run and the step-response trackers */
typedef struct {
  char dir[HX_PATH_MAX];           /* output directory */
  hx_csv state, arm, cmd;          /* state.csv, arm.csv, command.csv */
  hx_metric_tracker mt[HX_NLOOPS]; /* step-response figures of each loop */
  int mt_on[HX_NLOOPS];            /* 1 once a tracker has begun */
  double t_step[HX_NLOOPS];        /* s, time of each reference's (last) change */
  double y_prev[HX_NLOOPS];        /* last measurement of each loop (m, rad) */
  int64_t n_states;                /* state samples the trackers have seen */
  int summary_fd;                  /* summary.json.tmp, its room taken at open (-1: none) */
} hx_records;

#define HX_SUMMARY_ROOM 16384      /* bytes set aside for summary.json when the files open */

#define HX_SUMMARY_SCHEMA 1        /* summary.json's schema_version (docs/summary.schema.json) */
#define HX_SUM_SERVICES 9          /* services summary.json counts rejections of: participants + the clock */

/* what one service rejected, for summary.json's "rejected" */
typedef struct {
  const char *name;                /* the service ("plant", "arm", "controller", "logger", "clock") */
  hx_val_counts counts;            /* its verdicts on the samples it took */
} hx_sum_service;

/* how a run ended, for summary.json */
typedef struct {
  const char *run_id;              /* the run's id */
  int completed;                   /* 1: every step done; 0: aborted */
  const char *reason;              /* why it was aborted (NULL or "" when completed) */
  int64_t steps;                   /* steps done (N when completed) */
  double wall_time;                /* s, wall-clock time of the run (0: unknown) */
  int window;                      /* W the run used (0 in process) */
  int n_services;                  /* entries of rejected[], <= HX_SUM_SERVICES */
  hx_sum_service rejected[HX_SUM_SERVICES]; /* each service's rejected samples */
} hx_run_summary;

/* what the launcher of a run knows beyond its scenario, for summary.json */
typedef struct {
  const char *controller;          /* the controller that ran (its name, or the command run) */
  const char *const *sets;         /* the KEY=VALUE settings laid over the scenario, in order */
  int nsets;                       /* entries of sets */
  int inprocess;                   /* 1: one process (hx_cosim); 0: one process per service */
  const char *only;                /* the services this host ran ("logger,plant"), NULL: all */
  int domain;                      /* the DDS domain id of the run (processes only) */
} hx_provenance;

/* write s to f as a JSON string: quoted, with '"', '\\' and control characters escaped */
void hx_json_str(FILE *f, const char *s);
/* header of state.csv */
void hx_records_head_state(const hx_scenario *sc, hx_row *r);
/* header of arm.csv */
void hx_records_head_arm(const hx_scenario *sc, hx_row *r);
/* header of command.csv */
void hx_records_head_cmd(const hx_scenario *sc, hx_row *r);

/* the state.csv row of a state */
void hx_records_row_state(const hx_scenario *sc, const hx_vehicle_msg *s, hx_row *r);
/* the arm.csv row of an arm record */
void hx_records_row_arm(const hx_scenario *sc, const hx_arm_msg *a, hx_row *r);
/* the command.csv row of step k under command c */
void hx_records_row_cmd(const hx_scenario *sc, int64_t k, const hx_cmd_msg *c, hx_row *r);

/* open a CSV file dir/name (truncated) and write its header; 0, or -1 with a message in err */
int hx_csv_open(hx_csv *f, const char *dir, const char *name, const hx_row *head, char *err,
                size_t errlen);
/* add one whole row, writing the buffered whole rows out first if it would not fit; 0, or -1 once
 * a write failed (f->error set; the row is dropped) */
int hx_csv_put(hx_csv *f, const hx_row *r);
/* write the buffered rows out; 0, or -1 (f->error set) */
int hx_csv_flush(hx_csv *f);
/* flush and close; 0, or -1 if any write failed */
int hx_csv_close(hx_csv *f);

/* create the directory dir (one level) if it is not there and check that it is writable;
 * 0, or -1 with a message in err */
int hx_records_mkdir(const char *dir, char *err, size_t errlen);
/* create the output directory (one level), open the three files with their headers and set
 * aside HX_SUMMARY_ROOM bytes for summary.json, so that a disk filled by the run still takes the
 * summary that says so; 0, or -1 with a message in err */
int hx_records_open(const hx_scenario *sc, hx_records *rec, const char *dir, char *err,
                    size_t errlen);
/* one PlantRecord: its state.csv and command.csv rows where logged, and the trackers; 0, or -1
 * once a write failed (hx_records_error says which) */
int hx_records_plant(const hx_scenario *sc, hx_records *rec, const hx_plant_record *pr);
/* one arm record: its arm.csv row; 0, or -1 once a write failed */
int hx_records_arm(const hx_scenario *sc, hx_records *rec, const hx_arm_msg *a);
/* after a failed write: "no space left writing state.csv" (or the system's reason for another
 * error) into msg; 0, or -1 if no write failed */
int hx_records_error(const hx_records *rec, char *msg, size_t len);
/* write every buffered row out; 0, or -1 if any write failed */
int hx_records_flush(hx_records *rec);
/* the five services of a run in rejected[] (plant, arm, controller, logger, clock), nothing
 * counted yet (the in-process runner then lays its participants' counts over them) */
void hx_records_services(hx_run_summary *sum);

/* write summary.json (into the room set aside at open, renamed into place); 0 or -1 */
int hx_records_summary(const hx_scenario *sc, const hx_records *rec, const hx_run_summary *sum);
/* 1 if the --only list ("logger,plant"; NULL: every service) names the service */
int hx_records_runs(const char *only, const char *name);
/* write dir/scenario.yaml (dir exists): the scenario file with its settings, flattened as run;
 * 0, or -1 with a message in err */
int hx_records_scenario(const char *dir, const char *path, const char *const *sets, int nsets,
                        char *err, size_t errlen);
/* add the launcher's provenance to dir/summary.json as hx_records_summary wrote it, with this
 * host's name and the services it ran; 0, or -1 */
int hx_records_provenance(const char *dir, const hx_provenance *pv);
/* flush and close the CSV files; 0, or -1 if any write failed */
int hx_records_close(hx_records *rec);
/* after hx_records_summary (or instead of it): close everything and give the summary's room
 * back (summary.json.tmp removed) */
void hx_records_release(hx_records *rec);

#endif
