/* hx_msg: the samples the co-simulation participants exchange, as plain C,
 * and the steps at which each is due.
 *
 * Each struct mirrors the payload of one type of idl/hexsim.idl (without the
 * run id, which only the DDS layer needs); the services copy field by field
 * between the two, and the in-process runner (hx_cosim) passes these structs
 * directly, so both run the very same step functions on the very same data.
 * Frames as in docs/model.md §1: W is NED, B is FRD with origin O at the airframe's
 * own CG. SI units, angles in radians. t_k = k dt; a run has steps 0..N-1
 * and states 0..N. docs/protocol.md says who sends what when.
 */
#ifndef HX_MSG_H
#define HX_MSG_H

#include <stdint.h>
#include "hx_arm.h"
#include "hx_rotor.h"
#include "hx_scenario.h"

/* The vehicle at t_k (VehicleState). The accelerations are those at t_k under the input held
 * over the step before (k = 0: the initial rotor speeds). */
typedef struct {
  int64_t step;                    /* k */
  double t;                        /* s, t_k */
  double pos_c[3];                 /* m, composite-CG position in W */
  double vel_c[3];                 /* m/s, composite-CG velocity in W */
  double quat[4];                  /* unit quaternion body to world (w, x, y, z) */
  double rates[3];                 /* rad/s, body rates in B */
  double euler[3];                 /* rad, ZYX Euler angles (roll, pitch, yaw) */
  double pos_o[3];                 /* m, airframe origin O in W */
  double vel_o[3];                 /* m/s, velocity of O in W */
  double altitude;                 /* m, -z of O */
  int n_rotors;                    /* rotors in use, <= HX_MAX_ROTORS */
  double rotor_speed[HX_MAX_ROTORS]; /* rad/s, actual rotor speeds */
  double thrust;                   /* N, total rotor thrust */
  double accel_c[3];               /* m/s^2, acceleration of the composite CG in W */
  double ang_accel[3];             /* rad/s^2, angular acceleration in B */
  double spec_force_o[3];          /* m/s^2, specific force at O in B (acceleration minus gravity) */
  long integ_failures;             /* integrator failures so far */
} hx_vehicle_msg;

/* The controller's output from the state at t_k, held for steps k..k+hold_steps-1 (ActuatorCommand). */
typedef struct {
  int64_t step;                    /* k, the state it answers */
  double t;                        /* s, t_k */
  int hold_steps;                  /* steps this command holds for, >= 1 */
  int n_rotors;                    /* rotors commanded, <= HX_MAX_ROTORS */
  double omega[HX_MAX_ROTORS];     /* rad/s, rotor speed commands, clamped */
  double u[4];                     /* rad/s, virtual inputs (u_T, u_p, u_r, u_y) before mixing */
  int clamped;                     /* rotors clamped to their limits in this command */
} hx_cmd_msg;

/* The plant's record of step k for the log (PlantRecord): the state at t_k and the command it
 * held over [t_k, t_k+1]; at k = N there is no step, so no command. */
typedef struct {
  int64_t step;                    /* k */
  hx_vehicle_msg state;            /* the state at t_k (state.step = k) */
  int has_command;                 /* 1 for k < N, 0 at k = N */
  hx_cmd_msg command;              /* the command in force over step k (command.step: where it started) */
} hx_plant_record;

/* The arm at logged step k (ArmState): joints, composite mass properties and the disturbance
 * wrench it exerts on the airframe given the vehicle's motion at t_k (the paper's Figure 13). */
typedef struct {
  int64_t step;                    /* k */
  double t;                        /* s, t_k */
  int n_joints;                    /* joints in use, <= HX_MAX_JOINTS */
  double q[HX_MAX_JOINTS];         /* rad, joint angles */
  double qd[HX_MAX_JOINTS];        /* rad/s, joint rates */
  double qdd[HX_MAX_JOINTS];       /* rad/s^2, joint accelerations */
  hx_massprops mp;                 /* composite mass properties at t_k, in B */
  double force[3];                 /* N, force of the arm on the airframe, in B */
  double moment[3];                /* N m, its moment about O, in B */
} hx_arm_msg;

/* 1 if step k has a row in the log files: k a multiple of log_every (state.csv: k <= N;
 * arm.csv and command.csv: k < N) */
int hx_msg_logged(const hx_scenario *sc, int64_t k);

/* the first step >= k with a PlantRecord (a logged step, or N), or N + 1 when none is left */
int64_t hx_msg_record_next(const hx_scenario *sc, int64_t k);

/* the first step >= k with an ArmState (a logged step below N), or N when none is left */
int64_t hx_msg_arm_next(const hx_scenario *sc, int64_t k);

#endif
