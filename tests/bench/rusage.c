/* bench/rusage: run one program and record what it cost (not a test; meson builds it, does not
 * run it). tests/bench/concurrency puts it in front of every service of a run.
 *
 * usage: bench-rusage FILE PROGRAM [ARG...]
 * Runs PROGRAM with ARGs as its child and, once it has ended, writes one line to FILE: its user
 * and system CPU time (s), its peak resident memory (KiB; the kernel's high-water mark, VmHWM
 * at exit) and its voluntary and involuntary context switches, from wait4(). Exits as the program did (its status, or its signal), so the
 * launcher sees the service's own outcome. SIGINT, SIGTERM and SIGHUP are passed on to the
 * program; should this process die, the program gets SIGTERM (as a service whose launcher
 * died does).
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* the program's pid, for the forwarding handler */
static volatile sig_atomic_t child_pid;

/* signal handler: pass the signal on to the program */
static void forward(int sig)
{
  if (child_pid > 0)
    kill((pid_t)child_pid, sig);
}

/* s of a timeval */
static double seconds(struct timeval t)
{
  return (double)t.tv_sec + 1e-6 * (double)t.tv_usec;
}

/* write the cost line of ru to path; 0, or -1 with a message */
static int write_cost(const char *path, const struct rusage *ru)
{
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "bench-rusage: cannot create %s: %s\n", path, strerror(errno));
    return -1;
  }
  int bad = fprintf(f, "%.6f %.6f %ld %ld %ld\n", seconds(ru->ru_utime), seconds(ru->ru_stime),
                    ru->ru_maxrss, ru->ru_nvcsw, ru->ru_nivcsw) < 0;
  bad |= fclose(f) != 0;
  if (bad)
    fprintf(stderr, "bench-rusage: cannot write %s: %s\n", path, strerror(errno));
  return bad ? -1 : 0;
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: bench-rusage FILE PROGRAM [ARG...]\n");
    return 127;
  }
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) {
    fprintf(stderr, "bench-rusage: fork: %s\n", strerror(errno));
    return 127;
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent)   /* this process died before prctl took effect */
      _exit(127);
    execv(argv[2], argv + 2);
    fprintf(stderr, "bench-rusage: cannot execute %s: %s\n", argv[2], strerror(errno));
    _exit(127);
  }
  child_pid = pid;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = forward;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
  int status;
  struct rusage ru;
  while (wait4(pid, &status, 0, &ru) < 0)
    if (errno != EINTR) {
      fprintf(stderr, "bench-rusage: wait4: %s\n", strerror(errno));
      return 127;
    }
  if (write_cost(argv[1], &ru) != 0)
    return 127;
  if (WIFSIGNALED(status)) {
    signal(WTERMSIG(status), SIG_DFL);
    raise(WTERMSIG(status));
    return 128 + WTERMSIG(status);
  }
  return WEXITSTATUS(status);
}
