/* cli_prov: a run folder's provenance: scenario.yaml (the flattened scenario as run) before the
 * run, and what only the launcher knows added to summary.json after it (hx_records_provenance). */
#include "cli.h"
#include "hx_records.h"

#include <errno.h>
#include <string.h>


int cli_prov_scenario(const char *cmd, const char *out, const char *scenario, const cli_sets *sets)
{
  char err[1024];
  if (cli_mkdirs(out) != 0) {
    cli_error(cmd, "cannot create %s: %s", out, strerror(errno));
    return -1;
  }
  if (hx_records_scenario(out, scenario, sets->item, sets->n, err, sizeof err) != 0) {
    cli_error(cmd, "scenario.yaml: %s", err);
    return -1;
  }
  return 0;
}

int cli_prov_summary(const char *cmd, const char *out, const char *controller, const cli_sets *sets,
                     int inprocess, const char *only, int domain)
{
  hx_provenance pv = {.controller = controller, .sets = sets->item, .nsets = sets->n,
                      .inprocess = inprocess, .only = only, .domain = domain};
  if (hx_records_provenance(out, &pv) != 0) {
    cli_error(cmd, "cannot add the provenance to %s/summary.json", out);
    return -1;
  }
  return 0;
}
