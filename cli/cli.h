/* cli: the hexsim command line, one file per subcommand. */
#ifndef CLI_H
#define CLI_H

#include "hx_scenario.h"

#include <stdio.h>

#define CLI_MAX_SETS 64

/* the exit status of every subcommand, one meaning each (docs/running.md, "Exit status") */
enum {
  CLI_EXIT_OK = 0,      /* done: the run completed, the files written */
  CLI_EXIT_INPUT = 1,   /* bad input or a setup failure: a file or value read is wrong, nothing ran */
  CLI_EXIT_ABORT = 2,   /* a run started and did not complete (the reason is on stderr) */
  CLI_EXIT_SIGNAL = 3,  /* interrupted by SIGINT or SIGTERM */
  CLI_EXIT_USAGE = 4    /* the command line is wrong: unknown command or option, a bad option
                         * value, options that exclude each other; nothing was started */
};

/* a subcommand: its entry point gets argv from the subcommand's own name on */
typedef struct {
  const char *name;      /* as typed after `hexsim` */
  const char *summary;   /* one line for `hexsim --help` */
  int (*main)(int argc, char **argv);
} cli_command;

/* KEY=VALUE settings collected from repeated --set options */
typedef struct {
  const char *item[CLI_MAX_SETS]; /* each "KEY=VALUE", pointing into argv */
  int n;                          /* how many */
} cli_sets;

/* print "hexsim CMD: error: ..." to stderr */
void cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* add one --set item; returns 0, or -1 (with a message) when it has no '=' or there are too many */
int cli_sets_add(cli_sets *sets, const char *cmd, const char *item);

/* parse "a,b,c" into at most max doubles; returns the count, or -1 on a malformed list */
int cli_parse_list(const char *text, double *out, int max);

/* parse a positive integer; returns 0, or -1 if text is not one */
int cli_parse_count(const char *text, long *out);

/* one option of a subcommand: 0, 1 for --help, -1 on a usage error (with a message) */
typedef int (*cli_option_fn)(int ch, const char *arg, void *ctx);

struct option;

/* the options of argv (getopt_long, each to opt with ctx), then exactly one SCENARIO argument
 * (into *scenario) if want_scenario, else none; 0, 1 for --help, -1 on a usage error */
int cli_getopt(const char *cmd, int argc, char **argv, const struct option *longopts,
               cli_option_fn opt, void *ctx, int want_scenario, const char **scenario);

/* copy the file from to the file to (truncated); 0, or -1 with a message */
int cli_copy_file(const char *cmd, const char *from, const char *to);

/* mkdir -p: path and every missing folder above it; 0, or -1 (errno set) */
int cli_mkdirs(const char *path);

/* load a scenario with its --set items; 0, or 1 after printing the loader's message */
int cli_load_scenario(const char *path, const cli_sets *sets, hx_scenario *sc);

/* print "FILE:LINE: KEY: msg" for a key of a loaded scenario, at the file (or --set setting) and
 * line its value came from (the scenario loaded again from sc->path with sets; line 0 when the
 * key is absent) */
void cli_key_error(const hx_scenario *sc, const cli_sets *sets, const char *key, const char *msg);

/* 0 if the scenario's controller.name is an entry of the controller table, else -1 after
 * "FILE:LINE: controller.name: unknown controller 'NAME' (known: ...)" */
int cli_controller(const hx_scenario *sc, const cli_sets *sets);

/* --controller NAME: 0 if NAME is an entry of the controller table, added to sets as
 * controller.name=NAME (so that the scenario every runner and service loads names it); else -1
 * after "--controller: unknown controller 'NAME' (known: ...)" (one use per process) */
int cli_controller_option(const char *cmd, const char *name, cli_sets *sets);

/* the last non-empty line of a file (at most len - 1 characters of it), or "" */
void cli_last_line(const char *path, char *line, size_t len);

/* mkdir -p path; 0, or -1 with a message */
int cli_make_dirs(const char *cmd, const char *path);

/* run gnuplot on DIR/SCRIPT in DIR, its output to DIR/gnuplot.log; 0, or -1 with a message */
int cli_gnuplot(const char *cmd, const char *dir, const char *script);

/* write OUT/scenario.yaml (OUT created): the scenario with its settings, flattened as run;
 * 0, or -1 with a message */
int cli_prov_scenario(const char *cmd, const char *out, const char *scenario, const cli_sets *sets);

/* add to OUT/summary.json the controller that ran, the settings, which services this host ran
 * (only: the --only list, or NULL for every one) and on which DDS domain (not in process); 0, or
 * -1 with a message */
int cli_prov_summary(const char *cmd, const char *out, const char *controller, const cli_sets *sets,
                     int inprocess, const char *only, int domain);

/* the run subcommand */
int cli_run_main(int argc, char **argv);

/* the massprops subcommand */
int cli_massprops_main(int argc, char **argv);

/* the report subcommand */
int cli_report_main(int argc, char **argv);

/* write DIR/report.html (interactive plots, dygraphs copied into DIR/dygraphs/) from the output
 * folder of a run; quiet: no closing line. Returns 0, or -1 with a message on stderr naming the
 * file and what is missing */
int cli_report_write(const char *dir, int quiet);

/* print the loops' figures of a run folder as report.html shows them (step responses of the
 * loops that step, holds of the others, the same columns and rounding); 0, or -1 with a message */
int cli_report_table(const char *dir, FILE *out);

/* the pendulum subcommand */
int cli_pendulum_main(int argc, char **argv);

/* the fit-geometry subcommand */
int cli_fit_main(int argc, char **argv);

/* the tune subcommand */
int cli_tune_main(int argc, char **argv);

/* the compare subcommand */
int cli_compare_main(int argc, char **argv);

/* the export subcommand */
int cli_export_main(int argc, char **argv);

/* write a run folder's files as an MCAP file (out NULL: DIR/run.mcap); quiet: no closing line.
 * 0, or -1 with a message */
int cli_export_mcap(const char *dir, const char *out, int quiet);

/* the echo subcommand */
int cli_echo_main(int argc, char **argv);

/* the sweep subcommand */
int cli_sweep_main(int argc, char **argv);

/* the maps (DIR/maps/, PNG and SVG, by gnuplot) and DIR/sweep.html of a sweep's DIR/sweep.csv,
 * over the swept keys map ("KX,KY"; NULL: the first two); doc (NULL: none): also a Markdown page
 * with the maps beside it, naming the command (args[0..nargs), after `hexsim sweep`) that made
 * it. 0, or -1 with a message */
int cli_sweep_report(const char *dir, const char *map, const char *doc, char *const *args, int nargs);

/* the security subcommand */
int cli_security_main(int argc, char **argv);

#endif
