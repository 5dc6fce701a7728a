/* hx_validate: the checks every sample a service takes must pass before it is used.
 *
 * Pure functions over the plain samples of hx_msg (no DDS): the services call them on each
 * sample they take, the in-process runner can too, and the fuzz targets drive them with
 * arbitrary bytes. A rejected sample is counted by reason and never used; the service goes on
 * waiting for a valid one, and the step deadline ends the run if none comes. docs/protocol.md
 * ("Validation") gives the rules and which of them abort instead of ignoring.
 */
#ifndef HX_VALIDATE_H
#define HX_VALIDATE_H

#include <stddef.h>
#include <stdint.h>
#include "hx_msg.h"
#include "hx_scenario.h"

/* why a sample was rejected; HX_VAL_OK = accepted */
typedef enum {
  HX_VAL_OK = 0,
  HX_VAL_NONFINITE,    /* a NaN or infinite value */
  HX_VAL_RANGE,        /* a value outside the scenario's limits (rotor speeds, counts, hold) */
  HX_VAL_RUN_ID,       /* the sample belongs to another run */
  HX_VAL_DUPLICATE,    /* the step was already taken */
  HX_VAL_STALE,        /* the step is before the one expected */
  HX_VAL_FUTURE,       /* the step is after the one expected */
  HX_VAL_SOURCE,       /* from a writer other than the one the service follows */
  HX_VAL_N             /* number of reasons */
} hx_val_reason;

/* rejected samples by reason, of one topic or all topics of a service */
typedef struct {
  uint64_t accepted;                /* samples accepted */
  uint64_t rejected[HX_VAL_N];      /* samples rejected, by reason (rejected[HX_VAL_OK] unused) */
} hx_val_counts;

/* the short machine name of a reason ("nonfinite", "range", "run_id", ...), for logs and JSON */
const char *hx_val_reason_name(hx_val_reason r);

/* where a step index stands against the one expected: OK, DUPLICATE (already taken: step <=
 * last_taken), STALE (step < expected but not yet taken), or FUTURE (step > expected) */
hx_val_reason hx_validate_step(int64_t step, int64_t expected, int64_t last_taken);

/* a run id string of at most cap bytes equal to the run's own (NUL-terminated within cap) */
hx_val_reason hx_validate_run_id(const char *got, size_t cap, const char *run_id);

/* an actuator command against the scenario: every number finite, n_rotors = the vehicle's,
 * hold_steps = the controller period in steps, each omega within [omega_min, omega_max] */
hx_val_reason hx_validate_command(const hx_scenario *sc, const hx_cmd_msg *cmd);

/* a vehicle state: every number finite, n_rotors = the vehicle's, the quaternion of unit norm
 * (to 1e-6) */
hx_val_reason hx_validate_vehicle(const hx_scenario *sc, const hx_vehicle_msg *st);

/* composite mass properties: finite, mass > 0, J_o and J_c symmetric (to 1e-9 relative) and
 * positive definite */
hx_val_reason hx_validate_massprops(const hx_massprops *mp);

#define HX_VAL_RATE_MAX 1e4    /* rad/s, the largest joint rate a motion may carry */
#define HX_VAL_ACCEL_MAX 1e8   /* rad/s^2, the largest joint acceleration */

/* a step's joint motion against the scenario's arm: every number finite, the angles at both
 * ends within the joint limits, the rates and accelerations within HX_VAL_RATE_MAX and
 * HX_VAL_ACCEL_MAX */
hx_val_reason hx_validate_motion(const hx_scenario *sc, const hx_arm_motion *m);

/* an arm state record (for the logger): finite, its mass properties as hx_validate_massprops,
 * n_joints = the arm's */
hx_val_reason hx_validate_arm(const hx_scenario *sc, const hx_arm_msg *arm);

/* one plant record (PlantRecords, for the arm and the logger) of a run of sc->steps steps: its
 * state as hx_validate_vehicle, of its step; below the last step the command in force over it,
 * valid (hx_validate_command) and holding over that step; at the last step none */
hx_val_reason hx_validate_record(const hx_scenario *sc, const hx_plant_record *rec);

/* count one verdict */
void hx_val_count(hx_val_counts *c, hx_val_reason r);

/* total rejected samples */
uint64_t hx_val_rejected_total(const hx_val_counts *c);

/* "3 rejected: 2 nonfinite, 1 range" (only the reasons counted; "0 rejected" if none) into buf of
 * len bytes, truncated to fit; returns the length written */
size_t hx_val_format(const hx_val_counts *c, char *buf, size_t len);

#endif
