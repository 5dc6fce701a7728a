/* hx_testcfg: the test vehicles the unit tests share. */
#ifndef HX_TESTCFG_H
#define HX_TESTCFG_H

#include "hx_math.h"
#include "hx_rotor.h"

/* the paper's hexacopter rotors (Table 7 coefficients, docs/model.md §2 geometry), speeds up to omega_max rad/s */
static inline void hx_test_hexa_rotors(hx_rotor_cfg *rc, double omega_max)
{
  static const double deg[6] = {0, 180, 300, 120, 60, 240};
  static const int spin[6] = {+1, -1, -1, +1, -1, +1};
  *rc = (hx_rotor_cfg){0};
  rc->n = 6;
  for (int i = 0; i < 6; i++) {
    rc->angle[i] = hx_deg2rad(deg[i]);
    rc->spin[i] = spin[i];
  }
  rc->arm_length = 0.5;
  rc->z = -0.05;
  rc->rho = 1.293;
  rc->c_t = 0.01458;
  rc->c_q = 1.037e-3;
  rc->disc_area = 0.071;
  rc->radius = 0.15;
  rc->omega_min = 0;
  rc->omega_max = omega_max;
}

#endif
