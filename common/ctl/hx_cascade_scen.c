/* hx_cascade_scen: the cascade's configuration from a scenario (hx_cascade_scen.h). */
#include "hx_cascade_scen.h"

#include <libfyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* ---------------------------------------------------------------- YAML section */

/* "name:line: cascade.<message>" into err */
static int section_error(char *err, size_t errlen, const char *name, int line, const char *msg)
{
  snprintf(err, errlen, "%s:%d: cascade.%s", name, line, msg);
  return -1;
}


/* line (1-based) of a node's scalar token, or of the first scalar inside it; 0 if none */
static int node_line(struct fy_node *n)
{
  if (!n)
    return 0;
  if (fy_node_is_scalar(n)) {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    return m ? m->line + 1 : 0;
  }
  void *it = NULL;
  if (fy_node_is_sequence(n))
    return node_line(fy_node_sequence_iterate(n, &it));
  struct fy_node_pair *p = fy_node_is_mapping(n) ? fy_node_mapping_iterate(n, &it) : NULL;
  return p ? node_line(fy_node_pair_key(p)) : 0;
}

/* one plain scalar as a number (true / false as 1 / 0); returns 0, or -1 */
static int scalar_number(struct fy_node *n, double *v)
{
  size_t len;
  const char *s = fy_node_get_scalar(n, &len);
  char buf[64];
  if (!s || len == 0 || len >= sizeof(buf))
    return -1;
  memcpy(buf, s, len);
  buf[len] = 0;
  if (strcmp(buf, "true") == 0 || strcmp(buf, "false") == 0) {
    *v = buf[0] == 't';
    return 0;
  }
  if (fy_node_get_style(n) != FYNS_PLAIN)
    return -1;
  char *end;
  *v = strtod(buf, &end);
  return (*end == 0 && end != buf) ? 0 : -1;
}

/* flatten a scalar or a (nested) sequence of scalars into numbers; returns the count, or -1 */
static int node_numbers(struct fy_node *n, double *v, int max)
{
  if (fy_node_is_scalar(n))
    return (max >= 1 && scalar_number(n, v) == 0) ? 1 : -1;
  if (!fy_node_is_sequence(n))
    return -1;
  int count = 0;
  void *it = NULL;
  struct fy_node *item;
  while ((item = fy_node_sequence_iterate(n, &it)) != NULL) {
    int got = node_numbers(item, v + count, max - count);
    if (got < 0)
      return -1;
    count += got;
  }
  return count;
}

/* the mapping's keys as settings (numbers in file units, with their lines); returns the count,
 * or -1 with a message */
static int collect_section(struct fy_node *map, hx_cascade_setting *set, const char *name,
                           char *err, size_t errlen)
{
  void *it = NULL;
  struct fy_node_pair *p;
  int n = 0;
  while ((p = fy_node_mapping_iterate(map, &it)) != NULL) {
    struct fy_node *kn = fy_node_pair_key(p), *vn = fy_node_pair_value(p);
    const char *key = kn ? fy_node_get_scalar0(kn) : NULL;
    char msg[640];
    if (!hx_cascade_key_find(key)) {
      hx_cascade_key_unknown(key, msg, sizeof(msg));
      return section_error(err, errlen, name, node_line(kn), msg);
    }
    if (n >= HX_CASC_MAX_SETTINGS) {
      snprintf(msg, sizeof(msg), "%s: more than %d keys", key, HX_CASC_MAX_SETTINGS);
      return section_error(err, errlen, name, node_line(kn), msg);
    }
    int nv = vn ? node_numbers(vn, set[n].v, HX_CASC_MAX_VALUES) : -1;
    if (nv < 0) {
      snprintf(msg, sizeof(msg), "%s: expected plain numbers", key);
      return section_error(err, errlen, name, node_line(vn ? vn : kn), msg);
    }
    snprintf(set[n].key, sizeof(set[n].key), "%s", key);
    set[n].nv = nv;
    set[n].line = node_line(vn ? vn : kn);
    n++;
  }
  return n;
}

/* lay the `cascade:` mapping of a YAML text over cfg */
int hx_cascade_load_section(const char *text, size_t len, const char *name, hx_cascade_cfg *cfg,
                            char *err, size_t errlen)
{
  struct fy_parse_cfg pcfg = {.flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2};
  struct fy_document *doc = fy_document_build_from_string(&pcfg, text, len);
  if (!doc) {
    snprintf(err, errlen, "%s:0: (syntax): not valid YAML", name);
    return -1;
  }
  struct fy_node *root = fy_document_root(doc);
  struct fy_node *map = NULL;
  if (root && fy_node_is_mapping(root))
    map = fy_node_mapping_lookup_by_string(root, "cascade", 7);
  int rc = 0;
  if (map && !fy_node_is_mapping(map)) {
    snprintf(err, errlen, "%s:%d: cascade: expected a mapping", name, node_line(map));
    rc = -1;
  } else if (map) {
    hx_cascade_setting set[HX_CASC_MAX_SETTINGS];
    int n = collect_section(map, set, name, err, errlen);
    rc = n < 0 ? -1 : hx_cascade_apply_settings(set, n, cfg, name, err, errlen);
  }
  fy_document_destroy(doc);
  return rc;
}
