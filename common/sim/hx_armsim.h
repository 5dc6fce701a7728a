/* hx_armsim: the arm participant's step logic (the disturbance generator), without DDS.
 *
 * The arm's motion is prescribed by the scenario's joint trajectories
 * (hx_traj), so everything it sends at step k is a function of k alone,
 * except the disturbance wrench, which also needs the vehicle's motion at
 * t_k (specific force at O, body rates and angular acceleration):
 *   - the joints' motion over step k (angles, rates and accelerations at t_k
 *     and t_k+1, each from inside the step), which the plant needs before it
 *     integrates step k: the plant interpolates it and evaluates the composite
 *     mass properties (hx_arm_massprops) wherever its integrator asks; the arm
 *     computes them ahead, as far as the clock's window allows, and sends them
 *     in batches;
 *   - at the logged steps, once the vehicle's state at t_k is known, the
 *     arm's record: joints, mass properties and the wrench (hx_arm_wrench).
 * services/arm.c and the in-process runner (hx_cosim) call exactly these.
 */
#ifndef HX_ARMSIM_H
#define HX_ARMSIM_H

#include <stdint.h>
#include "hx_arm.h"
#include "hx_msg.h"
#include "hx_scenario.h"

/* joint angles (rad), rates (rad/s) and accelerations (rad/s^2) at step k (t_k = k dt),
 * arm.n_joints of each */
void hx_armsim_joints(const hx_scenario *sc, int64_t k, double *q, double *qd, double *qdd);

/* the joints over step k: at t_k with the rates from after it, at t_k+1 from before it */
void hx_armsim_motion(const hx_scenario *sc, int64_t k, hx_arm_motion *m);

/* the same from the motion of step k - 1 (prev): each joint's start is prev's end, where the
 * trajectory gives the same from both sides of t_k (everywhere but at its start time), so
 * only the ends are evaluated: half the work of a run of steps, the same bits */
void hx_armsim_motion_next(const hx_scenario *sc, int64_t k, const hx_arm_motion *prev,
                           hx_arm_motion *m);

/* composite mass properties of step k (at t_k, as the motion of step k starts), in B */
void hx_armsim_massprops(const hx_scenario *sc, int64_t k, hx_massprops *mp);

/* the arm's record of step k (ArmState): joints, mass properties and the wrench on the
 * airframe given the vehicle's state at t_k (its specific force, rates, angular acceleration) */
void hx_armsim_record(const hx_scenario *sc, int64_t k, const hx_vehicle_msg *v, hx_arm_msg *out);

#endif
