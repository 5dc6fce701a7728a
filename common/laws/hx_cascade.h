/* hx_cascade: a cascade controller, position -> attitude -> rate -> allocation.
 *
 * Frames as docs/model.md §1: W is NED (gravity +g along z), B is FRD with origin O
 * at the airframe's own CG; the controlled point is O (what the plant
 * publishes as pos_o / vel_o and what a user means by "hover at 10 m").
 *
 *   position (PID, per W axis):   a = K_p e_p + K_d (v_ref - v) + I_p + a_ref
 *   thrust vector:                F = m (a + a_rel - g e_z),  tilt of F limited to tilt_max
 *   attitude setpoint:            z_B,d = -F / |F|, heading from yaw_ref; T = -F . z_B
 *   attitude (P, quaternion):     w_sp = K_att e_q + att_ff w_d,  e_q = 2 sgn(q_e,w) vec(q_e),
 *                                 q_e = q^-1 q_d, w_d the setpoint's own rate (differenced)
 *   rate (PID, D on measurement): alpha = K_r (w_sp - w) + I_r - K_rd w'_f,  w'_f filtered (tau_d)
 *   torque:                       tau = J alpha + w x (J w) + tau_arm
 *   allocation (hx_alloc):        rotor thrusts for (T, tau) about p, w_i = sqrt(T_i / k_T)
 *
 * Anti-windup as PX4's rate controller: each integrator steps after the
 * allocation of the same update, and not at all in a direction the
 * allocation reports saturated (the rate loop per torque axis, the
 * vertical position loop on the collective, the horizontal position loop
 * while the tilt is limited); then it is clamped and kept only if finite.
 *
 * use_massprops = 0: m, J are the nominal values of the config, p = O,
 * a_rel = 0, tau_arm = 0: the arm is a disturbance the integrators absorb.
 * use_massprops = 1 (the paper's "anti-disturbance" future work): the arm's
 * published hx_massprops, advanced by ff_lead seconds along their own rates
 * (the actuators' delay: the command acts that much later), give
 *   (a) m = M, the composite mass;
 *   (b) p = c, the composite CG (alloc_about_cg = 1), so the rotor lever arms
 *       are those of the plant's rotation about c (docs/model.md §4);
 *       alloc_about_cg = 0 keeps p = O and adds the CG offset's gravity
 *       moment instead: tau_O = tau_c + c x (0, 0, -T);
 *   (c) J = J_c, so the rate loop's gains act on angular acceleration;
 *   (d) tau_arm = J_c' w + h_rel' + w x h_rel, the arm's coupling torque of
 *       the plant's equations, cancelled rather than fought;
 *   and a_rel = R (c'' + 2 w x c' + w x (w x c)), the acceleration of the
 *   composite CG relative to O, so that O, not the CG, holds its reference.
 *
 * att_ff is off by default: the differenced setpoint rate feeds the position
 * loop's output back through a derivative, which at 20 Hz roughens the
 * nominal controller badly (measured in docs/controllers.md); at a fast
 * period it helps both ways. With att_ff > 0, leave ref->yaw_rate at 0: the
 * setpoint's rate already carries the heading's.
 *
 * Config apart from state: every function takes (const hx_cascade_cfg *,
 * hx_cascade_state *). hx_cascade_defaults derives the gains from the
 * vehicle (formula in hx_cascade_cfg.c and docs/controllers.md).
 */
#ifndef HX_CASCADE_H
#define HX_CASCADE_H

#include <stddef.h>

#include "hx_alloc.h"
#include "hx_arm.h"
#include "hx_rotor.h"

typedef struct {
  /* vehicle the controller believes in */
  hx_rotor_cfg rotor;        /* rotor geometry, coefficients and speed limits */
  double gravity;            /* m/s^2, g along +z of W */
  double mass;               /* kg, nominal total mass (used when use_massprops = 0 or no sample) */
  double inertia[9];         /* kg m^2, nominal inertia about the CG, axes of B (row-major) */

  /* the arm's mass properties */
  int use_massprops;         /* 1: use the arm's published mass properties (see above) */
  int alloc_about_cg;        /* 1: allocate about the composite CG c; 0: about O plus the gravity moment */
  double ff_lead;            /* s, how far ahead the mass properties are extrapolated by their rates */

  /* design inputs of the gains (hx_cascade_derive) */
  double period;             /* s, controller period the gains are designed for */
  double tau_act;            /* s, actuator lag the gains are designed for (motor lag) */
  double bw_rate;            /* rad/s, rate-loop crossover */
  double bw_att;             /* rad/s, attitude-loop bandwidth */
  double bw_pos;             /* rad/s, position-loop triple pole */

  /* position loop, per W axis (x, y, z) */
  double pos_kp[3];          /* 1/s^2, acceleration per position error */
  double pos_ki[3];          /* 1/s^3, acceleration rate per position error */
  double pos_kd[3];          /* 1/s, acceleration per velocity error */
  double pos_int_lim[3];     /* m/s^2, bound of the integral term */
  double tilt_max;           /* rad, largest tilt of the thrust vector from vertical */
  double thrust_min;         /* N, smallest collective asked for (keeps the attitude controllable) */

  /* attitude loop, per B axis */
  double att_kp[3];          /* 1/s, rate setpoint per attitude error */
  double rate_max[3];        /* rad/s, bound of the rate setpoint */
  double att_ff;             /* 0..1, share of the attitude setpoint's own rate (differenced between
                              * updates) added to the rate setpoint; default 0 (see below) */
  double att_ff_tau;         /* s, time constant of a first-order filter on that rate; default 0 */

  /* rate loop, per B axis */
  double rate_kp[3];         /* 1/s, angular acceleration per rate error */
  double rate_ki[3];         /* 1/s^2, its rate per rate error */
  double rate_kd[3];         /* 1, angular acceleration per filtered measured angular acceleration */
  double rate_d_tau;         /* s, time constant of the first-order derivative filter */
  double rate_int_lim[3];    /* rad/s^2, bound of the integral term */
} hx_cascade_cfg;

