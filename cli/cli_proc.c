#define _GNU_SOURCE /* sigabbrev_np */
/* cli_proc: spawn the services as separate processes and watch them.
 *
 * Each child gets its own process group, so a Ctrl-C at the terminal reaches
 * only the launcher, which then stops the run in order (the clock first, so
 * every service hears "aborted" and the logger closes its files). Each child
 * also asks the kernel for SIGTERM should the launcher itself die, so no
 * service outlives it.
 */
#include "cli_proc.h"
#include "hx_install.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

double cli_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_proc_find(const char *service_exe, char *path, size_t len)
{
  return hx_install_find_exe(service_exe, path, len);
}

void cli_proc_arg(cli_proc *p, char *arg)
{
  if (p->argc < CLI_ARGV_MAX - 1) {
    p->argv[p->argc++] = arg;
    p->argv[p->argc] = NULL;
  }
}

/* in the child: own process group, death signal, output to the log, then exec */
static void child_exec(const cli_proc *p, pid_t parent)
{
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent)   /* the launcher died before prctl took effect */
    _exit(127);
  int fd = open(p->log, O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  int devnull = open("/dev/null", O_RDONLY);
  if (devnull >= 0) {
    dup2(devnull, STDIN_FILENO);
    close(devnull);
  }
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  /* before the exec, so that every thread the service makes inherits it */
  if (p->pinned && sched_setaffinity(0, sizeof p->cpus, &p->cpus) != 0)
    fprintf(stderr, "hexsim run: --pin: cannot place %s on its CPUs (%s); it runs unpinned\n",
            p->name, strerror(errno));
  /* nothing else of the launcher's: its DDS participant's sockets are not close-on-exec,
     and a service holding them would keep the launcher's ports bound */
  closefrom(STDERR_FILENO + 1);
  execv(p->exe, p->argv);
  fprintf(stderr, "hexsim run: cannot execute %s: %s\n", p->exe, strerror(errno));
  _exit(127);
}

int cli_proc_spawn(cli_proc *p)
{
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0)
    return -1;
  if (pid == 0)
    child_exec(p, parent);
  setpgid(pid, pid);   /* also from the parent, so there is no window before the child's own call */
  p->pid = pid;
  p->running = 1;
  return 0;
}

int cli_proc_reap(cli_proc *procs, int n)
{
  int reaped = 0;
  for (int i = 0; i < n; i++) {
    if (!procs[i].running)
      continue;
    int status;
    pid_t r = waitpid(procs[i].pid, &status, WNOHANG);
    if (r == procs[i].pid) {
      procs[i].running = 0;
      procs[i].status = status;
      procs[i].t_exit = cli_now();
      reaped++;
    }
  }
  return reaped;
}

int cli_proc_running(const cli_proc *procs, int n)
{
  int k = 0;
  for (int i = 0; i < n; i++)
    k += procs[i].running;
  return k;
}

void cli_proc_signal_all(cli_proc *procs, int n, int sig)
{
  for (int i = 0; i < n; i++)
    if (procs[i].running) {
      kill(-procs[i].pid, sig);   /* its group: what it started goes with it */
      if (sig == SIGTERM)
        kill(-procs[i].pid, SIGCONT);   /* a stopped process acts on SIGTERM only once resumed */
    }
}

/* 1 if any process of the group of a spawned child is left */
static int group_left(const cli_proc *p)
{
  return p->pid > 0 && kill(-p->pid, 0) == 0;
}

void cli_proc_end_groups(cli_proc *procs, int n)
{
  int left = 0;
  /* a group outlives its leader only while a member lives, so its id names no one else's */
  for (int i = 0; i < n; i++)
    if (!procs[i].running && group_left(&procs[i])) {
      kill(-procs[i].pid, SIGCONT);
      kill(-procs[i].pid, SIGTERM);
      left = 1;
    }
  for (double t_end = cli_now() + CLI_GROUP_GRACE; left && cli_now() < t_end;) {
    usleep(20000);
    left = 0;
    for (int i = 0; i < n; i++)
      left |= !procs[i].running && group_left(&procs[i]);
  }
  for (int i = 0; i < n; i++)
    if (!procs[i].running && group_left(&procs[i]))
      kill(-procs[i].pid, SIGKILL);
}

int cli_proc_ok(const cli_proc *p)
{
  return !p->running && WIFEXITED(p->status) && WEXITSTATUS(p->status) == 0;
}

void cli_proc_describe(const cli_proc *p, char *buf, size_t len)
{
  if (p->running) {
    snprintf(buf, len, "still running");
  } else if (WIFSIGNALED(p->status)) {
    const char *sig = sigabbrev_np(WTERMSIG(p->status));
    snprintf(buf, len, "killed by SIG%s", sig ? sig : "?");
  } else {
    snprintf(buf, len, "exit status %d", WEXITSTATUS(p->status));
  }
}
