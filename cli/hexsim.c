/* hexsim: the command-line front end of the co-simulation.
 *
 * `hexsim CMD ...` dispatches to one subcommand; each has its own --help.
 */
#include "cli.h"
#include "hx_install.h"

#include <string.h>

static const cli_command commands[] = {
  {"run", "run a scenario as a co-simulation of separate processes over DDS", cli_run_main},
  {"massprops", "mass, CG and inertia of a scenario's vehicle at a pose, or over the arm's workspace",
   cli_massprops_main},
  {"report", "plots and an HTML report of a run's output folder", cli_report_main},
  {"pendulum", "a moment of inertia from a compound-pendulum swing period", cli_pendulum_main},
  {"fit-geometry", "fit a scenario's unknown dimensions to the paper's Tables 2 and 3", cli_fit_main},
  {"tune", "Ziegler-Nichols tuning of one of a scenario's PID loops", cli_tune_main},
  {"compare", "run a scenario once per controller over DDS and tabulate their figures", cli_compare_main},
  {"export", "a run's output folder as an MCAP file for Foxglove and other viewers", cli_export_main},
  {"echo", "print a running co-simulation's samples of one topic, as they come", cli_echo_main},
  {"sweep", "run a scenario in process over a grid of settings: figures and stability envelope",
   cli_sweep_main},
  {"security", "generate a DDS Security set: CA, identities, governance, permissions", cli_security_main},
};
static const int n_commands = (int)(sizeof commands / sizeof commands[0]);

/* print the top-level usage */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim COMMAND [OPTIONS] ...\n"
          "\n"
          "A co-simulation of a hexacopter carrying a robotic arm.\n"
          "\n"
          "commands:\n");
  for (int i = 0; i < n_commands; i++)
    fprintf(out, "  %-12s %s\n", commands[i].name, commands[i].summary);
  fprintf(out,
          "\n"
          "`hexsim COMMAND --help` describes one command. See README.md and docs/.\n");
}

/* find a subcommand by name */
static const cli_command *find_command(const char *name)
{
  for (int i = 0; i < n_commands; i++)
    if (strcmp(commands[i].name, name) == 0)
      return &commands[i];
  return NULL;
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    if (argc > 2 && strcmp(argv[1], "help") == 0) {
      const cli_command *c = find_command(argv[2]);
      if (c) {
        char *sub[] = {argv[2], "--help", NULL};
        return c->main(2, sub);
      }
    }
    usage(stdout);
    return 0;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("hexsim %s (commit %s)\n", hx_version(), hx_commit());
    return 0;
  }
  const cli_command *c = find_command(argv[1]);
  if (!c) {
    fprintf(stderr, "hexsim: error: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  return c->main(argc - 1, argv + 1);
}
