/* hx_lawkit: pieces the model-based control laws share (hx_cascade, hx_indi, hx_geometric).
 *
 * Frames as docs/model.md: W is NED, B is FRD with origin O at the airframe's CG. The vehicle
 * a law believes in is either nominal (the config's mass and inertia, CG at O) or the arm's
 * composite mass properties (hx_massprops), advanced by a lead time along their own rates
 * (the actuators' delay: a command acts that much later).
 */
#ifndef HX_LAWKIT_H
#define HX_LAWKIT_H

#include "hx_arm.h"
#include "hx_rotor.h"

/* The vehicle a law believes in at one update. */
typedef struct {
  double mass;     /* kg */
  double J[9];     /* kg m^2, inertia about the CG, axes of B */
  double c[3];     /* m, CG in B (0 when nominal) */
  double cd[3];    /* m/s, its rate in B */
  double cdd[3];   /* m/s^2, its acceleration in B */
  double Jd[9];    /* kg m^2/s, rate of J */
  double h[3];     /* kg m^2/s, the arm's relative angular momentum about the CG, B */
  double hd[3];    /* kg m^2/s^2, its rate */
  int arm;         /* 1: from the arm's mass properties */
} hx_law_model;

/* A reference of O with the derivatives a flat-output law feeds forward. */
typedef struct {
  double pos[3];             /* m, wanted position of O in W */
  double vel[3];             /* m/s, its rate (0 if none) */
  double acc[3];             /* m/s^2, its acceleration (0 if none) */
  double jerk[3];            /* m/s^3, its jerk (0 if none) */
  double snap[3];            /* m/s^4, its snap (0 if none) */
  double yaw;                /* rad, wanted heading */
  double yaw_rate;           /* rad/s, heading rate (0 if none) */
} hx_law_ref;

/* What a flat-output law (hx_indi, hx_geometric) believes in, is designed for, and its gains. */
typedef struct {
  hx_rotor_cfg rotor;        /* rotor geometry, coefficients and speed limits */
  double gravity;            /* m/s^2, g along +z of W */
  double mass;               /* kg, nominal total mass */
  double inertia[9];         /* kg m^2, nominal inertia about the CG, axes of B (row-major) */
  int use_massprops;         /* 1: the arm's mass properties (the law's header says which) */
  int use_ff;                /* 1: the reference's derivatives and the arm's terms fed forward */
  double lead;               /* s, the actuators' delay the prediction covers */
  double bw_pos;             /* rad/s, position-loop natural frequency w_p */
  double bw_att;             /* rad/s, attitude-loop natural frequency w_a */
  double zeta;               /* damping ratio of both loops */
  double kp_pos;             /* 1/s^2, w_p^2: acceleration per position error */
  double kd_pos;             /* 1/s, 2 z w_p: acceleration per velocity error */
  double ki_pos;             /* 1/s^3, w_p^3 / 4: acceleration rate per position error */
  double int_lim;            /* m/s^2, bound of each position integral term */
  double kp_att;             /* 1/s^2, w_a^2: angular acceleration per attitude error */
  double kd_att;             /* 1/s, 2 z w_a: angular acceleration per rate error */
  double tilt_max;           /* rad, largest tilt of the thrust vector */
  double thrust_min;         /* N, smallest collective */
} hx_law_base;

/* A vehicle measurement at one update (the plant's VehicleState). */
typedef struct {
  double pos[3];             /* m, O in W */
  double vel[3];             /* m/s, velocity of O in W */
  double acc_c[3];           /* m/s^2, acceleration of the composite CG in W */
  double q[4];               /* unit quaternion body to world (w, x, y, z) */
  double rate[3];            /* rad/s, body rates in B */
  double ang_accel[3];       /* rad/s^2, angular acceleration in B */
  double omega[HX_MAX_ROTORS]; /* rad/s, measured rotor speeds */
} hx_law_meas;

/* The measured state advanced by a lead time (hx_law_predict). */
typedef struct {
  double pos[3];             /* m, O in W */
  double vel[3];             /* m/s, velocity of O in W */
  double q[4];               /* unit quaternion body to world */
  double R[9];               /* the same as a rotation matrix */
  double rate[3];            /* rad/s, body rates in B */
} hx_law_pred;

/* fill b for a vehicle: rotors, gravity (m/s^2), mass properties mp0 at the arm's start pose,
 * controller period (s): lead = tau_m + period / 2, w_a = 0.6 / lead (at most 30 rad/s),
 * w_p = w_a / 3, z = 0.8, both switches on, the gains by hx_law_base_derive. Returns 0, or -1
 * if the rotors cannot hover it */
int hx_law_base_defaults(const hx_rotor_cfg *rotor, double gravity, const hx_massprops *mp0,
                         double period, hx_law_base *b);

