/* hx_cascade_scen: the cascade's configuration from a scenario (hx_cascade_scen.h). */
#include "hx_cascade_scen.h"

#include "hx_traj.h"

/* fill cfg from a scenario: the vehicle at its arm pose at t = 0 */
int hx_cascade_from_scenario(const hx_scenario *sc, hx_cascade_cfg *cfg)
{
  double q0[HX_MAX_JOINTS] = {0};
  hx_massprops mp;
  for (int j = 0; j < sc->arm.n_joints; j++)
    hx_traj_eval(&sc->joint[j], 0.0, &q0[j], NULL, NULL);
  hx_arm_massprops(&sc->arm, q0, NULL, NULL, &mp);
  return hx_cascade_defaults(&sc->plant.rotor, sc->plant.gravity, &mp, sc->dt * sc->ctrl_period, cfg);
}

/* lay a scenario's `cascade:` section over cfg */
int hx_cascade_apply_scenario(const hx_scenario *sc, hx_cascade_cfg *cfg, char *err, size_t errlen)
{
  return hx_cascade_apply_settings(sc->cascade, sc->n_cascade, cfg, sc->path, err, errlen);
}

/* lay the `cascade:` mapping of a YAML text over cfg: read as a scenario's section, then applied */
int hx_cascade_load_section(const char *text, size_t len, const char *name, hx_cascade_cfg *cfg,
                            char *err, size_t errlen)
{
  hx_cascade_setting set[HX_CASC_MAX_SETTINGS];
  int n = 0;
  if (hx_scenario_load_cascade(text, len, name, set, &n, err, errlen) != 0)
    return -1;
  return hx_cascade_apply_settings(set, n, cfg, name, err, errlen);
}
