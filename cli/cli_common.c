/* cli_common: argument, file and gnuplot helpers shared by the subcommands. */
#include "cli.h"
#include "hx_ctl.h"
#include "hx_yoverlay.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

/* the last non-empty line of a file (at most len - 1 characters of it), or "" */
void cli_last_line(const char *path, char *line, size_t len)
{
  char buf[2048];
  line[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f)
    return;
  long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
  long from = size > (long)sizeof buf - 1 ? size - (long)sizeof buf + 1 : 0;
  size_t n = size > 0 && fseek(f, from, SEEK_SET) == 0 ? fread(buf, 1, sizeof buf - 1, f) : 0;
  fclose(f);
  buf[n] = '\0';
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r'))
    buf[--n] = '\0';
  char *start = strrchr(buf, '\n');
  snprintf(line, len, "%s", start ? start + 1 : buf);
}

/* print the first error line of gnuplot's log */
static void show_gnuplot_error(const char *cmd, const char *log)
{
  FILE *in = fopen(log, "r");
  char line[512], first[512] = "";
  while (in && fgets(line, sizeof line, in))
    if (!first[0] && (strstr(line, "rror") || strstr(line, "line ")))
      snprintf(first, sizeof first, "%s", line);
  if (in)
    fclose(in);
  first[strcspn(first, "\n")] = '\0';
  cli_error(cmd, "gnuplot failed%s%s; its messages are in %s", first[0] ? ": " : "", first, log);
}

/* run gnuplot on DIR/SCRIPT in DIR, its output to DIR/gnuplot.log; 0, or -1 with a message */
int cli_gnuplot(const char *cmd, const char *dir, const char *script)
{
  char log[PATH_MAX + 16];
  snprintf(log, sizeof log, "%s/gnuplot.log", dir);
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    cli_error(cmd, "cannot start gnuplot: %s", strerror(errno));
    return -1;
  }
  if (pid == 0) {
    FILE *out = chdir(dir) == 0 ? freopen("gnuplot.log", "w", stdout) : NULL;
    if (out && dup2(STDOUT_FILENO, STDERR_FILENO) >= 0)
      execlp("gnuplot", "gnuplot", script, (char *)NULL);
    _exit(127);
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      cli_error(cmd, "waiting for gnuplot: %s", strerror(errno));
      return -1;
    }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    cli_error(cmd, "gnuplot not found on PATH (Debian: apt-get install gnuplot-nox; see "
              "scripts/install-deps)");
    return -1;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    show_gnuplot_error(cmd, log);
    return -1;
  }
  return 0;
}

/* the options of argv, each given to opt; then the SCENARIO argument if want_scenario, or none */
int cli_getopt(const char *cmd, int argc, char **argv, const struct option *longopts,
               cli_option_fn opt, void *ctx, int want_scenario, const char **scenario)
{
  optind = 1;
  int ch;
  while ((ch = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
    int rc = opt(ch, optarg, ctx);
    if (rc != 0)
      return rc;
  }
  if (optind + (want_scenario ? 1 : 0) != argc) {
    if (want_scenario && optind == argc)
      cli_error(cmd, "a SCENARIO is required");
    else
      cli_error(cmd, "unexpected argument '%s'", argv[optind + (want_scenario ? 1 : 0)]);
    return -1;
  }
  if (want_scenario)
    *scenario = argv[optind];
  return 0;
}

int cli_copy_file(const char *cmd, const char *from, const char *to)
{
  FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
  char buf[65536];
  size_t n;
  int bad = !in || !out, err = errno;
  while (!bad && (n = fread(buf, 1, sizeof buf, in)) > 0)
    bad = fwrite(buf, 1, n, out) != n;
  if (bad && errno)
    err = errno;
  if (in)
    fclose(in);
  if (out && fclose(out) != 0)
    bad = 1;
  if (bad)
    cli_error(cmd, "cannot copy %s to %s: %s", from, to, strerror(err));
  return bad ? -1 : 0;
}

int cli_mkdirs(const char *path)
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

/* load a scenario with its --set items; 0, or 1 after printing the loader's message */
void cli_key_error(const hx_scenario *sc, const cli_sets *sets, const char *key, const char *msg)
{
  char out[1024] = "";
  hx_yld ld;
  hx_yld_init(&ld, out, sizeof out);
  hx_ynode *root = hx_yload_tree(&ld, sc->path, sets->item, sets->n);
  hx_ynode *n = root ? hx_yat_path(root, key) : NULL;
  if (n)
    hx_yerr_at(&ld, n->src, n->line, key, "%s", msg);
  else
    snprintf(out, sizeof out, "%s:0: %s: %s", sc->path, key, msg);
  fprintf(stderr, "%s\n", out);
  hx_yld_free(&ld);
}

int cli_controller(const hx_scenario *sc, const cli_sets *sets)
{
  char err[512];
  if (hx_ctl_check(sc->controller, err, sizeof err) == 0)
    return 0;
  cli_key_error(sc, sets, "controller.name", err);
  return -1;
}

int cli_controller_option(const char *cmd, const char *name, cli_sets *sets)
{
  static char set[HX_NAME_MAX + 32];
  char err[512];
  if (hx_ctl_check(name, err, sizeof err) != 0) {
    cli_error(cmd, "--controller: %s", err);
    return -1;
  }
  snprintf(set, sizeof set, "controller.name=%s", name);
  return cli_sets_add(sets, cmd, set);
}

int cli_load_scenario(const char *path, const cli_sets *sets, hx_scenario *sc)
{
  char err[1024];
  if (hx_scenario_load(path, sets->item, sets->n, sc, err, sizeof err) == 0)
    return 0;
  fprintf(stderr, "%s\n", err);
  return 1;
}

/* mkdir -p path; 0, or -1 with a message */
int cli_make_dirs(const char *cmd, const char *path)
{
  char buf[PATH_MAX];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
    cli_error(cmd, "path too long: %s", path);
    return -1;
  }
  for (char *p = buf + 1;; p++) {
    if (*p != '/' && *p != '\0')
      continue;
    char c = *p;
    *p = '\0';
    if (mkdir(buf, 0777) < 0 && errno != EEXIST) {
      cli_error(cmd, "cannot create %s: %s", buf, strerror(errno));
      return -1;
    }
    *p = c;
    if (c == '\0')
      return 0;
  }
}
