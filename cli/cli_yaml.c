/* cli_yaml: libfyaml helpers for data files and scenario overlays (see cli_yaml.h). */
#include "cli_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the value of key in a mapping, with the line of the key */
struct fy_node *cli_yaml_get(struct fy_node *map, const char *key, int *line)
{
  if (!map || !fy_node_is_mapping(map))
    return NULL;
  struct fy_node_pair *pair = fy_node_mapping_lookup_pair_by_string(map, key, strlen(key));
  if (!pair)
    return NULL;
  if (line)
    *line = cli_yaml_line(fy_node_pair_key(pair));
  return fy_node_pair_value(pair);
}

/* line of a node, or of its first scalar */
int cli_yaml_line(struct fy_node *node)
{
  if (!node)
    return 0;
  if (fy_node_is_scalar(node)) {
    struct fy_token *tok = fy_node_get_scalar_token(node);
    const struct fy_mark *mark = tok ? fy_token_start_mark(tok) : NULL;
    return mark ? mark->line + 1 : 0;
  }
  void *it = NULL;
  if (fy_node_is_sequence(node)) {
    struct fy_node *item = fy_node_sequence_iterate(node, &it);
    return cli_yaml_line(item);
  }
  struct fy_node_pair *pair = fy_node_mapping_iterate(node, &it);
  return pair ? cli_yaml_line(fy_node_pair_key(pair)) : 0;
}

/* the text of a scalar node */
const char *cli_yaml_text(struct fy_node *node, char *buf, size_t len)
{
  size_t n;
  const char *s = node && fy_node_is_scalar(node) ? fy_node_get_scalar(node, &n) : NULL;
  if (!s)
    return NULL;
  snprintf(buf, len, "%.*s", (int)n, s);
  return buf;
}

/* a finite number from a scalar node */
int cli_yaml_number(struct fy_node *node, double *out)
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

/* the item of a sequence at index text "[i]" starting at *p; advances *p past ']' */
static struct fy_node *index_into(struct fy_node *seq, const char **p)
{
  char *end;
  long i = strtol(*p + 1, &end, 10);
  if (end == *p + 1 || *end != ']' || i < 0 || !seq || !fy_node_is_sequence(seq))
    return NULL;
  *p = end + 1;
  return fy_node_sequence_get_by_index(seq, (int)i);
}

/* the node at a dotted key with [i] indices */
struct fy_node *cli_yaml_at_key(struct fy_node *root, const char *key)
{
  struct fy_node *node = root;
  const char *p = key;
  while (node && *p) {
    size_t n = strcspn(p, ".[");
    if (n == 0)
      return NULL;
    char name[128];
    snprintf(name, sizeof name, "%.*s", (int)n, p);
    node = cli_yaml_get(node, name, NULL);
    p += n;
    while (node && *p == '[')
      node = index_into(node, &p);
    if (*p == '.')
      p++;
    else if (*p != '\0')
      return NULL;
  }
  return node;
}

/* the key up to its first index */
void cli_yaml_overlay_unit(const char *key, char *unit, size_t len)
{
  snprintf(unit, len, "%.*s", (int)strcspn(key, "["), key);
}

/* 1 if a scalar's text can be written plain (it was plain in its file) */
static int plain(struct fy_node *node)
{
  return fy_node_get_style(node) == FYNS_PLAIN || fy_node_get_style(node) == FYNS_ANY;
}

/* write a scalar: plain text as it was, anything else double-quoted */
static void emit_scalar(FILE *out, struct fy_node *node)
{
  size_t n;
  const char *s = fy_node_get_scalar(node, &n);
  if (plain(node) && n > 0) {
    fprintf(out, "%.*s", (int)n, s);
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
static int is_flow(struct fy_node *node)
{
  if (fy_node_is_scalar(node))
    return 1;
  void *it = NULL;
  if (fy_node_is_mapping(node))
    return fy_node_mapping_iterate(node, &it) == NULL;
  struct fy_node *item;
  while ((item = fy_node_sequence_iterate(node, &it)) != NULL)
    if (!is_flow(item))
      return 0;
  return 1;
}

/* write a flow node: a scalar, [a, b, ...] or {} */
static void emit_flow(FILE *out, struct fy_node *node)
{
  if (fy_node_is_scalar(node)) {
    emit_scalar(out, node);
    return;
  }
  if (fy_node_is_mapping(node)) {
    fputs("{}", out);
    return;
  }
  void *it = NULL;
  struct fy_node *item;
  fputc('[', out);
  for (int i = 0; (item = fy_node_sequence_iterate(node, &it)) != NULL; i++) {
    fputs(i ? ", " : "", out);
    emit_flow(out, item);
  }
  fputc(']', out);
}

static void emit_block(FILE *out, struct fy_node *node, int indent);

/* write "key: value" pairs of a mapping at indent; the first without indentation if inline */
static void emit_pairs(FILE *out, struct fy_node *map, int indent, int first_inline)
{
  void *it = NULL;
  struct fy_node_pair *pair;
  for (int i = 0; (pair = fy_node_mapping_iterate(map, &it)) != NULL; i++) {
    struct fy_node *value = fy_node_pair_value(pair);
    fprintf(out, "%*s", (i == 0 && first_inline) ? 0 : indent, "");
    emit_scalar(out, fy_node_pair_key(pair));
    fputc(':', out);
    if (is_flow(value)) {
      fputc(' ', out);
      emit_flow(out, value);
      fputc('\n', out);
    } else {
      fputc('\n', out);
      emit_block(out, value, indent + 2);
    }
  }
}

/* write a block collection at indent */
static void emit_block(FILE *out, struct fy_node *node, int indent)
{
  if (fy_node_is_mapping(node)) {
    emit_pairs(out, node, indent, 0);
    return;
  }
  void *it = NULL;
  struct fy_node *item;
  while ((item = fy_node_sequence_iterate(node, &it)) != NULL) {
    fprintf(out, "%*s- ", indent, "");
    if (is_flow(item)) {
      emit_flow(out, item);
      fputc('\n', out);
    } else if (fy_node_is_mapping(item)) {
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
static int emit_subset_at(FILE *out, struct fy_node *map, const char *prefix, const char *const *paths,
                          int n, int indent)
{
  void *it = NULL;
  struct fy_node_pair *pair;
  int found = 0;
  while ((pair = fy_node_mapping_iterate(map, &it)) != NULL) {
    char key[128], path[512];
    if (!cli_yaml_text(fy_node_pair_key(pair), key, sizeof key))
      continue;
    snprintf(path, sizeof path, "%s%s%s", prefix, prefix[0] ? "." : "", key);
    struct fy_node *value = fy_node_pair_value(pair);
    int role = path_role(path, paths, n);
    if (role == 1) {
      fprintf(out, "%*s%s:", indent, "", key);
      if (is_flow(value)) {
        fputc(' ', out);
        emit_flow(out, value);
        fputc('\n', out);
      } else {
        fputc('\n', out);
        emit_block(out, value, indent + 2);
      }
      found++;
    } else if (role == 2 && fy_node_is_mapping(value)) {
      fprintf(out, "%*s%s:\n", indent, "", key);
      found += emit_subset_at(out, value, path, paths, n, indent + 2);
    }
  }
  return found;
}

/* write the parts of root named by paths */
int cli_yaml_emit_subset(FILE *out, struct fy_node *root, const char *const *paths, int n_paths)
{
  return emit_subset_at(out, root, "", paths, n_paths, 0) == n_paths ? 0 : -1;
}
