/* hx_dyn: equations of motion of the hexacopter carrying a prescribed-motion arm.
 *
 * docs/model.md §4. Translation of the composite CG in the world frame W
 * (NED), rotation about the composite CG in the body frame B (FRD):
 *   M v_c' = R F_B + M g e_z,
 *   F_B    = sum(0, 0, -T_i) - k_t R^T (v_c - v_wind(t)) + F_ext,
 *   J_c w' = M_c - J_c' w - h_rel' - w x (J_c w + h_rel),
 *   M_c    = sum (r_i - c) x (0, 0, -T_i) + sum s_i Q_i e_z - k_r w + M_ext.
 * Coupling modes: full (above); quasi-static (J_c', h_rel, h_rel' dropped);
 * none (the arm frozen at the first mass properties the plant is given).
 * Arm holds: exact (the mass properties and their rates evaluated at every time
 * the integrator asks for, from the joints interpolated over the step: the
 * coupling is then as accurate as the integrator); zoh (held at their value at
 * the step's start: first order in dt); foh (extrapolated linearly by the rates
 * at the start, the rates held: also first order).
 *
 * State vector x (HX_NX_BASE + n rotors when tau_m > 0):
 *   x[0..2]  p_c, m, composite-CG position in W
 *   x[3..5]  v_c, m/s, composite-CG velocity in W
 *   x[6..9]  q, unit quaternion body to world (w, x, y, z)
 *   x[10..12] w, rad/s, body rates in B
 *   x[13..]  rotor speeds, rad/s (only when the motor lag is on)
 */
#ifndef HX_DYN_H
#define HX_DYN_H

#include "hx_arm.h"
#include "hx_rotor.h"
#include "hx_wind.h"

#define HX_NX_BASE 13
#define HX_NX_MAX (HX_NX_BASE + HX_MAX_ROTORS)

typedef enum { HX_COUPLING_FULL = 0, HX_COUPLING_QUASI_STATIC, HX_COUPLING_NONE } hx_coupling;
typedef enum { HX_HOLD_EXACT = 0, HX_HOLD_ZOH, HX_HOLD_FOH } hx_hold;

typedef struct {
  hx_rotor_cfg rotor;     /* rotors, aerodynamic coefficients and the mixer geometry */
  double gravity;         /* m/s^2, g, along +z of W */
  double k_t;             /* N s/m, linear translational drag */
  double k_r;             /* N m s/rad, linear rotational drag */
  hx_wind_cfg wind;       /* the wind in W: steady, gusts, turbulence (hx_wind), a function of t */
  hx_coupling coupling;   /* how the arm's motion enters the equations */
  hx_hold arm_hold;       /* mass properties over a step: exact (from the joints' motion), held constant (zoh)
                           * or extrapolated by their rates (foh) */
} hx_plant_cfg;

/* Inputs over one macro step [t0, t0 + dt]. */
typedef struct {
  double t0;                          /* s, start of the hold */
  double dt;                          /* s, length of the step (the motion's interpolation) */
  double omega_cmd[HX_MAX_ROTORS];    /* rad/s, rotor speed commands, already clamped */
  hx_massprops mp;                    /* composite mass properties at t0, after the coupling mode */
  const hx_arm_cfg *arm;              /* the arm whose joints move by `motion`; NULL: mp is held */
  hx_arm_motion motion;               /* the joints over the step (used with arm_hold exact) */
  double f_ext[3];                    /* N, external force in B */
  double m_ext[3];                    /* N m, external moment about the composite CG in B */
} hx_plant_input;

/* Quantities derived from a state, for output and logging. */
typedef struct {
  double euler[3];       /* rad, ZYX Euler angles (roll, pitch, yaw) */
  double p_o[3];         /* m, airframe origin O in W */
  double v_o[3];         /* m/s, velocity of O in W */
  double altitude;       /* m, h = -z of O */
  double omega[HX_MAX_ROTORS]; /* rad/s, actual rotor speeds */
  double thrust;         /* N, total rotor thrust */
  double a_c[3];         /* m/s^2, acceleration of the composite CG in W */
  double wd[3];          /* rad/s^2, angular acceleration in B */
  double spec_force_o[3];/* m/s^2, specific force at O in B (acceleration of O minus gravity) */
} hx_dyn_out;

