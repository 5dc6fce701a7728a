/* security_probe: with the Cyclone configuration in CYCLONEDDS_URI (a `hexsim security init`
 * set), create a participant, the topic named on the command line and a writer of it in
 * partition hexsim.probe. Exit 0 all made, 1 no participant (security did not load), 2 the topic
 * or 3 the writer was refused. Loopback only: the configuration decides, and nothing is written.
 */
#include "hexsim.h"

#include <dds/dds.h>
#include <stdio.h>
#include <string.h>

/* the descriptor of a topic name this probe knows; NULL if none */
static const dds_topic_descriptor_t *descriptor(const char *name)
{
  if (strcmp(name, "hexsim_ActuatorCommand") == 0) return &hexsim_ActuatorCommand_desc;
  if (strcmp(name, "hexsim_VehicleState") == 0) return &hexsim_VehicleState_desc;
  if (strcmp(name, "hexsim_StepAck") == 0) return &hexsim_StepAck_desc;
  return NULL;
}

/* create a writer of topic tp in partition hexsim.probe */
static dds_entity_t probe_writer(dds_entity_t pp, dds_entity_t tp)
{
  dds_qos_t *q = dds_create_qos();
  dds_qset_partition1(q, "hexsim.probe");
  dds_entity_t pub = dds_create_publisher(pp, q, NULL);
  dds_delete_qos(q);
  return pub < 0 ? pub : dds_create_writer(pub, tp, NULL, NULL);
}

int main(int argc, char **argv)
{
  const dds_topic_descriptor_t *desc = argc == 2 ? descriptor(argv[1]) : NULL;
  if (!desc) {
    fprintf(stderr, "usage: security_probe hexsim_ActuatorCommand|hexsim_VehicleState|hexsim_StepAck\n");
    return 4;
  }
  dds_entity_t pp = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL);
  if (pp < 0) {
    printf("participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  dds_entity_t tp = dds_create_topic(pp, desc, argv[1], NULL, NULL);
  dds_entity_t wr = tp < 0 ? tp : probe_writer(pp, tp);
  printf("participant: ok\ntopic: %s\nwriter: %s\n", tp < 0 ? dds_strretcode(tp) : "ok",
         wr < 0 ? dds_strretcode(wr) : "ok");
  dds_delete(pp);
  return tp < 0 ? 2 : wr < 0 ? 3 : 0;
}
