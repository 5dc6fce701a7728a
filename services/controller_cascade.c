/* hexsim-controller-cascade: the cascade controller (the controller table's entry "cascade",
 * common/ctl/hx_ctl_cascade.c) over DDS, through the controller shell svc_ctl. Gains from the
 * scenario's vehicle and its `cascade:` section; `cascade.use_massprops` feeds the arm's mass
 * properties forward. --massprops turns that on whatever the scenario says (an override for
 * `hexsim run --controller-cmd`). */
#include "svc_ctl.h"

#include <stdio.h>
#include <string.h>

/* --massprops: `cascade.use_massprops: true` laid over the scenario's `cascade:` section */
static int massprops_on(hx_scenario *sc, const char *value, char *err, size_t errlen)
{
  int i = 0;
  (void)value;
  while (i < sc->n_cascade && strcmp(sc->cascade[i].key, "use_massprops") != 0)
    i++;
  if (i == HX_CASC_MAX_SETTINGS) {
    snprintf(err, errlen, "the scenario's cascade: section is full (%d keys)", HX_CASC_MAX_SETTINGS);
    return -1;
  }
  if (i == sc->n_cascade) {
    memset(&sc->cascade[i], 0, sizeof(sc->cascade[i]));
    snprintf(sc->cascade[i].key, sizeof(sc->cascade[i].key), "use_massprops");
    sc->n_cascade++;
  }
  sc->cascade[i].nv = 1;
  sc->cascade[i].v[0] = 1;
  return 0;
}

int main(int argc, char **argv)
{
  static const svc_ctl_opt opts[] = {{"--massprops", 0, massprops_on}};
  return svc_ctl_main(argc, argv, "cascade",
                      "The cascade controller (position, attitude, rate, allocation), gains\n"
                      "from the scenario's vehicle and its `cascade:` section. --massprops: feed the\n"
                      "arm's mass properties forward (use_massprops), whatever the scenario says.",
                      opts, 1);
}