/* length of the state vector for this configuration */
int hx_dyn_nx(const hx_plant_cfg *cfg);

/* mass properties the equations use at time t: coupling mode applied; exact (from in->motion),
 * held or extrapolated from in->mp */
void hx_dyn_massprops_at(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, hx_massprops *mp);

#define HX_DYN_CACHE_SLOTS 6

/* the last mass properties evaluated from a motion, kept for the next evaluations at the same
 * joints (the least recently used one makes room) */
typedef struct {
  const hx_arm_cfg *arm;              /* the arm the slots were evaluated for */
  unsigned long long clock;           /* uses so far: a slot's `used` says which is the oldest */
  unsigned long long evals;           /* evaluations of the arm (the uses no slot held) */
  struct {
    unsigned long long used;          /* clock at its last use; 0: empty */
    double key[3 * HX_MAX_JOINTS];    /* rad, rad/s, rad/s^2: the joints mp was evaluated at */
    hx_massprops mp;                  /* the mass properties there, coupling mode applied */
  } slot[HX_DYN_CACHE_SLOTS];
} hx_dyn_cache;

/* hx_dyn_massprops_at through a cache: an exact hold re-evaluates the arm only where the
 * joints differ from those of the slots (stages at the same time, a step's end and the next's
 * start, times evaluated ahead); returns the mass properties, valid until the next call (read
 * them or copy them first: without an arm's motion to evaluate, the next call overwrites them) */
const hx_massprops *hx_dyn_massprops_cached(const hx_plant_cfg *cfg, const hx_plant_input *in,
                                            double t, hx_dyn_cache *cache);

/* state derivative xdot at time t (s; the wind's time) with mass properties mp (from
 * hx_dyn_massprops_at at t); returns 0, or -1 if the result is not finite */
int hx_dyn_deriv_mp(const hx_plant_cfg *cfg, const hx_plant_input *in, const hx_massprops *mp,
                    double t, const double *x, double *xdot);

/* apply the coupling mode to a fresh sample: quasi-static zeroes J_c', h_rel, h_rel';
 * none replaces it by `frozen` with zero rates */
void hx_dyn_couple(const hx_plant_cfg *cfg, const hx_massprops *sample, const hx_massprops *frozen,
                   hx_massprops *out);

/* state derivative xdot at time t; returns 0, or -1 if the result is not finite */
int hx_dyn_deriv(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, const double *x,
                 double *xdot);

/* derived outputs of state x at time t */
void hx_dyn_output(const hx_plant_cfg *cfg, const hx_plant_input *in, double t, const double *x,
                   hx_dyn_out *out);

/* the same with the mass properties at t already at hand (mp: as hx_dyn_massprops_at gives them) */
void hx_dyn_output_mp(const hx_plant_cfg *cfg, const hx_plant_input *in, const hx_massprops *mp,
                      double t, const double *x, hx_dyn_out *out);

/* the arm's rates jump (a motion that starts at speed): the internal impulse leaves the
 * composite CG's position and velocity as they are and the angular momentum about it,
 * J_c w + h_rel, too, so the body rates in x become J_c+^-1 (J_c- w + h_rel- - h_rel+) from the
 * mass properties just before (mp_before) and after (mp_after); 0, or -1 if J_c+ is singular */
int hx_dyn_arm_jump(const hx_massprops *mp_before, const hx_massprops *mp_after, double *x);

/* initial state: O at p_o (W, m), at rest, attitude from Euler angles (rad), rotors at omega0 (rad/s, n) */
void hx_dyn_init_state(const hx_plant_cfg *cfg, const hx_massprops *mp, const double p_o[3],
                       const double euler[3], const double *omega0, double *x);

/* hover trim: virtual inputs u (rad/s) and rotor speeds omega (rad/s, n) that hold the vehicle
 * still and level with mass properties mp; returns 0, or -1 if no trim lies within the rotor limits */
int hx_dyn_trim(const hx_plant_cfg *cfg, const hx_massprops *mp, double u[4], double *omega);

#endif
