/* cli_table: a run's CSV file (hx_records: a header of "name[unit]" cells, then rows of numbers)
 * read whole into memory. */
#ifndef CLI_TABLE_H
#define CLI_TABLE_H

#include <stddef.h>

#define CLI_TABLE_COLS 128   /* most columns a file may have */

/* one CSV file */
typedef struct {
  int n_cols;                          /* columns */
  char name[CLI_TABLE_COLS][48];       /* each column's name ("pos_c_x") */
  char unit[CLI_TABLE_COLS][24];       /* and unit ("m", "-" for none) */
  long n_rows;                         /* rows of numbers */
  double *v;                           /* n_rows x n_cols, row-major (malloc'd) */
} cli_table;

/* read dir/file; 0, or -1 with a message naming the file and line */
int cli_table_load(const char *cmd, const char *dir, const char *file, cli_table *t);
/* the index of a column by name, or -1 */
int cli_table_col(const cli_table *t, const char *name);
/* the value at a row and column */
double cli_table_at(const cli_table *t, long row, int col);
/* free the rows */
void cli_table_free(cli_table *t);

#endif