typedef struct {
  int started;                    /* 0 until the first valid update */
  double pos_int[3];              /* m/s^2, position-loop integral term (W) */
  double rate_int[3];             /* rad/s^2, rate-loop integral term (B) */
  double rate_prev[3];            /* rad/s, body rates at the previous valid update */
  double rate_d[3];               /* rad/s^2, filtered derivative of the measured body rates */
  double omega_last[HX_MAX_ROTORS]; /* rad/s, last command, held when the inputs are unusable */
  double q_sp_prev[4];            /* attitude setpoint of the previous valid update (body to world) */
  double w_sp_ff[3];              /* rad/s, filtered rate of the attitude setpoint (setpoint axes) */
} hx_cascade_state;

/* Vehicle measurement at one update. */
typedef struct {
  double pos[3];             /* m, airframe origin O in W */
  double vel[3];             /* m/s, velocity of O in W */
  double q[4];               /* unit quaternion body to world (w, x, y, z) */
  double rate[3];            /* rad/s, body rates in B */
} hx_cascade_meas;

/* Reference at one update. */
typedef struct {
  double pos[3];             /* m, wanted position of O in W */
  double vel[3];             /* m/s, velocity feed-forward in W (0 if none) */
  double acc[3];             /* m/s^2, acceleration feed-forward in W (0 if none) */
  double yaw;                /* rad, wanted heading */
  double yaw_rate;           /* rad/s, heading-rate feed-forward (0 if none) */
} hx_cascade_ref;

/* Status bits of an update. */
enum {
  HX_CASC_HELD = 1,          /* measurement or reference unusable: last command held, state untouched */
  HX_CASC_NO_MASSPROPS = 2,  /* use_massprops is on but the sample was missing or unusable: nominal used */
  HX_CASC_TILT_LIMITED = 4,  /* the thrust vector was tilt-limited */
  HX_CASC_SATURATED = 8,     /* the allocation gave something up (see sat_pos / sat_neg) */
  HX_CASC_ALLOC_FAILED = 16  /* no allocation for this geometry/point: last command held */
};

/* Outputs of one update: the command and what led to it. */
typedef struct {
  int n;                          /* rotors */
  double omega[HX_MAX_ROTORS];    /* rad/s, rotor speed commands, within the limits, always finite */
  double thrust[HX_MAX_ROTORS];   /* N, allocated rotor thrusts */
  double u[4];                    /* rad/s, least-squares virtual inputs (u_T, u_p, u_r, u_y) of the
                                   * paper's mixer for omega (exact only when the CG is at O) */
  int status;                     /* HX_CASC_* bits */
  double acc_sp[3];               /* m/s^2, wanted acceleration of O in W (after the tilt limit) */
  double force_sp[3];             /* N, wanted thrust force in W */
  double q_sp[4];                 /* attitude setpoint, body to world */
  double att_err[3];              /* rad, attitude error e_q in B */
  double w_sp_ff[3];              /* rad/s, filtered rate of the attitude setpoint (before att_ff) */
  double rate_sp[3];              /* rad/s, rate setpoint in B */
  double alpha_sp[3];             /* rad/s^2, wanted angular acceleration in B */
  double torque_ff[3];            /* N m, arm coupling torque fed forward (B) */
  double point[3];                /* m, point of B the moments are allocated about */
  double wrench_sp[4];            /* wanted (T N, moment N m about point) */
  double wrench[4];               /* (T, moment) the allocated thrusts produce */
  int sat_pos[4];                 /* allocation short in + direction: thrust, M_x, M_y, M_z */
  int sat_neg[4];                 /* allocation short in - direction */
  int clamped;                    /* rotors clamped by the allocation's last resort */
} hx_cascade_out;

/* fill cfg for a vehicle: its rotors, gravity (m/s^2), mass properties mp0 at the arm's start
 * pose, the controller period (s); then the gains by hx_cascade_derive. Returns 0, or -1 if it
 * cannot hover */
int hx_cascade_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                        double period, hx_cascade_cfg *cfg);

/* gains from the design inputs (period, tau_act, bandwidths) and the nominal vehicle */
void hx_cascade_derive(hx_cascade_cfg *cfg);

/* set one key of a `cascade:` section to nv numbers (bools as 0/1, angles in degrees as in files);
 * design keys re-derive the gains. Returns 0, or -1 with a message in err */
int hx_cascade_set(hx_cascade_cfg *cfg, const char *key, const double *v, int nv, char *err,
                   size_t errlen);

/* zero the state; the held command is the nominal hover speed */
void hx_cascade_reset(const hx_cascade_cfg *cfg, hx_cascade_state *st);

/* one update with period dt (s): command from measurement, reference and (if use_massprops)
 * the arm's mass properties mp (NULL: none). Returns out->status */
int hx_cascade_update(const hx_cascade_cfg *cfg, hx_cascade_state *st, const hx_cascade_meas *meas,
                      const hx_cascade_ref *ref, const hx_massprops *mp, double dt,
                      hx_cascade_out *out);

#endif
