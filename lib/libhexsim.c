/* libhexsim: the in-process runner behind the public C API (see hexsim.h). */
#include "hexsim.h"
#include "hx_cosim.h"
#include "hx_install.h"
#include "hx_records.h"

#include <libfyaml.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIM_MAX_SETS 256

struct hexsim_sim {
  char scenario[HX_PATH_MAX];       /* scenario file */
  char *sets[SIM_MAX_SETS];         /* KEY=VALUE settings, in order (malloc'd) */
  int nsets;                        /* entries of sets */
  char error[1024];                 /* last error, "" if none */
  char *summary;                    /* the last run's summary.json (malloc'd), or NULL */
  hx_scenario sc;                   /* the scenario as last loaded */
};

const char *hexsim_version(void)
{
  return hx_version();
}

const char *hexsim_commit(void)
{
  return hx_commit();
}

/* set the handle's error message */
static void sim_error(hexsim_sim *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sim_error(hexsim_sim *s, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->error, sizeof(s->error), fmt, ap);
  va_end(ap);
}

/* load the scenario with the settings so far into s->sc; 0, or -1 with the loader's message */
static int sim_load(hexsim_sim *s)
{
  return hx_scenario_load(s->scenario, (const char *const *)s->sets, s->nsets, &s->sc, s->error,
                          sizeof(s->error));
}

hexsim_sim *hexsim_open(const char *scenario, char *err, size_t errlen)
{
  hexsim_sim *s = calloc(1, sizeof(*s));
  if (!s || !scenario || strlen(scenario) >= sizeof(s->scenario)) {
    snprintf(err, errlen, "%s", s ? "scenario path missing or too long" : "out of memory");
    free(s);
    return NULL;
  }
  snprintf(s->scenario, sizeof(s->scenario), "%s", scenario);
  if (sim_load(s) != 0) {
    snprintf(err, errlen, "%s", s->error);
    free(s);
    return NULL;
  }
  return s;
}

int hexsim_set(hexsim_sim *s, const char *key_value)
{
  if (!key_value || !strchr(key_value, '=') || key_value[0] == '=') {
    sim_error(s, "a setting is KEY=VALUE (got '%s')", key_value ? key_value : "(null)");
    return -1;
  }
  if (s->nsets >= SIM_MAX_SETS) {
    sim_error(s, "at most %d settings", SIM_MAX_SETS);
    return -1;
  }
  s->sets[s->nsets++] = strdup(key_value);
  if (sim_load(s) != 0) {
    free(s->sets[--s->nsets]);
    return -1;
  }
  s->error[0] = '\0';
  return 0;
}

/* read dir/summary.json into s->summary; 0 or -1 */
static int sim_read_summary(hexsim_sim *s, const char *dir)
{
  char path[HX_PATH_MAX + 32];
  snprintf(path, sizeof(path), "%s/summary.json", dir);
  FILE *f = fopen(path, "rb");
  free(s->summary);
  s->summary = NULL;
  if (!f)
    return -1;
  size_t cap = 1 << 14, n = 0, got;
  char *buf = malloc(cap);
  while (buf && (got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
    n += got;
    if (n + 1 == cap) {
      char *grown = realloc(buf, cap * 2);
      if (!grown) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = grown;
      cap *= 2;
    }
  }
  fclose(f);
  if (!buf)
    return -1;
  buf[n] = '\0';
  s->summary = buf;
  return 0;
}

int hexsim_run(hexsim_sim *s, const char *out_dir, const char *run_id)
{
  hx_cosim_result res;
  hx_provenance pv = {.controller = s->sc.controller, .sets = (const char *const *)s->sets,
                      .nsets = s->nsets, .inprocess = 1, .only = NULL};
  free(s->summary);
  s->summary = NULL;
  s->error[0] = '\0';
  if (sim_load(s) != 0 || hx_records_mkdir(out_dir, s->error, sizeof(s->error)) != 0 ||
      hx_records_scenario(out_dir, s->scenario, (const char *const *)s->sets, s->nsets, s->error,
                          sizeof(s->error)) != 0)
    return -1;
  int rc = hx_cosim_run(&s->sc, run_id ? run_id : "inprocess", out_dir, &res);
  if (!res.started) {
    sim_error(s, "%s", res.reason);
    return -1;
  }
  if (hx_records_provenance(out_dir, &pv) != 0 || sim_read_summary(s, out_dir) != 0) {
    sim_error(s, "%s/summary.json: cannot complete or read it", out_dir);
    return -1;
  }
  if (rc != 0)
    sim_error(s, "%s", res.reason);
  return rc == 0 ? 0 : 1;
}

const char *hexsim_summary(const hexsim_sim *s)
{
  return s->summary;
}

int hexsim_summary_number(const hexsim_sim *s, const char *path, double *value)
{
  if (!s->summary || !path)
    return -1;
  struct fy_document *doc = fy_document_build_from_string(NULL, s->summary, FY_NT);
  if (!doc)
    return -1;
  struct fy_node *node = fy_node_by_path(fy_document_root(doc), path, FY_NT, FYNWF_DONT_FOLLOW);
  size_t n = 0;
  const char *text = node && fy_node_is_scalar(node) ? fy_node_get_scalar(node, &n) : NULL;
  char buf[64], *end;
  int rc = -1;
  if (text && n > 0 && n < sizeof(buf)) {
    memcpy(buf, text, n);
    buf[n] = '\0';
    *value = strtod(buf, &end);
    rc = *end == '\0' ? 0 : -1;
  }
  fy_document_destroy(doc);
  return rc;
}

const char *hexsim_error(const hexsim_sim *s)
{
  return s->error;
}

void hexsim_close(hexsim_sim *s)
{
  if (!s)
    return;
  for (int i = 0; i < s->nsets; i++)
    free(s->sets[i]);
  free(s->summary);
  free(s);
}
