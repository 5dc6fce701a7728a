/* cli_yaml: reading data files and writing scenario overlays with libfyaml, for the
 * subcommands that read YAML or JSON of their own (fit-geometry, report).
 *
 * Lines are 1-based, as in every "FILE:LINE: KEY: message" of the project. Scenario keys are
 * dotted with [i] indices, as `--set` takes them: "arm.joints[2].origin[0]".
 */
#ifndef CLI_YAML_H
#define CLI_YAML_H

#include <libfyaml.h>
#include <stddef.h>
#include <stdio.h>

/* the value of key in a mapping (NULL if absent or map is not a mapping); *line gets the
 * line of the key, when line is not NULL and the key is there */
struct fy_node *cli_yaml_get(struct fy_node *map, const char *key, int *line);

/* line of a node: its own for a scalar, that of its first scalar for a collection; 0 if none */
int cli_yaml_line(struct fy_node *node);

/* the text of a scalar node into buf (NULL if node is not a scalar) */
const char *cli_yaml_text(struct fy_node *node, char *buf, size_t len);

/* a finite number from a scalar node; 0, or -1 if it is not one */
int cli_yaml_number(struct fy_node *node, double *out);

/* the node at a dotted scenario key with [i] indices, or NULL */
struct fy_node *cli_yaml_at_key(struct fy_node *root, const char *key);

/* the part of a key that an overlay file must give whole: up to its first index, since a
 * sequence replaces its base's whole ("arm.joints[2].origin[0]" -> "arm.joints") */
void cli_yaml_overlay_unit(const char *key, char *unit, size_t len);

/* write, in block style with flow sequences of scalars, the parts of the mapping root named by
 * the dotted paths (each a whole subtree), keeping root's order; 0, or -1 if a path is absent */
int cli_yaml_emit_subset(FILE *out, struct fy_node *root, const char *const *paths, int n_paths);

#endif
