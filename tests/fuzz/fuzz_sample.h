/* fuzz_sample.h: the input layout of fuzz_sample, shared with its seed writer.
 *
 * An input is one kind byte and the bytes of one sample of that kind, laid over a zeroed struct
 * of the host's layout (short inputs leave the rest zero, extra bytes are ignored). The run id
 * kind takes the bytes as they are: a string of exactly that many bytes, maybe unterminated.
 */
#ifndef FUZZ_SAMPLE_H
#define FUZZ_SAMPLE_H

#include <stddef.h>
#include <stdint.h>
#include "hx_msg.h"
#include "hx_scenario.h"

/* the scenario the samples are validated against (relative to the project root) */
#define FZ_SCENARIO "scenarios/manipulator.yaml"

/* the run id samples must carry */
#define FZ_RUN_ID "fuzz-run-0001"

/* what the bytes after the kind byte are (the kind byte is taken modulo FZ_KIND_N) */
typedef enum {
  FZ_COMMAND = 0,     /* hx_cmd_msg */
  FZ_VEHICLE,         /* hx_vehicle_msg */
  FZ_MOTION,          /* hx_arm_motion */
  FZ_ARM,             /* hx_arm_msg */
  FZ_STEP,            /* fz_step_triple */
  FZ_RUN_ID_BYTES,    /* a run id string of arbitrary bytes */
  FZ_KIND_N
} fz_kind;

/* the arguments of hx_validate_step */
typedef struct {
  int64_t step;       /* the sample's step */
  int64_t expected;   /* the step the service waits for */
  int64_t last_taken; /* the last step it took */
} fz_step_triple;

/* the run's fixed data: read-only once loaded */
typedef struct {
  hx_scenario sc;       /* FZ_SCENARIO */
  hx_arm_motion m0;     /* the arm's motion over step 0, as the arm sends it */
  hx_cmd_msg trim;      /* the hover command of step 0 (what the controller sends at step 0) */
} fz_world;

/* load FZ_SCENARIO and derive the rest (fuzz_world.c); 0, or -1 with a message in err */
int fz_world_load(fz_world *w, char *err, size_t errlen);

#endif