/* the gains from the bandwidths and the damping */
void hx_law_base_derive(hx_law_base *b);

/* the vehicle of one update: the arm's sample advanced by the lead (use_massprops and a usable
 * sample) or the nominal one; returns 1 if use_massprops is on and the sample unusable */
int hx_law_choose_model(const hx_law_base *b, const hx_massprops *mp, hx_law_model *m);

/* step the position integral terms i (W) by ki_pos e dt, e = ref - pos, bounded by int_lim;
 * an axis is frozen while the thrust is limited and its error would push it further */
void hx_law_integrate_position(const hx_law_base *b, double i[3], const double e[3], int limited,
                               double dt);

/* 1 if every one of n values is finite */
int hx_law_finite(const double *v, int n);

/* 1 if a mass-properties sample can be used (finite, positive mass, J_c positive definite) */
int hx_law_massprops_ok(const hx_massprops *mp);

/* the nominal vehicle: mass (kg), inertia J (kg m^2, B), CG at O, no arm terms */
void hx_law_model_nominal(double mass, const double J[9], hx_law_model *m);

/* the vehicle from the arm's sample, c, J_c and h_rel advanced by lead (s) along their rates */
void hx_law_model_from(const hx_massprops *mp, double lead, hx_law_model *m);

/* acceleration of the composite CG relative to O, in W: R (c'' + 2 w x c' + w x (w x c)) */
void hx_law_cg_accel(const hx_law_model *m, const double R[9], const double w[3], double a[3]);

/* the arm's coupling torque J' w + h' + w x h (B, N m; zero for the nominal model) */
void hx_law_arm_torque(const hx_law_model *m, const double w[3], double tau[3]);

/* attitude whose z_B is along -f (f a thrust force in W) and whose x_B is as close to the
 * heading yaw (rad) as z_B allows: rotation matrix body to world */
void hx_law_attitude_of(const double f[3], double yaw, double R[9]);

/* attitude error in B: 2 sgn(w) vec(q^-1 q_sp), the rotation taking q to q_sp (small: its angle) */
void hx_law_attitude_error(const double q[4], const double q_sp[4], double e[3]);

/* body rates (B of R_d) and their rates of the attitude R_d that follows a thrust force with
 * rate fd and second rate fdd (W, N/s, N/s^2) at collective thrust T (N) and heading rate
 * yaw_rate, from differential flatness: w_x = fd.y / T, w_y = -fd.x / T (and alike for the
 * rates, their products dropped) */
void hx_law_flat_rates(const double R_d[9], double thrust, const double fd[3], const double fdd[3],
                       double yaw_rate, double w_d[3], double wd_d[3]);

/* the reference advanced by tau (s) along its own derivatives (Taylor to the snap) */
void hx_law_ref_ahead(const hx_law_ref *ref, double tau, hx_law_ref *out);

/* thrust force limited: at least up_min (N) upward, tilted at most tilt_max (rad) from
 * vertical; returns 1 if it was limited */
int hx_law_limit_tilt(double f[3], double up_min, double tilt_max);

/* 1 if the measurement (n rotors) and the reference's position and heading are usable */
int hx_law_inputs_ok(const hx_law_meas *m, int n, const hx_law_ref *ref);

/* the measured state tau (s) ahead (O's acceleration from the CG's less model m's a_rel), with
 * the measured attitude R (body to world) and normalised quaternion q as well */
void hx_law_predict_meas(const hx_law_meas *meas, const hx_law_model *m, double tau, double q[4],
                         double R[9], hx_law_pred *out);

/* the largest thrust tilt that keeps a fifth of the rotors' thrust for moments, at most cap
 * (rad), for mass (kg) under gravity (m/s^2) */
double hx_law_tilt_max(const hx_rotor_cfg *rc, double mass, double gravity, double cap);

/* the state tau (s) ahead: O along its velocity and acceleration acc (W), the attitude along the
 * rates w and their rates wd (B), the rates along wd */
void hx_law_predict(const double pos[3], const double vel[3], const double acc[3], const double q[4],
                    const double w[3], const double wd[3], double tau, hx_law_pred *out);

/* rotor speeds (rad/s, rc->n) for the wrench w = (T N, moment N m about point, B) by hx_alloc;
 * *clamped: rotors clamped. Returns 1 if the allocation gave something up, 0 if not, -1 if
 * there is no allocation about that point */
int hx_law_allocate(const hx_rotor_cfg *rc, const double point[3], const double w[4], double *omega,
                    int *clamped);

/* the speed at which n equal rotors hold mass (kg) against gravity (m/s^2), within the limits */
double hx_law_hover_speed(const hx_rotor_cfg *rc, double mass, double gravity);

#endif
