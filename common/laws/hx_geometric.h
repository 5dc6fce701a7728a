/* hx_geometric: geometric tracking control on SE(3) of the hexacopter with the arm.
 *
 * Lee, Leok and McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", IEEE CDC
 * 2010; with an integral term on the position error as in Goodarzi, Lee and Lee, "Geometric
 * control of a quadrotor UAV transporting a payload connected via flexible cable", 2015.
 * Frames as docs/model.md: W NED (e3 down, as Lee's), B FRD at O, thrust along -b3.
 *
 *   prediction: the measured state advanced by `lead` (the actuators' delay) along its
 *               measured rates and accelerations; the reference alike (Taylor)
 *   force:      A = -k_x e_x - k_v e_v - k_i int e_x + M (a_d + a_rel) - M g e3,
 *               e_x = p - p_d, e_v = v - v_d; b3_d = -A / |A|, f = -A . R e3
 *   attitude:   R_d = [b1_d, b3_d x b1_d, b3_d], b1_d from the heading; Omega_d, Omega_d'
 *               from the reference's jerk and snap (differential flatness)
 *   errors:     e_R = (R_d^T R - R^T R_d)^v / 2,  e_W = W - R^T R_d W_d
 *   moment:     M_c = J (-k_R e_R - k_W e_W) + W x J W - J (W^ R^T R_d W_d - R^T R_d W_d')
 *                     + J' W + h' + W x h   (the arm's coupling torque, fed forward)
 *   allocation: (f, M_c) about the composite CG c (hx_alloc)
 * The arm's mass properties (use_massprops): M, J = J_c, c, a_rel = R (c'' + 2 W x c' +
 * W x (W x c)) and the coupling torque, each advanced by `lead` along its rates. use_ff: the
 * reference's derivatives, a_rel and the coupling torque fed forward. Gains per unit mass and
 * inertia from bandwidths: k_x = w_p^2, k_v = 2 z w_p, k_i = w_p^3 / 4, k_R = w_a^2,
 * k_W = 2 z w_a (hx_law_base_defaults).
 */
#ifndef HX_GEOMETRIC_H
#define HX_GEOMETRIC_H

#include "hx_arm.h"
#include "hx_lawkit.h"
#include "hx_rotor.h"

typedef struct {
  hx_law_base base;          /* vehicle, use_massprops, use_ff, timing, bandwidths and gains:
                              * k_x = kp_pos, k_v = kd_pos, k_i = ki_pos, k_R = kp_att, k_W = kd_att */
} hx_geometric_cfg;

typedef struct {
  int started;                      /* 0 until the first valid update */
  double pos_int[3];                /* m/s^2, k_i int e_x (W), bounded */
  double omega_last[HX_MAX_ROTORS]; /* rad/s, last command, held on unusable inputs */
} hx_geometric_state;

enum {
  HX_GEO_HELD = 1,           /* unusable inputs: last command held */
  HX_GEO_NO_MASSPROPS = 2,   /* use_massprops on but no usable sample: nominal used */
  HX_GEO_TILT_LIMITED = 4,   /* -A was limited */
  HX_GEO_SATURATED = 8,      /* the allocation gave something up */
  HX_GEO_ALLOC_FAILED = 16   /* no allocation for this point: last command held */
};

typedef struct {
  int n;                          /* rotors */
  double omega[HX_MAX_ROTORS];    /* rad/s, rotor speed commands, within the limits */
  double u[4];                    /* rad/s, least-squares virtual inputs of the paper's mixer */
  int status;                     /* HX_GEO_* bits */
  int clamped;                    /* rotors clamped by the allocation's last resort */
  double force_sp[3];             /* N, -A: the wanted thrust force in W */
  double R_d[9];                  /* the attitude setpoint, body to world */
  double e_R[3];                  /* rad, attitude error (Lee's) */
  double e_W[3];                  /* rad/s, rate error */
  double wrench_sp[4];            /* wanted (f N, moment N m about c) */
} hx_geometric_out;

/* fill cfg for a vehicle: rotors, gravity (m/s^2), mass properties mp0 at the arm's start pose,
 * the controller period (s) (hx_law_base_defaults). 0, or -1 if it cannot hover */
int hx_geometric_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                          double period, hx_geometric_cfg *cfg);

/* zero the state; the held command is the nominal hover speed */
void hx_geometric_reset(const hx_geometric_cfg *cfg, hx_geometric_state *st);

/* one update with period dt (s). Returns out->status */
int hx_geometric_update(const hx_geometric_cfg *cfg, hx_geometric_state *st,
                        const hx_law_meas *meas, const hx_law_ref *ref,
                        const hx_massprops *mp, double dt, hx_geometric_out *out);

#endif
