/* cli_proc: the launcher's child processes: spawn, watch, stop. */
#ifndef CLI_PROC_H
#define CLI_PROC_H

#include <sched.h>
#include <sys/types.h>

#define CLI_PROC_MAX 8
#define CLI_ARGV_MAX 96

typedef struct {
  const char *name;            /* service name ("clock", "plant", ...) */
  char exe[1024];              /* executable path */
  char *argv[CLI_ARGV_MAX];    /* argument vector, NULL-terminated (strings owned by the caller) */
  int argc;                    /* arguments so far */
  char log[1200];              /* file taking its stdout and stderr */
  pid_t pid;                   /* process id, 0 before the spawn */
  int running;                 /* 1 until it has been reaped */
  int status;                  /* wait status once reaped */
  double t_exit;               /* monotonic s when it was reaped */
  int pinned;                  /* 1: it runs on `cpus` only (hexsim run --pin) */
  cpu_set_t cpus;              /* the CPUs it may run on, when pinned */
} cli_proc;

/* monotonic time, s */
double cli_now(void);

/* find the executable of a service: in the install's libexec folder, or beside hexsim in the
 * build tree (hx_install_find_exe); 0, or -1 */
int cli_proc_find(const char *service_exe, char *path, size_t len);

/* append one argument */
void cli_proc_arg(cli_proc *p, char *arg);

/* start the process with its output appended to p->log; it receives SIGTERM if the launcher dies; 0 or -1 */
int cli_proc_spawn(cli_proc *p);

/* reap every child that has ended; returns how many were reaped now */
int cli_proc_reap(cli_proc *procs, int n);

/* number of processes still running */
int cli_proc_running(const cli_proc *procs, int n);

#define CLI_GROUP_GRACE 1.0   /* s between SIGTERM and SIGKILL to what a child left behind */

/* send sig to every process still running, and to what each started (its process group); with
 * SIGTERM also SIGCONT, so that a stopped one acts on it */
void cli_proc_signal_all(cli_proc *procs, int n, int sig);

/* once the children have been reaped: end what they left behind (a --controller-cmd's own
 * children), SIGTERM to each child's process group, SIGKILL CLI_GROUP_GRACE s later */
void cli_proc_end_groups(cli_proc *procs, int n);

/* 1 if the process ended with exit status 0 */
int cli_proc_ok(const cli_proc *p);

/* "exit status 2" or "killed by SIGKILL": how the process ended */
void cli_proc_describe(const cli_proc *p, char *buf, size_t len);

#endif
