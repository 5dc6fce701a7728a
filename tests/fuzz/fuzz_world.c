/* fuzz_world: the fixed data fuzz_sample validates against, shared with its seed writer. */
#include <stdio.h>
#include <string.h>

#include "fuzz_sample.h"
#include "hx_armsim.h"
#include "hx_dyn.h"
#include "hx_validate.h"

int fz_world_load(fz_world *w, char *err, size_t errlen)
{
  memset(w, 0, sizeof(*w));
  if (hx_scenario_load(FZ_SCENARIO, NULL, 0, &w->sc, err, errlen) != 0) {
    return -1;
  }
  hx_massprops mp0, coupled;
  hx_armsim_motion(&w->sc, 0, &w->m0);
  hx_armsim_massprops(&w->sc, 0, &mp0);
  hx_dyn_couple(&w->sc.plant, &mp0, &mp0, &coupled);
  if (hx_dyn_trim(&w->sc.plant, &coupled, w->trim.u, w->trim.omega) != 0) {
    snprintf(err, errlen, "%s: no hover trim", FZ_SCENARIO);
    return -1;
  }
  w->trim.hold_steps = hx_scenario_hold(&w->sc);
  w->trim.n_rotors = w->sc.plant.rotor.n;
  if (hx_validate_command(&w->sc, &w->trim) != HX_VAL_OK) {
    snprintf(err, errlen, "%s: the hover command does not validate", FZ_SCENARIO);
    return -1;
  }
  return 0;
}
