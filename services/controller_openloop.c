/* hexsim-controller-openloop: scripted inputs (the controller table's entry "openloop",
 * common/ctl/hx_ctl_openloop.c) over DDS, through the controller shell svc_ctl: the hover trim
 * in the scenario's `openloop.kind` plus its `openloop.table` of deviations. --kind KIND and
 * --table FILE override those two keys (for `hexsim run --controller-cmd`; FILE relative to the
 * working directory). Contract: docs/controllers.md. */
#include "svc_ctl.h"

#include <stdio.h>
#include <string.h>

/* --kind KIND: rotor, virtual or wrench */
static int kind_over(hx_scenario *sc, const char *value, char *err, size_t errlen)
{
  static const hx_ol_kind kinds[] = {HX_OL_ROTOR, HX_OL_VIRTUAL, HX_OL_WRENCH};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
    if (strcmp(value, hx_openloop_kind_name(kinds[i])) == 0) {
      sc->openloop_kind = kinds[i];
      return 0;
    }
  snprintf(err, errlen, "'%s' is not rotor, virtual or wrench", value);
  return -1;
}

/* --table FILE */
static int table_over(hx_scenario *sc, const char *value, char *err, size_t errlen)
{
  if (strlen(value) >= sizeof(sc->openloop_table)) {
    snprintf(err, errlen, "path longer than %zu bytes", sizeof(sc->openloop_table) - 1);
    return -1;
  }
  snprintf(sc->openloop_table, sizeof(sc->openloop_table), "%s", value);
  return 0;
}

int main(int argc, char **argv)
{
  static const svc_ctl_opt opts[] = {{"--kind", 1, kind_over}, {"--table", 1, table_over}};
  return svc_ctl_main(argc, argv, "openloop",
                      "Open-loop inputs: the hover trim, plus a table of deviations from it\n"
                      "(rows \"t v_1 .. v_n\", held between rows): the scenario's openloop.kind and\n"
                      "openloop.table, or --kind rotor (n rotor speeds, rad/s), virtual (u_T u_p u_r\n"
                      "u_y, rad/s, mixed as the paper's) or wrench (thrust N, moment about O N m in\n"
                      "B, allocated), and --table FILE.",
                      opts, 2);
}
