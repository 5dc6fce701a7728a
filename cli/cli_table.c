/* cli_table: a run's CSV file read whole (see the header). */
#include "cli_table.h"
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* split the header into names and units; the column count, or -1 */
static int table_header(char *line, cli_table *t)
{
  int n = 0;
  for (char *save = NULL, *cell = strtok_r(line, ",\r\n", &save); cell;
       cell = strtok_r(NULL, ",\r\n", &save)) {
    if (n == CLI_TABLE_COLS)
      return -1;
    char *open = strchr(cell, '[');
    size_t len = open ? (size_t)(open - cell) : strlen(cell);
    snprintf(t->name[n], sizeof t->name[n], "%.*s", (int)len, cell);
    snprintf(t->unit[n], sizeof t->unit[n], "%.*s", open ? (int)strcspn(open + 1, "]") : 1,
             open ? open + 1 : "-");
    n++;
  }
  return n;
}

/* parse one row of n numbers into v; 0, or -1 */
static int table_row(const char *line, int n, double *v)
{
  const char *p = line;
  for (int i = 0; i < n; i++) {
    char *end;
    errno = 0;
    v[i] = strtod(p, &end);
    if (end == p || errno == ERANGE || (*end != ',' && i < n - 1) ||
        (i == n - 1 && *end != '\n' && *end != '\r' && *end != '\0'))
      return -1;
    p = end + 1;
  }
  return 0;
}

int cli_table_load(const char *cmd, const char *dir, const char *file, cli_table *t)
{
  char path[1200];
  char *line = NULL;
  size_t cap = 0, rows_cap = 0;
  long lineno = 1;
  memset(t, 0, sizeof *t);
  snprintf(path, sizeof path, "%s/%s", dir, file);
  FILE *f = fopen(path, "r");
  if (!f) {
    cli_error(cmd, "%s: %s", path, strerror(errno));
    return -1;
  }
  int rc = -1;
  if (getline(&line, &cap, f) < 0 || (t->n_cols = table_header(line, t)) < 1) {
    cli_error(cmd, "%s:1: not a header of name[unit] cells", path);
    goto done;
  }
  while (getline(&line, &cap, f) > 0) {
    lineno++;
    if ((size_t)t->n_rows == rows_cap) {
      rows_cap = rows_cap ? 2 * rows_cap : 1024;
      double *v = realloc(t->v, rows_cap * (size_t)t->n_cols * sizeof *v);
      if (!v) {
        cli_error(cmd, "%s: out of memory", path);
        goto done;
      }
      t->v = v;
    }
    if (table_row(line, t->n_cols, t->v + (size_t)t->n_rows * (size_t)t->n_cols) != 0) {
      cli_error(cmd, "%s:%ld: not a row of %d numbers", path, lineno, t->n_cols);
      goto done;
    }
    t->n_rows++;
  }
  rc = 0;
done:
  free(line);
  fclose(f);
  if (rc != 0)
    cli_table_free(t);
  return rc;
}

int cli_table_col(const cli_table *t, const char *name)
{
  for (int i = 0; i < t->n_cols; i++)
    if (strcmp(t->name[i], name) == 0)
      return i;
  return -1;
}

double cli_table_at(const cli_table *t, long row, int col)
{
  return t->v[(size_t)row * (size_t)t->n_cols + (size_t)col];
}

void cli_table_free(cli_table *t)
{
  free(t->v);
  t->v = NULL;
  t->n_rows = 0;
}
