/* svc_val: every sample a service takes goes through common/sim/hx_validate here (docs/protocol.md,
 * "Validation"). A sample is checked in a fixed order (run id, its numbers, its step, its
 * writer), so that the reason counted is always the same for the same sample; a rejected one is
 * counted, logged (the first SVC_REJECT_LOG of each reason in full) and dropped before anything
 * of it is stored, and the service goes on waiting for a valid one. */
#include "svc_val.h"

#include <stdio.h>
#include <string.h>

#include "svc_msg.h"

/* what each reason means, for the log */
static const char *svc_val_why(hx_val_reason r)
{
  switch (r) {
  case HX_VAL_NONFINITE: return "a NaN or infinite value";
  case HX_VAL_RANGE: return "a value outside the scenario's limits";
  case HX_VAL_RUN_ID: return "the sample belongs to another run";
  case HX_VAL_DUPLICATE: return "its step was already taken";
  case HX_VAL_STALE: return "its step is before the one expected";
  case HX_VAL_FUTURE: return "its step is after the one expected";
  case HX_VAL_SOURCE: return "from a writer other than the one followed";
  default: return "accepted";
  }
}

int svc_val_verdict(const char *prog, hx_val_counts *all, hx_val_counts *wait, const char *topic,
                    int64_t step, hx_val_reason r)
{
  uint64_t n;
  hx_val_count(all, r);
  if (r == HX_VAL_OK)
    return 1;
  if (wait)
    hx_val_count(wait, r);
  n = all->rejected[r];
  if (n <= SVC_REJECT_LOG)
    svc_log(prog, "rejected %s (step %lld): %s, %s%s", topic, (long long)step, hx_val_reason_name(r),
            svc_val_why(r), n == SVC_REJECT_LOG ? " (further ones are counted, not logged)" : "");
  return 0;
}

void svc_val_report(const char *prog, const hx_val_counts *c)
{
  char buf[160];
  if (hx_val_rejected_total(c) == 0)
    return;
  hx_val_format(c, buf, sizeof(buf));
  svc_log(prog, "samples taken: %llu accepted, %s", (unsigned long long)c->accepted, buf);
}

hx_val_reason svc_pin_check(const svc_pin *pin, const dds_sample_info_t *info)
{
  return pin->writer == 0 || info->publication_handle == pin->writer ? HX_VAL_OK : HX_VAL_SOURCE;
}

int svc_pin_stranger(const svc_pin *pin, const dds_sample_info_t *info)
{
  return pin->writer != 0 && info->publication_handle != 0 && info->publication_handle != pin->writer;
}

int svc_peer_verdict(svc_peer *p, svc_pin *pin, const dds_sample_info_t *info, const char *topic,
                     int64_t step, hx_val_reason r, int waited)
{
  if (r == HX_VAL_OK && pin)
    r = svc_pin_check(pin, info);
  if (!svc_peer_count(p, topic, step, r, waited))
    return 0;
  if (pin && pin->writer == 0)
    pin->writer = info->publication_handle;
  return 1;
}

/* the verdict on a data sample: what the service waits for */
#define SVC_VAL_END(p, pin, info, topic, step, r) svc_peer_verdict((p), (pin), (info), (topic), (step), (r), 1)

/* the run id of a sample against the service's */
#define SVC_VAL_RUN(p, s) hx_validate_run_id((s)->run_id, sizeof((s)->run_id), (p)->args->run_id)

int svc_take_vehicle(svc_peer *p, svc_pin *pin, const hexsim_VehicleState *s,
                     const dds_sample_info_t *info, int64_t expect, int64_t last, hx_vehicle_msg *st)
{
  hx_val_reason r = SVC_VAL_RUN(p, s);
  svc_vehicle_from(s, st);
  if (r == HX_VAL_OK)
    r = hx_validate_vehicle(&p->sc, st);
  if (r == HX_VAL_OK)
    r = hx_validate_step(st->step, expect, last);
  return SVC_VAL_END(p, pin, info, "VehicleState", s->step, r);
}

