/* hx_plantsim: the plant participant's step logic, without DDS.
 *
 * The plant holds the vehicle's state x_k and integrates it step by step:
 * step k takes the command in force at k (a new one whenever the last one's
 * hold has run out) and the arm's joint motion over the step (hx_arm_motion:
 * the joints at t_k and t_k+1), from which the equations take the mass
 * properties at every time the integrator asks for (arm_hold exact), or at
 * t_k alone (zoh, foh; after the scenario's coupling mode, hx_dyn_couple), integrates [t_k, t_k+1]
 * (hx_integ: CVODE, RK2 or RK4) and says which samples are due:
 *   - the state at t_k+1 for the controller, when the next command starts
 *     there (so the controller sees exactly the states it answers);
 *   - the record of step k for the log when k is logged (the state at t_k
 *     and the command held over the step), and the record of the final
 *     state N after the last step.
 * Start: the initial state from the scenario (hover trim if init.trim) with
 * the mass properties of step 0; the state at t_0 goes to the controller.
 * The services/plant.c process and the in-process runner (hx_cosim) call
 * exactly these functions. The config is the run's scenario (read-only);
 * everything that changes is in hx_plantsim.
 */
#ifndef HX_PLANTSIM_H
#define HX_PLANTSIM_H

#include <stddef.h>
#include <stdint.h>
#include "hx_dyn.h"
#include "hx_integ.h"
#include "hx_msg.h"
#include "hx_scenario.h"

typedef struct {
  hx_integ *ig;                 /* the integrator (owned) */
  int nx;                       /* length of x */
  double x[HX_NX_MAX];          /* state at t_next (layout: hx_dyn.h) */
  hx_massprops frozen;          /* step 0's mass properties as sent: the pose of coupling "none" */
  hx_plant_input in;            /* input held over the last step (at the start: the initial one) */
  int64_t next;                 /* next step to integrate, 0..N; -1 before the start */
  hx_cmd_msg cmd;               /* the command in force */
  int64_t cmd_next;             /* step the next command must start at */
  hx_vehicle_msg last;          /* the state at t_next when a sample needs it (the record of step next) */
} hx_plantsim;

/* what the start or one step produces: the samples due now */
typedef struct {
  int send_state;               /* 1: `state` goes to the controller (the next command starts there) */
  hx_vehicle_msg state;         /* the state at t_k+1 (at the start: t_0); valid when send_state */
  int n_records;                /* PlantRecords due, 0..2 */
  hx_plant_record record[2];    /* in step order: step k if logged, then step N after the last step */
} hx_plantsim_out;

/* set up for the scenario (creates the integrator); 0, or -1 with a message in err */
int hx_plantsim_init(const hx_scenario *sc, hx_plantsim *p, char *err, size_t errlen);

/* initial state from the scenario and step 0's motion m0 (as the arm sent it); out: the state
 * at t_0 for the controller; 0, or -1 (no hover trim) with err */
int hx_plantsim_start(const hx_scenario *sc, hx_plantsim *p, const hx_arm_motion *m0,
                      hx_plantsim_out *out, char *err, size_t errlen);

/* while the plant waits for the command of step p->next: evaluate ahead what that step needs
 * of the arm's motion m over it (the mass properties at the integrator's stages), so that
 * the step, once the command is in, does less on the critical path; the results are the
 * same bits with or without it */
void hx_plantsim_prepare(const hx_scenario *sc, hx_plantsim *p, const hx_arm_motion *m);

/* 1 if the step to integrate next starts a new command (the held one has run out) */
int hx_plantsim_needs_command(const hx_plantsim *p);

/* integrate step k = p->next: cmd is the command starting at k when hx_plantsim_needs_command
 * (else ignored, the held one goes on), m the joints' motion over step k as the arm sent it;
 * out: the samples due; 0, or -1 with a message in err (bad command, integrator failure) */
int hx_plantsim_step(const hx_scenario *sc, hx_plantsim *p, const hx_cmd_msg *cmd,
                     const hx_arm_motion *m, hx_plantsim_out *out, char *err, size_t errlen);

/* the input of a step from t0 (s) over the scenario's dt: motion m and, where the hold reads
 * them (zoh, foh, coupling none), its mass properties at t0 after the coupling mode (frozen:
 * the pose of coupling "none"); rotor commands zero */
void hx_plantsim_input(const hx_scenario *sc, const hx_massprops *frozen, double t0,
                       const hx_arm_motion *m, hx_plant_input *in);

/* composite mass properties at the start of motion m (before coupling), in B */
void hx_plantsim_massprops0(const hx_scenario *sc, const hx_arm_motion *m, hx_massprops *mp);

/* free the integrator */
void hx_plantsim_free(hx_plantsim *p);

#endif
