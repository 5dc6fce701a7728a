#include <stdlib.h>
#include "hx_check.h"
#include "hx_testloop.h"

int main(int argc, char **argv)
{
  static hx_scenario sc;
  char err[1024];
  if (hx_scenario_load("scenarios/controllers-arm-disturbance.yaml", NULL, 0, &sc, err, sizeof(err))) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  static tl_geometric c;
  hx_massprops mp0;
  hx_armsim_massprops(&sc, 0, &mp0);
  CHECK(hx_geometric_defaults(&sc.plant.rotor, sc.plant.gravity, &mp0, hx_scenario_hold(&sc) * sc.dt, &c.cfg) == 0);
  if (argc > 1) c.cfg.bw_att = atof(argv[1]);
  if (argc > 2) c.cfg.bw_pos = atof(argv[2]);
  if (argc > 3) c.cfg.zeta = atof(argv[3]);
  if (argc > 4) c.cfg.lead = atof(argv[4]);
  if (argc > 5) c.cfg.use_ff = atoi(argv[5]);
  if (argc > 6) c.cfg.use_massprops = atoi(argv[6]);
  hx_geometric_derive(&c.cfg);
  hx_geometric_reset(&c.cfg, &c.st);
  tl_result r = tl_run(&sc, tl_geometric_law, &c, NULL);
  tl_print("geometric", &r);
  return hx_check_done();
}
