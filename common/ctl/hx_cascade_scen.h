/* hx_cascade_scen: the cascade controller's configuration from a scenario.
 *
 * The gains derived from the scenario's vehicle at the arm's pose at t = 0
 * and its controller period (hx_cascade_defaults), the scenario's `cascade:`
 * section laid over them, or such a section read from any YAML text.
 */
#ifndef HX_CASCADE_SCEN_H
#define HX_CASCADE_SCEN_H

#include <stddef.h>

#include "hx_cascade.h"
#include "hx_scenario.h"

/* fill cfg from a scenario: its vehicle at the arm's pose at t = 0, its rotors and controller
 * period; returns 0, or -1 if it cannot hover */
int hx_cascade_from_scenario(const hx_scenario *sc, hx_cascade_cfg *cfg);

/* lay a scenario's `cascade:` section (sc->cascade, checked on loading) over cfg; returns 0, or
 * -1 with "file:line: cascade.key: message" in err */
int hx_cascade_apply_scenario(const hx_scenario *sc, hx_cascade_cfg *cfg, char *err, size_t errlen);

/* lay the `cascade:` mapping of a YAML text over cfg (design keys first, then gains; absent
 * section: no change). Returns 0, or -1 with "name:line: cascade.key: message" in err */
int hx_cascade_load_section(const char *text, size_t len, const char *name, hx_cascade_cfg *cfg,
                            char *err, size_t errlen);

#endif
