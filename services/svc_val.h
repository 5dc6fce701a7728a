/* svc_val: every sample taken checked (common/sim/hx_validate), its writer pinned, rejections
 * counted and logged (docs/protocol.md, Validation). */
#ifndef SVC_VAL_H
#define SVC_VAL_H

#include <stdint.h>
#include "hexsim.h"
#include "hx_msg.h"
#include "hx_validate.h"
#include "svc_peer.h"

#define SVC_REJECT_LOG 3       /* rejected samples of each reason logged in full; the rest are only counted */

/* the one writer a reader follows, the writer of the first sample it accepted: samples of any
 * other are rejected (HX_VAL_SOURCE). Pinned by the first valid sample, not by the match at
 * "ready": the start-up barrier counts matches, and a stranger's endpoint counts too */
typedef struct {
  dds_instance_handle_t writer;  /* its publication handle; 0 until known */
} svc_pin;

/* count a verdict on a sample of topic at step in all (and a rejection in wait, if not NULL); a
 * rejection is logged, the first SVC_REJECT_LOG of each reason in full; 1 if accepted */
int svc_val_verdict(const char *prog, hx_val_counts *all, hx_val_counts *wait, const char *topic,
                    int64_t step, hx_val_reason r);
/* log the totals of c ("samples taken: ..."), if anything was rejected */
void svc_val_report(const char *prog, const hx_val_counts *c);
/* HX_VAL_OK if the sample comes from the pinned writer (or none is pinned yet), else HX_VAL_SOURCE */
hx_val_reason svc_pin_check(const svc_pin *pin, const dds_sample_info_t *info);
/* 1 if a sample (valid or not) surely comes from another writer than the pinned one: an instance
 * state change with no writer named is not a stranger's */
int svc_pin_stranger(const svc_pin *pin, const dds_sample_info_t *info);
/* the verdict r on a sample of topic at step, if r is HX_VAL_OK checked last against its writer
 * (pin, or NULL); counted in the peer's counts (and, if `waited`, among the rejections behind
 * what the service waits for: data, not run control) and logged; an accepted sample pins its
 * writer if none was; 1 if accepted (lock held) */
int svc_peer_verdict(svc_peer *p, svc_pin *pin, const dds_sample_info_t *info, const char *topic,
                     int64_t step, hx_val_reason r, int waited);

/* The svc_take_* functions check one sample in this order: run id, its numbers (finite, within
 * the scenario's limits), its step (expect: the step wanted next; last: the last one taken),
 * its writer (pin: rejected if another writer's; an accepted sample pins its writer if none
 * was). They copy it out (into out[0..*n-1] for batches), count the verdict and return 1 if
 * it is accepted, 0 if not; nothing of a rejected sample may be used (lock held). */

/* a VehicleState */
int svc_take_vehicle(svc_peer *p, svc_pin *pin, const hexsim_VehicleState *s,
                     const dds_sample_info_t *info, int64_t expect, int64_t last, hx_vehicle_msg *st);
/* an ActuatorCommand */
int svc_take_cmd(svc_peer *p, svc_pin *pin, const hexsim_ActuatorCommand *s,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_cmd_msg *cmd);
/* an ArmMotion batch: steps expect.. in order; out holds MAX_BATCH */
int svc_take_motion(svc_peer *p, svc_pin *pin, const hexsim_ArmMotion *b,
                    const dds_sample_info_t *info, int64_t expect, hx_arm_motion *out, uint32_t *n);
/* a PlantRecords batch: the record steps from expect on (hx_msg_record_next); out holds MAX_BATCH */
int svc_take_records(svc_peer *p, svc_pin *pin, const hexsim_PlantRecords *b,
                     const dds_sample_info_t *info, int64_t expect, int64_t last,
                     hx_plant_record *out, uint32_t *n);
/* an ArmStates batch: the arm steps from expect on (hx_msg_arm_next); out holds MAX_BATCH */
int svc_take_arm(svc_peer *p, svc_pin *pin, const hexsim_ArmStates *b,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_arm_msg *out,
                 uint32_t *n);

#endif
