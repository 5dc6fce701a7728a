/* hx_indi: incremental nonlinear dynamic inversion (INDI) of the hexacopter with the arm.
 *
 * Smeur, Chu and de Croon, "Adaptive incremental nonlinear dynamic inversion for attitude
 * control of micro air vehicles", JGCD 39(3), 2016, for the inner loop; Tal and Karaman,
 * "Accurate tracking of aggressive quadrotor trajectories using incremental nonlinear dynamic
 * inversion and differential flatness", IEEE TCST 29(3), 2021, for the position loop.
 * Frames as docs/model.md (W NED, B FRD at O); the controlled point is O.
 *
 *   prediction:    the measured state advanced by `lead` (the actuators' delay) along its own
 *                  measured rates and accelerations; the reference advanced alike (Taylor)
 *   position:      a_O = K_p e_p + K_d e_v + I + a_ref;  a_c = a_O + a_rel (CG relative to O)
 *   force (INDI):  f = M (a_c - g e_z) - d_f,  d_f = M a_c,meas - M g e_z - R (0, 0, -T_meas):
 *                  the measured non-thrust force (drag, wind) fed back, not modelled
 *   attitude:      R_d from f and the heading; w_d, w_d' from the reference's jerk and snap
 *                  (differential flatness, hx_law_flat_rates);
 *                  alpha = K_a e_R + K_w (w_d - w) + w_d'
 *   torque (INDI): tau = tau_meas + J (alpha - w'_meas), tau_meas the moment about c of the
 *                  measured rotor speeds: whatever the arm, the wind or the model leave out
 *                  is in the measured angular acceleration and is cancelled, unmodelled
 *   increments:    dw = G^+ (nu - nu_meas), G = d(T, tau)/d omega at the measured speeds,
 *                  omega = omega_meas + dw; the allocation (hx_alloc) of nu when an increment
 *                  would leave the rotor limits
 * The arm's mass properties (use_massprops): M, J = J_c, the moment point c and a_rel, each
 * advanced by `lead` along its rates. Switches for the tests: use_ff (the reference's
 * derivatives and a_rel fed forward), use_accel_fb (0: NDI, tau = J alpha + w x J w),
 * use_force_fb (0: f = M (a_c - g e_z)). Gains from bandwidths: K_p = w_p^2, K_d = 2 z w_p,
 * I' = w_p^3 / 4 e_p (bounded), K_a = w_a^2, K_w = 2 z w_a (hx_law_base_defaults).
 */
#ifndef HX_INDI_H
#define HX_INDI_H

#include "hx_arm.h"
#include "hx_lawkit.h"
#include "hx_rotor.h"

typedef struct {
  hx_law_base base;          /* vehicle, use_massprops, use_ff, timing, bandwidths and gains */
  int use_accel_fb;          /* 1: angular-acceleration feedback (INDI); 0: NDI */
  int use_force_fb;          /* 1: measured non-thrust force fed back (incremental position loop) */
  int moment_about_cg;       /* 1: moments about the arm's composite CG c; 0 (default): about O,
                              * the CG offset's moment measured through the angular acceleration */
} hx_indi_cfg;

typedef struct {
  int started;                      /* 0 until the first valid update */
  double pos_int[3];                /* m/s^2, position integral terms (W) */
  double omega_last[HX_MAX_ROTORS]; /* rad/s, last command, held on unusable inputs */
} hx_indi_state;

enum {
  HX_INDI_HELD = 1,          /* unusable inputs: last command held */
  HX_INDI_NO_MASSPROPS = 2,  /* use_massprops on but no usable sample: nominal used */
  HX_INDI_TILT_LIMITED = 4,  /* the thrust vector was limited */
  HX_INDI_SATURATED = 8,     /* an increment left the rotor limits: allocated instead */
  HX_INDI_ALLOC_FAILED = 16  /* no allocation for this point: last command held */
};

typedef struct {
  int n;                          /* rotors */
  double omega[HX_MAX_ROTORS];    /* rad/s, rotor speed commands, within the limits */
  double u[4];                    /* rad/s, least-squares virtual inputs of the paper's mixer */
  int status;                     /* HX_INDI_* bits */
  int clamped;                    /* rotors clamped by the allocation's last resort */
  double force_sp[3];             /* N, wanted thrust force in W */
  double dist_force[3];           /* N, measured non-thrust force d_f in W */
  double q_sp[4];                 /* attitude setpoint, body to world */
  double att_err[3];              /* rad, attitude error in B */
  double alpha_sp[3];             /* rad/s^2, wanted angular acceleration in B */
  double torque_sp[3];            /* N m, wanted moment about c in B */
  double wrench_sp[4];            /* wanted (T N, moment N m about c) */
} hx_indi_out;

/* fill cfg for a vehicle: rotors, gravity (m/s^2), mass properties mp0 at the arm's start pose,
 * the controller period (s) (hx_law_base_defaults), every feedback on, moments about O.
 * Returns 0, or -1 if it cannot hover */
int hx_indi_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                     double period, hx_indi_cfg *cfg);

/* zero the state; the held command is the nominal hover speed */
void hx_indi_reset(const hx_indi_cfg *cfg, hx_indi_state *st);

/* one update with period dt (s): command from measurement, reference and (use_massprops) the
 * arm's mass properties mp (NULL: none). Returns out->status */
int hx_indi_update(const hx_indi_cfg *cfg, hx_indi_state *st, const hx_law_meas *meas,
                   const hx_law_ref *ref, const hx_massprops *mp, double dt, hx_indi_out *out);

#endif
