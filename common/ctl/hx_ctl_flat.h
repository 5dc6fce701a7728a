/* hx_ctl_flat: what the flat-output laws (hx_indi, hx_geometric) take from the scenario and
 * the plant's sample: the reference of O with its derivatives up to the snap, and the
 * measurement. Shared by their table entries and their tests. */
#ifndef HX_CTL_FLAT_H
#define HX_CTL_FLAT_H

#include "hx_lawkit.h"
#include "hx_msg.h"
#include "hx_scenario.h"

/* the reference at t: north, east and altitude (NED: down = -altitude) with their rates and
 * accelerations (analytic, hx_traj), jerk and snap (forward differences of the acceleration
 * over 1 ms and 2 ms: a reference's legs join with a jump in the jerk, and the update at the
 * join takes the leg that starts there, not an impulse), heading from the yaw reference */
void hx_ctl_flat_ref(const hx_scenario *sc, double t, hx_law_ref *ref);

/* the measurement of a VehicleState */
void hx_ctl_flat_meas(const hx_vehicle_msg *s, hx_law_meas *m);

#endif
