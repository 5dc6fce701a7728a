/* hx_scenario: a whole run described as data, loaded from YAML and validated.
 *
 * A scenario file may name a `base:` file (a path relative to itself); the
 * file's own keys are laid over the base's: mappings merge key by key,
 * scalars and sequences replace. `KEY=VALUE` settings (dotted keys, as
 * `hexsim run --set run.duration=5`) are laid over everything. Units are
 * stated in docs/scenario.md and in every shipped file; angles are degrees in
 * files and radians here.
 *
 * Every error names the file, the line and the key:
 *   scenarios/x.yaml:12: airframe.mass: must be > 0 (got -1)
 */
#ifndef HX_SCENARIO_H
#define HX_SCENARIO_H

#include <stddef.h>
#include "hx_arm.h"
#include "hx_cascade_keys.h"
#include "hx_dyn.h"
#include "hx_integ.h"
#include "hx_openloop.h"
#include "hx_pid.h"
#include "hx_traj.h"

#define HX_PATH_MAX 512
#define HX_TEXT_MAX 256

/* the stability envelope: the limits a run must stay within to pass (a limit absent: +inf) */
typedef struct {
  int set;                          /* 1 if the scenario has an `envelope:` section */
  double max_tilt;                  /* rad, largest tilt of z_B from the vertical, > 0 */
  double max_pos_err;               /* m, largest distance of O from its reference, > 0 */
  double max_sat;                   /* s, longest total time with a rotor command at a limit, >= 0 */
} hx_envelope;

typedef struct {
  char path[HX_PATH_MAX];           /* file it was loaded from ("<string>" for text) */
  char name[HX_NAME_MAX * 2];       /* short name */
  char description[HX_TEXT_MAX];    /* one line saying what it is for */

  hx_arm_cfg arm;                   /* airframe mass properties and the arm */
  hx_plant_cfg plant;               /* rotors, environment, coupling */
  hx_integ_cfg integ;               /* plant integrator */

  double dt;                        /* s, base step of the co-simulation, > 0 */
  double duration;                  /* s, simulated time, > 0 */
  long steps;                       /* number of base steps, round(duration / dt) */
  int log_every;                    /* logger decimation, base steps per logged row, >= 1 */
  double arm_speed;                 /* 1, factor on the speed of the arm's motion (1: as written), > 0 */

  hx_traj joint[HX_MAX_JOINTS];     /* rad, prescribed motion of each joint (arm.n_joints of them) */

  char controller[HX_NAME_MAX];     /* controller process to run ("pid", ...) */
  int ctrl_period;                  /* base steps per controller update, >= 1 */
  hx_paperctl_cfg pid;              /* the paper's four PIDs */
  hx_traj ref[HX_NLOOPS];           /* references: altitude m, roll / pitch / yaw rad */
  hx_traj ref_ne[2];                /* m, references of O's north and east position (W, NED);
                                     * absent: constant at initial.position (position loops only) */
  double metric_band[HX_NLOOPS];    /* absolute settling half-band: m, rad */

  double init_pos[3];               /* m, airframe origin O in W (NED; altitude = -z) */
  double init_euler[3];             /* rad, initial roll, pitch, yaw */
  int init_trim;                    /* 1: start at the hover trim (rotors and controller) */
  unsigned seed;                    /* seed of every random draw in the run */

  int n_cascade;                    /* keys in the `cascade:` section (0: none) */
  hx_cascade_setting cascade[HX_CASC_MAX_SETTINGS]; /* the cascade controller's settings, in file order */

  hx_ol_kind openloop_kind;         /* the open-loop controller's channels (`openloop.kind`) */
  char openloop_table[HX_PATH_MAX]; /* its table of deviations from the hover trim: a path
                                     * relative to the working directory ("" none) */
  hx_envelope envelope;             /* the pass criterion of a sweep's points */
} hx_scenario;

/* base steps each controller command holds for: the scenario's controller period, at least 1 */
int hx_scenario_hold(const hx_scenario *sc);

/* load, merge and validate a scenario file with KEY=VALUE settings laid over it; returns 0,
 * or -1 with "file:line: key: message" in err */
int hx_scenario_load(const char *path, const char *const *sets, int nsets, hx_scenario *sc,
                     char *err, size_t errlen);

/* the same from YAML text in memory; `name` stands for the file in messages; a `base:` key is an error */
int hx_scenario_load_string(const char *text, size_t len, const char *name, hx_scenario *sc,
                            char *err, size_t errlen);

/* the `cascade:` section of a YAML text (`name` stands for the file in messages), read and checked
 * as a scenario's; set gets its keys in file order (at most HX_CASC_MAX_SETTINGS), *n how many (0:
 * no section); returns 0, or -1 with "name:line: cascade.key: message" in err */
int hx_scenario_load_cascade(const char *text, size_t len, const char *name, hx_cascade_setting *set,
                             int *n, char *err, size_t errlen);

/* one self-contained YAML text of a file with its bases and settings merged (malloc'd, caller frees);
 * loading it with hx_scenario_load_string gives the same scenario; NULL with a message in err */
char *hx_scenario_flatten(const char *path, const char *const *sets, int nsets, char *err,
                          size_t errlen);

#endif
