/* cli_yaml: scalar probes and the overlay writer over YAML-layer trees (see cli_yaml.h). */
#include "cli_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the text of a scalar node */
const char *cli_yaml_text(const hx_ynode *node, char *buf, size_t len)
{
  if (!node || node->kind != HX_YSCALAR)
    return NULL;
  snprintf(buf, len, "%s", node->text);
  return buf;
}

/* a finite number from a scalar node */
int cli_yaml_number(const hx_ynode *node, double *out)
{
  char buf[64], *end;
  if (!cli_yaml_text(node, buf, sizeof buf) || buf[0] == '\0')
    return -1;
  errno = 0;
  double v = strtod(buf, &end);
  if (*end != '\0' || errno != 0 || !isfinite(v))
    return -1;
  *out = v;
  return 0;
}

/* the key up to its first index */
void cli_yaml_overlay_unit(const char *key, char *unit, size_t len)
{
  snprintf(unit, len, "%.*s", (int)strcspn(key, "["), key);
}

/* write a scalar: plain text as it was, anything else double-quoted */
static void emit_text(FILE *out, const char *s, int plain)
{
  size_t n = strlen(s);
  if (plain && n > 0) {
    fputs(s, out);
    return;
  }
  fputc('"', out);
  for (size_t i = 0; i < n; i++) {
    if (s[i] == '"' || s[i] == '\\')
      fputc('\\', out);
    if (s[i] == '\n')
      fputs("\\n", out);
    else
      fputc(s[i], out);
  }
  fputc('"', out);
}

/* 1 if a node is written in flow style: a scalar, or a sequence of such (empty collections too) */
static int is_flow(const hx_ynode *node)
{
  if (node->kind == HX_YSCALAR)
    return 1;
  if (node->kind == HX_YMAP)
    return node->n == 0;
  for (int i = 0; i < node->n; i++)
    if (!is_flow(node->item[i]))
      return 0;
  return 1;
}

/* write a flow node: a scalar, [a, b, ...] or {} */
static void emit_flow(FILE *out, const hx_ynode *node)
{
  if (node->kind == HX_YSCALAR) {
    emit_text(out, node->text, node->plain);
    return;
  }
  if (node->kind == HX_YMAP) {
    fputs("{}", out);
    return;
  }
  fputc('[', out);
  for (int i = 0; i < node->n; i++) {
    fputs(i ? ", " : "", out);
    emit_flow(out, node->item[i]);
  }
  fputc(']', out);
}

static void emit_block(FILE *out, const hx_ynode *node, int indent);

/* write a value after "key:": on the same line in flow style, or as a block below */
static void emit_value(FILE *out, const hx_ynode *value, int indent)
{
  if (is_flow(value)) {
    fputc(' ', out);
    emit_flow(out, value);
    fputc('\n', out);
  } else {
    fputc('\n', out);
    emit_block(out, value, indent + 2);
  }
}

/* write "key: value" pairs of a mapping at indent; the first without indentation if inline */
static void emit_pairs(FILE *out, const hx_ynode *map, int indent, int first_inline)
{
  for (int i = 0; i < map->n; i++) {
    fprintf(out, "%*s", (i == 0 && first_inline) ? 0 : indent, "");
    emit_text(out, map->key[i], 1);
    fputc(':', out);
    emit_value(out, map->item[i], indent);
  }
}

/* write a block collection at indent */
static void emit_block(FILE *out, const hx_ynode *node, int indent)
{
  if (node->kind == HX_YMAP) {
    emit_pairs(out, node, indent, 0);
    return;
  }
  for (int i = 0; i < node->n; i++) {
    const hx_ynode *item = node->item[i];
    fprintf(out, "%*s- ", indent, "");
    if (is_flow(item)) {
      emit_flow(out, item);
      fputc('\n', out);
    } else if (item->kind == HX_YMAP) {
      emit_pairs(out, item, indent + 2, 1);
    } else {
      fputc('\n', out);
      emit_block(out, item, indent + 2);
    }
  }
}

/* 1 if path is one of paths; 2 if it is a proper prefix (at a dot) of one; else 0 */
static int path_role(const char *path, const char *const *paths, int n)
{
  size_t len = strlen(path);
  int role = 0;
  for (int i = 0; i < n; i++) {
    if (strcmp(paths[i], path) == 0)
      return 1;
    if (strncmp(paths[i], path, len) == 0 && paths[i][len] == '.')
      role = 2;
  }
  return role;
}

/* write the pairs of map (at prefix) that paths name, descending where a path goes deeper;
 * returns how many paths were written */
static int emit_subset_at(FILE *out, const hx_ynode *map, const char *prefix, const char *const *paths,
                          int n, int indent)
{
  int found = 0;
  for (int i = 0; i < map->n; i++) {
    const char *key = map->key[i];
    const hx_ynode *value = map->item[i];
    char path[512];
    snprintf(path, sizeof path, "%s%s%s", prefix, prefix[0] ? "." : "", key);
    int role = path_role(path, paths, n);
    if (role == 1) {
      fprintf(out, "%*s%s:", indent, "", key);
      emit_value(out, value, indent);
      found++;
    } else if (role == 2 && value->kind == HX_YMAP) {
      fprintf(out, "%*s%s:\n", indent, "", key);
      found += emit_subset_at(out, value, path, paths, n, indent + 2);
    }
  }
  return found;
}

/* write the parts of root named by paths */
int cli_yaml_emit_subset(FILE *out, const hx_ynode *root, const char *const *paths, int n_paths)
{
  return emit_subset_at(out, root, "", paths, n_paths, 0) == n_paths ? 0 : -1;
}
