/* libhexsim: the hexsim co-simulation in one process, as a C library.
 *
 * A run here is `hexsim run SCENARIO --inprocess`: the same step functions in the protocol's
 * order, the same files in the output folder (state.csv, arm.csv, command.csv, scenario.yaml,
 * summary.json; docs/summary.schema.json describes the last). No DDS, no threads, no global
 * state: handles are independent, each used by one thread at a time.
 *
 *   char err[512];
 *   hexsim_sim *s = hexsim_open("hover-arm.yaml", err, sizeof err);
 *   hexsim_set(s, "run.duration=5");
 *   if (hexsim_run(s, "out/try", NULL) == 0)
 *     hexsim_summary_number(s, "/metrics/altitude/max_abs_error", &e);
 *   hexsim_close(s);
 *
 * Build with `pkg-config --cflags --libs hexsim`.
 */
#ifndef HEXSIM_H
#define HEXSIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HEXSIM_API_VERSION 1   /* bumped on any incompatible change of this header */

/* one scenario with its settings, and the outcome of its last run */
typedef struct hexsim_sim hexsim_sim;

/* the library's version ("0.1.0") */
const char *hexsim_version(void);

/* the git commit the library was built from, or "unknown" */
const char *hexsim_commit(void);

/* load and check a scenario file (its `base:` files relative to it); a handle, or NULL with
 * "file:line: key: message" in err */
hexsim_sim *hexsim_open(const char *scenario, char *err, size_t errlen);

/* lay one KEY=VALUE setting over the scenario (dotted keys, as `hexsim run --set`); later
 * settings win. 0, or -1 when the scenario with it does not load (the setting is then dropped;
 * hexsim_error says why) */
int hexsim_set(hexsim_sim *sim, const char *key_value);

/* run the scenario with its settings, writing the run's files into out_dir (created, one
 * level) under run id run_id (NULL: "inprocess"). 0 when the run completed; 1 when it was
 * aborted (summary.json says why); -1 when it could not start. hexsim_error says why */
int hexsim_run(hexsim_sim *sim, const char *out_dir, const char *run_id);

/* the last run's summary.json as text (valid until the next run or hexsim_close), or NULL */
const char *hexsim_summary(const hexsim_sim *sim);

/* a number of the last run's summary.json by path ("/steps", "/metrics/roll/overshoot");
 * 0 with *value, or -1 when there is no such number (absent, null or not a number) */
int hexsim_summary_number(const hexsim_sim *sim, const char *path, double *value);

/* the last error's message, "" if none */
const char *hexsim_error(const hexsim_sim *sim);

/* free the handle (NULL is allowed) */
void hexsim_close(hexsim_sim *sim);

#ifdef __cplusplus
}
#endif

#endif
