/* svc_msg: copies between the IDL samples and the plain C payloads of common/sim/hx_msg.h,
 * which the participants' step logic in common/ works on. */
#ifndef SVC_MSG_H
#define SVC_MSG_H

#include "hexsim.h"
#include "hx_msg.h"

/* VehicleState sample of run run_id from a state */
void svc_vehicle_to(const char *run_id, const hx_vehicle_msg *m, hexsim_VehicleState *s);
/* state from a VehicleState sample */
void svc_vehicle_from(const hexsim_VehicleState *s, hx_vehicle_msg *m);
/* ActuatorCommand sample from a command */
void svc_cmd_to(const char *run_id, const hx_cmd_msg *m, hexsim_ActuatorCommand *s);
/* command from an ActuatorCommand sample */
void svc_cmd_from(const hexsim_ActuatorCommand *s, hx_cmd_msg *m);
/* PlantRecord (an element of PlantRecords) from a plant record; run_id goes into its state and command */
void svc_record_to(const char *run_id, const hx_plant_record *m, hexsim_PlantRecord *s);
/* plant record from a PlantRecord element */
void svc_record_from(const hexsim_PlantRecord *s, hx_plant_record *m);
/* MassProps (IDL) from mass properties */
void svc_mp_to(const hx_massprops *m, hexsim_MassProps *s);
/* mass properties from MassProps (IDL) */
void svc_mp_from(const hexsim_MassProps *s, hx_massprops *m);
/* JointMotion (an element of ArmMotion) from a step's joint motion */
void svc_motion_to(const hx_arm_motion *m, hexsim_JointMotion *s);
/* a step's joint motion from a JointMotion element */
void svc_motion_from(const hexsim_JointMotion *s, hx_arm_motion *m);
/* ArmState (an element of ArmStates) from an arm record */
void svc_arm_to(const hx_arm_msg *m, hexsim_ArmState *s);
/* arm record from an ArmState element */
void svc_arm_from(const hexsim_ArmState *s, hx_arm_msg *m);

#endif
