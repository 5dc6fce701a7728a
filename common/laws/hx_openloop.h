/* hx_openloop: scripted actuator inputs over time, for validation and system identification.
 *
 * A script has channels of one kind:
 *   rotor   - n rotor speeds (rad/s), one per rotor;
 *   virtual - the paper's virtual inputs (u_T, u_p, u_r, u_y) (rad/s), mixed by hx_mix;
 *   wrench  - collective thrust (N) and moment about O (N m, B), allocated by hx_alloc.
 * Each channel's value is base[ch] plus either its own hx_traj (steps, sine,
 * waypoints, random: a doublet, a chirp-like sweep, a multisine) or one column
 * of a table of rows (t, v_1 .. v_n), held or linearly interpolated between
 * rows and held outside them. base[] is where a script starts from (the hover
 * trim, say), so a script can be written as deviations. Rotor speeds come out
 * clamped to the limits, with the count of clamped rotors.
 */
#ifndef HX_OPENLOOP_H
#define HX_OPENLOOP_H

#include <stddef.h>

#include "hx_alloc.h"
#include "hx_rotor.h"
#include "hx_traj.h"

#define HX_OL_MAX_CH HX_MAX_ROTORS
#define HX_OL_MAX_ROWS 512

typedef enum { HX_OL_ROTOR = 0, HX_OL_VIRTUAL, HX_OL_WRENCH } hx_ol_kind;
typedef enum { HX_OL_TRAJ = 0, HX_OL_TABLE } hx_ol_source;
typedef enum { HX_OL_HOLD = 0, HX_OL_LINEAR } hx_ol_interp;

typedef struct {
  hx_rotor_cfg rotor;              /* rotors the script drives (mixing, allocation, limits) */
  hx_ol_kind kind;                 /* what the channels are */
  int n_ch;                        /* channels: rotor.n for rotor, 4 otherwise */
  double base[HX_OL_MAX_CH];       /* channel units, added to every value */
  hx_ol_source source;             /* trajectories or a table */
  hx_traj traj[HX_OL_MAX_CH];      /* per channel (source = traj), channel units */
  hx_ol_interp interp;             /* table: between rows, hold the earlier or interpolate */
  int n_rows;                      /* table rows, 0..HX_OL_MAX_ROWS */
  double t[HX_OL_MAX_ROWS];        /* s, row times, strictly increasing */
  double v[HX_OL_MAX_ROWS][HX_OL_MAX_CH]; /* channel units, row values */
} hx_openloop_cfg;

/* What a script gives at one time. */
typedef struct {
  int n;                           /* rotors */
  double values[HX_OL_MAX_CH];     /* channel values (base included), channel units */
  double omega[HX_MAX_ROTORS];     /* rad/s, rotor speed commands, clamped, finite */
  double u[4];                     /* rad/s, equivalent virtual inputs of the mixer */
  int clamped;                     /* rotors clamped to their limits */
  int sat_pos[HX_NAX];             /* wrench kind: axes the allocation fell short of, + side */
  int sat_neg[HX_NAX];             /* wrench kind: the same, - side */
} hx_openloop_out;

/* name of a kind ("rotor", "virtual", "wrench") */
const char *hx_openloop_kind_name(hx_ol_kind kind);

/* an empty script of that kind for those rotors: every channel a constant 0, base 0 */
void hx_openloop_init(hx_openloop_cfg *cfg, const hx_rotor_cfg *rotor, hx_ol_kind kind);

/* fill the table from text: one row a line, "t v_1 ... v_n" separated by spaces or commas,
 * '#' to the end of a line a comment; returns 0, or -1 with "name:line: message" in err */
int hx_openloop_parse_table(hx_openloop_cfg *cfg, const char *text, size_t len, const char *name,
                            char *err, size_t errlen);

/* channel values at time t (s), base included */
void hx_openloop_values(const hx_openloop_cfg *cfg, double t, double *values);

/* rotor commands at time t (s); returns the number of rotors clamped */
int hx_openloop_eval(const hx_openloop_cfg *cfg, double t, hx_openloop_out *out);

#endif
