/* cli_yaml: what the subcommands that read data files of their own (fit-geometry, report) need
 * beyond the YAML layer (common/yaml): quiet scalar probes, and scenario overlays written back.
 *
 * Files are read with hx_yload_file into hx_ynode trees, so every message is the layer's
 * "FILE:LINE: KEY: message". Scenario keys are dotted with [i] indices, as `--set` takes them:
 * "arm.joints[2].origin[0]" (hx_yat_path finds one).
 */
#ifndef CLI_YAML_H
#define CLI_YAML_H

#include <stddef.h>
#include <stdio.h>

#include "hx_ytree.h"

/* the text of a scalar node into buf (NULL if node is NULL or not a scalar) */
const char *cli_yaml_text(const hx_ynode *node, char *buf, size_t len);

/* a finite number from a scalar node, without a message; 0, or -1 if it is not one */
int cli_yaml_number(const hx_ynode *node, double *out);

/* the part of a key that an overlay file must give whole: up to its first index, since a
 * sequence replaces its base's whole ("arm.joints[2].origin[0]" -> "arm.joints") */
void cli_yaml_overlay_unit(const char *key, char *unit, size_t len);

/* write, in block style with flow sequences of scalars, the parts of the mapping root named by
 * the dotted paths (each a whole subtree), keeping root's order; 0, or -1 if a path is absent */
int cli_yaml_emit_subset(FILE *out, const hx_ynode *root, const char *const *paths, int n_paths);

#endif
