/* cli_common: argument helpers shared by the subcommands. */
#include "cli.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* print "hexsim CMD: error: ..." to stderr */
void cli_error(const char *cmd, const char *fmt, ...)
{
  va_list ap;
  fprintf(stderr, "hexsim %s: error: ", cmd);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

/* add one --set item; returns 0, or -1 (with a message) when malformed or too many */
int cli_sets_add(cli_sets *sets, const char *cmd, const char *item)
{
  if (!strchr(item, '=') || item[0] == '=') {
    cli_error(cmd, "--set takes KEY=VALUE (got '%s')", item);
    return -1;
  }
  if (sets->n >= CLI_MAX_SETS) {
    cli_error(cmd, "at most %d --set options", CLI_MAX_SETS);
    return -1;
  }
  sets->item[sets->n++] = item;
  return 0;
}

/* parse "a,b,c" into at most max doubles; returns the count, or -1 on a malformed list */
int cli_parse_list(const char *text, double *out, int max)
{
  int n = 0;
  const char *p = text;
  if (*p == '\0')
    return 0;
  for (;;) {
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || errno != 0 || n >= max)
      return -1;
    out[n++] = v;
    while (*end == ' ')
      end++;
    if (*end == '\0')
      return n;
    if (*end != ',')
      return -1;
    p = end + 1;
  }
}

/* parse a positive integer; returns 0, or -1 if text is not one */
int cli_parse_count(const char *text, long *out)
{
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < 1)
    return -1;
  *out = v;
  return 0;
}
