/* hx_compare: figures that compare controllers on one scenario, from a run's files.
 *
 * Over a time window [t0, t1] (the arm's motion, hx_compare_motion_window):
 *   position RMSE   sqrt(mean |p_O - p_ref|^2) over the logged states in the window, 3-D, with
 *                   p_ref = (north, east, -altitude) of the scenario's references at the row's t;
 *                   and the same of the altitude alone;
 *   attitude error  the largest rotation angle 2 acos |<q, q_ref>| between the attitude and the
 *                   reference attitude (the scenario's roll, pitch and yaw references), rad,
 *                   and its RMS over the states;
 *   largest errors  the largest |p_O - p_ref| and the largest altitude error, m;
 *   tilt            the largest angle between z_B and the vertical, acos(1 - 2 (q_x^2 + q_y^2)), rad;
 *   control effort  the integral over the window of sum_i (omega_i / omega_max)^2 of the rotor
 *                   commands, each held until the next one (s; hover of n rotors at speed w
 *                   for T s gives n (w / omega_max)^2 T);
 *   saturation time the time in the window during which any rotor command is at a limit
 *                   (within sat_tol of omega_min or omega_max), s.
 * The accumulator takes samples as they stream (no storage); hx_compare_run reads a run's
 * state.csv and command.csv. No DDS, no globals.
 */
#ifndef HX_COMPARE_H
#define HX_COMPARE_H

#include <stddef.h>
#include <stdio.h>

#include "hx_scenario.h"

typedef struct {
  double t0, t1;             /* s, the window the figures are taken over, t0 < t1 */
  int n_rotors;              /* rotors, 1..HX_MAX_ROTORS */
  double omega_min;          /* rad/s, lower rotor-speed limit */
  double omega_max;          /* rad/s, upper rotor-speed limit, > 0 */
  double sat_tol;            /* rad/s, a command this close to a limit is at it */
} hx_compare_cfg;

typedef struct {
  double sum_pos2;           /* m^2, sum of |p - p_ref|^2 over the states in the window */
  double sum_alt2;           /* m^2, sum of the altitude errors squared */
  long n_state;              /* states in the window */
  double att_max;            /* rad, largest attitude error so far */
  double sum_att2;           /* rad^2, sum of the attitude errors squared */
  double pos_max;            /* m, largest |p - p_ref| so far */
  double alt_max;            /* m, largest |altitude error| so far */
  double tilt_max;           /* rad, largest tilt so far */
  double effort;             /* s, effort integral up to t_cmd */
  double sat_time;           /* s, saturation time up to t_cmd */
  int have_cmd;              /* 1 once a command arrived */
  double t_cmd;              /* s, time of the held command */
  double cmd_effort;         /* 1, sum_i (omega_i / omega_max)^2 of the held command */
  int cmd_sat;               /* 1 if the held command has a rotor at a limit */
} hx_compare_acc;

typedef struct {
  double pos_rmse;           /* m, 3-D position RMSE of O over the window */
  double alt_rmse;           /* m, altitude RMSE over the window */
  double att_max;            /* rad, largest attitude error over the window */
  double att_rmse;           /* rad, RMS attitude error over the window */
  double pos_max;            /* m, largest |p_O - p_ref| over the window */
  double alt_max;            /* m, largest |altitude error| over the window */
  double tilt_max;           /* rad, largest tilt of z_B from the vertical over the window */
  double effort;             /* s, control effort integral over the window */
  double sat_time;           /* s, time with a rotor command at a limit, within the window */
  long n_state;              /* states the RMSEs are over */
} hx_compare_metrics;

/* zero the accumulator */
void hx_compare_begin(const hx_compare_cfg *cfg, hx_compare_acc *acc);

/* one state at t: position of O and its reference (m, W), attitude and its reference (unit
 * quaternions body to world); ignored outside the window */
void hx_compare_state(const hx_compare_cfg *cfg, hx_compare_acc *acc, double t, const double pos[3],
                      const double pos_ref[3], const double q[4], const double q_ref[4]);

/* a rotor command (n_rotors speeds, rad/s) starting at t and held until the next one; times
 * must not decrease */
void hx_compare_cmd(const hx_compare_cfg *cfg, hx_compare_acc *acc, double t, const double *omega);

/* the figures: the last command held to t1 */
void hx_compare_finish(const hx_compare_cfg *cfg, const hx_compare_acc *acc, hx_compare_metrics *m);

/* the arm's motion window of a scenario: from the first to the last base step at which any
 * joint's prescribed rate is not zero; returns 0, or -1 if the arm never moves */
int hx_compare_motion_window(const hx_scenario *sc, double *t0, double *t1);

/* the reference at t of a scenario: position of O (m, W: north, east, -altitude) and attitude
 * (quaternion body to world from the roll, pitch and yaw references) */
void hx_compare_reference(const hx_scenario *sc, double t, double pos_ref[3], double q_ref[4]);

/* the figures of the run whose output folder is dir (state.csv, command.csv), with the
 * references of sc; series (NULL: none) gets a CSV of the errors of every state row,
 * "t[s],pos_err[m],att_err[deg]". Returns 0, or -1 with "FILE:LINE: message" (a missing file
 * or column, a row without a number) in err */
int hx_compare_run(const hx_scenario *sc, const hx_compare_cfg *cfg, const char *dir, FILE *series,
                   hx_compare_metrics *m, char *err, size_t errlen);

#endif
