/* cli_prov: a run folder's provenance: scenario.yaml (the flattened scenario as run) before the
 * run, and what only the launcher knows added to summary.json after it (hx_records_provenance). */
#include "cli.h"
#include "hx_records.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const all_services[] = {"logger", "plant", "arm", "controller", "clock"};
#define N_ALL ((int)(sizeof all_services / sizeof all_services[0]))

/* mkdir -p; 0 or -1 */
static int mkdirs(const char *path)
{
  char tmp[1200];
  snprintf(tmp, sizeof tmp, "%s", path);
  for (char *p = tmp + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
      return -1;
    *p = '/';
  }
  return (mkdir(tmp, 0777) != 0 && errno != EEXIST) ? -1 : 0;
}

int cli_prov_scenario(const char *cmd, const char *out, const char *scenario, const cli_sets *sets)
{
  char err[1024];
  char *text = hx_scenario_flatten(scenario, sets->item, sets->n, err, sizeof err);
  if (!text) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  int rc = mkdirs(out) == 0 ? hx_records_scenario(out, text) : -1;
  free(text);
  if (rc != 0)
    cli_error(cmd, "cannot write %s/scenario.yaml: %s", out, strerror(errno));
  return rc;
}

/* 1 if name is in the comma-separated list */
static int in_list(const char *list, const char *name)
{
  size_t len = strlen(name);
  for (const char *p = list; *p;) {
    size_t n = strcspn(p, ",");
    if (n == len && strncmp(p, name, n) == 0)
      return 1;
    p += n;
    if (*p == ',')
      p++;
  }
  return 0;
}

int cli_prov_summary(const char *cmd, const char *out, const char *controller, const cli_sets *sets,
                     int inprocess, const char *only)
{
  char host[256] = "";
  const char *here[N_ALL], *elsewhere[N_ALL];
  hx_provenance pv = {.controller = controller, .sets = sets->item, .nsets = sets->n,
                      .inprocess = inprocess, .only = only, .host = host, .here = here,
                      .elsewhere = elsewhere};
  if (gethostname(host, sizeof host - 1) != 0)
    snprintf(host, sizeof host, "unknown");
  for (int i = 0; i < N_ALL; i++) {
    if (!only || in_list(only, all_services[i]))
      here[pv.nhere++] = all_services[i];
    else
      elsewhere[pv.nelsewhere++] = all_services[i];
  }
  if (hx_records_provenance(out, &pv) != 0) {
    cli_error(cmd, "cannot add the provenance to %s/summary.json", out);
    return -1;
  }
  return 0;
}