int svc_take_cmd(svc_peer *p, svc_pin *pin, const hexsim_ActuatorCommand *s,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_cmd_msg *cmd)
{
  hx_val_reason r = SVC_VAL_RUN(p, s);
  svc_cmd_from(s, cmd);
  if (r == HX_VAL_OK)
    r = hx_validate_command(&p->sc, cmd);
  if (r == HX_VAL_OK)
    r = hx_validate_step(cmd->step, expect, last);
  return SVC_VAL_END(p, pin, info, "ActuatorCommand", s->step, r);
}

/* a batch's length: 1..MAX_BATCH */
static hx_val_reason svc_val_length(uint32_t n)
{
  return n >= 1 && n <= hexsim_MAX_BATCH ? HX_VAL_OK : HX_VAL_RANGE;
}

int svc_take_motion(svc_peer *p, svc_pin *pin, const hexsim_ArmMotion *b,
                    const dds_sample_info_t *info, int64_t expect, hx_arm_motion *out, uint32_t *n)
{
  hx_val_reason r = SVC_VAL_RUN(p, b);
  *n = b->motion._length;
  if (r == HX_VAL_OK)
    r = svc_val_length(*n);
  for (uint32_t j = 0; r == HX_VAL_OK && j < *n; j++) {
    svc_motion_from(&b->motion._buffer[j], &out[j]);
    r = hx_validate_motion(&p->sc, &out[j]);
  }
  if (r == HX_VAL_OK && (b->step < 0 || b->step + (int64_t)*n > p->steps))
    r = HX_VAL_RANGE;
  if (r == HX_VAL_OK)
    r = hx_validate_step(b->step, expect, expect - 1);   /* every step comes once, in order */
  return SVC_VAL_END(p, pin, info, "ArmMotion", b->step, r);
}

int svc_take_records(svc_peer *p, svc_pin *pin, const hexsim_PlantRecords *b,
                     const dds_sample_info_t *info, int64_t expect, int64_t last,
                     hx_plant_record *out, uint32_t *n)
{
  hx_val_reason r = SVC_VAL_RUN(p, b);
  *n = b->records._length;
  if (r == HX_VAL_OK)
    r = svc_val_length(*n);
  for (uint32_t j = 0; r == HX_VAL_OK && j < *n; j++) {
    svc_record_from(&b->records._buffer[j], &out[j]);
    r = hx_validate_record(&p->sc, &out[j]);
  }
  if (r == HX_VAL_OK && b->step != out[0].step)
    r = HX_VAL_RANGE;
  /* the first where expected, each next one the next record step after it */
  for (uint32_t j = 0; r == HX_VAL_OK && j < *n; j++) {
    r = hx_validate_step(out[j].step, expect, last);
    last = out[j].step;
    expect = hx_msg_record_next(&p->sc, last + 1);
  }
  return SVC_VAL_END(p, pin, info, "PlantRecords", b->step, r);
}

int svc_take_arm(svc_peer *p, svc_pin *pin, const hexsim_ArmStates *b,
                 const dds_sample_info_t *info, int64_t expect, int64_t last, hx_arm_msg *out,
                 uint32_t *n)
{
  hx_val_reason r = SVC_VAL_RUN(p, b);
  *n = b->states._length;
  if (r == HX_VAL_OK)
    r = svc_val_length(*n);
  for (uint32_t j = 0; r == HX_VAL_OK && j < *n; j++) {
    svc_arm_from(&b->states._buffer[j], &out[j]);
    r = hx_validate_arm(&p->sc, &out[j]);
    if (r == HX_VAL_OK && (out[j].step < 0 || out[j].step >= p->steps))
      r = HX_VAL_RANGE;
  }
  if (r == HX_VAL_OK && b->step != out[0].step)
    r = HX_VAL_RANGE;
  for (uint32_t j = 0; r == HX_VAL_OK && j < *n; j++) {
    r = hx_validate_step(out[j].step, expect, last);
    last = out[j].step;
    expect = hx_msg_arm_next(&p->sc, last + 1);
  }
  return SVC_VAL_END(p, pin, info, "ArmStates", b->step, r);
}
