#define _GNU_SOURCE /* nftw, strsignal */
/* cli_sweep: `hexsim sweep`, a scenario over a grid of settings, one row of figures per point.
 *
 * Local: every point is one fresh process (a fork of this one) that runs the point in process
 * (hx_sweep_run, over hx_cosim) and hands its row back through a pipe; at most -j of them at a
 * time. The parent appends each row to OUT/sweep.csv with one write as it arrives, so an
 * interrupted sweep keeps every finished row and a rerun skips them; once every point has its
 * row the file is rewritten in point order (the same file a cluster run collects).
 *
 * Slurm: --slurm writes OUT/points.csv (every point's id and settings) and a job script, and
 * submits it as a job array; task I of T runs the points whose id is I modulo T, as a local
 * sweep does, into OUT/tasks/task-I.csv. --collect OUT checks every point has its row, names the
 * tasks that left some out (--resubmit sends them again) and writes OUT/sweep.csv.
 */
#include "cli.h"
#include "cli_yaml.h"
#include "hx_ctl.h"
#include "hx_install.h"
#include "hx_records.h"
#include "hx_sweep.h"
#include "hx_yoverlay.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CMD "sweep"
#define PATH_BUF (PATH_MAX + 64)   /* a folder given by the user and a file name in it */
#define MAX_JOBS 256
#define ROWS_NAME "sweep.csv"

/* the options */
typedef struct {
  const char *scenario;         /* SCENARIO */
  cli_sets sets;                /* --set, under every point's settings */
  hx_sweep_spec *spec;          /* --grid, --controllers, --random, --seed */
  const char *grid_text[HX_SWEEP_MAX_AXES]; /* each --grid as given, for the job script */
  const char *ctl_text;         /* --controllers as given */
  long jobs;                    /* -j: points at a time */
  const char *out;              /* --out */
  int keep;                     /* --keep: keep every point's run folder */
  int slurm;                    /* --slurm */
  const char *partition;        /* --partition */
  long tasks;                   /* --tasks */
  int wait;                     /* --wait */
  const char *collect;          /* --collect DIR */
  int resubmit;                 /* --resubmit */
  long task;                    /* --task I (of --tasks): one array task's share; -1: all */
  const char *map;              /* --map KX,KY */
  const char *doc;              /* --doc FILE */
  int no_report;                /* --no-report */
  const char *row_dir;          /* --row DIR: print the row of a finished run folder */
  char **command;               /* the command's own arguments, for the generated document */
  int n_command;                /* how many */
} sweep_opts;

/* set by SIGINT / SIGTERM: start no new point, keep the rows of those running */
static volatile sig_atomic_t stop_requested;

/* the signal handler */
static void on_stop(int sig)
{
  (void)sig;
  stop_requested = 1;
}

/* print the usage */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim sweep SCENARIO --grid KEY=V1,V2,... --grid KEY=LO:HI:N ... [--set KEY=VALUE]\n"
          "                    [--controllers LIST] [--random N [--seed S]] [-j N] [--out DIR] [--keep]\n"
          "                    [--map KX,KY] [--doc FILE] [--no-report]\n"
          "                    [--slurm [--partition P] [--tasks N] [--wait]]\n"
          "       hexsim sweep --collect DIR [--resubmit [--wait]] [--map KX,KY] [--doc FILE]\n"
          "       hexsim sweep SCENARIO --row RUNDIR [--set KEY=VALUE ...]\n"
          "\n"
          "Run SCENARIO in process at every point of a grid of settings, on every core, and write one\n"
          "row per point to DIR/sweep.csv: the point's settings, its controller, how the run ended\n"
          "(completed, aborted with the reason, refused with the loader's message) and its figures over\n"
          "the whole run, with the margin of the scenario's `envelope:` (largest figure / limit; <= 1\n"
          "passes). A rerun with the same grid skips the points that have a row. Then DIR/maps/ (a\n"
          "heatmap per controller over two swept keys, PNG and SVG, the envelope's edge drawn) and\n"
          "DIR/sweep.html.\n"
          "\n"
          "  --grid KEY=V1,V2,...   sweep a scenario key over these values (YAML text each)\n"
          "  --grid KEY=LO:HI:N     ... over N values evenly spaced from LO to HI\n"
          "  --controllers LIST     run every point with each of these controllers: NAME, or\n"
          "                         LABEL=NAME+KEY=VALUE+... (as cascade-mp=cascade+cascade.use_massprops=true)\n"
          "  --random N             N random points instead of the grid (a LO:HI:N axis drawn uniformly\n"
          "                         in [LO, HI], a list axis one of its values), each with every controller\n"
          "  --seed S               seed of the random points (default 1)\n"
          "  --set KEY=VALUE        a setting under every point's (repeatable)\n"
          "  -j, --jobs N           points at a time (default: the cores online)\n"
          "  --out DIR              output folder (default sweep-NAME, NAME the scenario's)\n"
          "  --keep                 keep every point's run folder (DIR/runs/ID)\n"
          "  --map KX,KY            the two swept keys of the maps (default: the first two --grid keys)\n"
          "  --doc FILE             also write FILE (Markdown): where each controller's envelope ends,\n"
          "                         with the maps beside it in FILE's folder\n"
          "  --no-report            no maps and no sweep.html\n"
          "  --slurm                submit the points as a Slurm job array (sbatch --array) instead\n"
          "  --partition P          ... to this partition\n"
          "  --tasks N              ... of N tasks (default 4, at most the points)\n"
          "  --wait                 wait for the array, then collect its rows\n"
          "  --collect DIR          gather a Slurm sweep's rows into DIR/sweep.csv; names failed tasks\n"
          "  --resubmit             with --collect: submit the failed tasks again\n"
          "  --row RUNDIR           print the outcome part of a row for a finished run folder\n"
          "                         (as `hexsim run --inprocess --out RUNDIR` left it)\n");
}

enum {
  O_GRID = 1000, O_CONTROLLERS, O_RANDOM, O_SEED, O_SET, O_OUT, O_KEEP, O_MAP, O_DOC, O_NO_REPORT,
  O_SLURM, O_PARTITION, O_TASKS, O_WAIT, O_COLLECT, O_RESUBMIT, O_TASK, O_ROW
};

/* one option; 0, 1 for --help, -1 on a usage error */
static int sweep_option(int ch, const char *arg, void *ctx)
{
  sweep_opts *o = ctx;
  char err[512];
  long v;
  switch (ch) {
  case 'h': usage(stdout); return 1;
  case O_GRID:
    if (hx_sweep_add_axis(o->spec, arg, err, sizeof err) < 0) {
      cli_error(CMD, "--grid %s", err);
      return -1;
    }
    o->grid_text[o->spec->n_axes - 1] = arg;
    return 0;
  case O_CONTROLLERS:
    if (o->ctl_text || hx_sweep_add_controllers(o->spec, arg, err, sizeof err) < 0) {
      cli_error(CMD, "%s", o->ctl_text ? "--controllers given twice" : err);
      return -1;
    }
    // an unknown controller is refused before anything runs, as every runner refuses it
    for (int i = 0; i < o->spec->n_ctl; i++)
      if (hx_ctl_check(o->spec->ctl[i].set[0] + strlen(HX_SWEEP_CTL_KEY "="), err, sizeof err) < 0) {
        cli_error(CMD, "--controllers: %s", err);
        return -1;
      }
    o->ctl_text = arg;
    return 0;
  case O_SET: return cli_sets_add(&o->sets, CMD, arg);
  case O_OUT: o->out = arg; return 0;
  case O_KEEP: o->keep = 1; return 0;
  case O_MAP: o->map = arg; return 0;
  case O_DOC: o->doc = arg; return 0;
  case O_NO_REPORT: o->no_report = 1; return 0;
  case O_SLURM: o->slurm = 1; return 0;
  case O_PARTITION: o->partition = arg; return 0;
  case O_WAIT: o->wait = 1; return 0;
  case O_COLLECT: o->collect = arg; return 0;
  case O_RESUBMIT: o->resubmit = 1; return 0;
  case O_ROW: o->row_dir = arg; return 0;
  case O_TASK: case O_SEED:
    // a task number or a seed may be 0
    if (cli_parse_count(arg, &v) < 0 && strcmp(arg, "0") != 0) {
      cli_error(CMD, "%s takes a whole number >= 0 (got '%s')", ch == O_TASK ? "--task" : "--seed", arg);
      return -1;
    }
    if (ch == O_TASK)
      o->task = strcmp(arg, "0") == 0 ? 0 : v;
    else
      o->spec->seed = strcmp(arg, "0") == 0 ? 0 : (uint64_t)v;
    return 0;
  case 'j': case O_RANDOM: case O_TASKS:
    if (cli_parse_count(arg, &v) < 0) {
      cli_error(CMD, "%s takes a positive integer (got '%s')", ch == 'j' ? "-j" : ch == O_RANDOM ? "--random" :
                "--tasks", arg);
      return -1;
    }
    if (ch == 'j')
      o->jobs = v > MAX_JOBS ? MAX_JOBS : v;
    else if (ch == O_RANDOM)
      o->spec->random = v;
    else
      o->tasks = v;
    return 0;
  default: return -1;
  }
}

/* parse argv; 0, 1 for --help, -1 on a usage error */
static int parse(int argc, char **argv, sweep_opts *o)
{
  static const struct option longopts[] = {
    {"grid", required_argument, NULL, O_GRID},       {"controllers", required_argument, NULL, O_CONTROLLERS},
    {"random", required_argument, NULL, O_RANDOM},   {"seed", required_argument, NULL, O_SEED},
    {"set", required_argument, NULL, O_SET},         {"jobs", required_argument, NULL, 'j'},
    {"out", required_argument, NULL, O_OUT},         {"keep", no_argument, NULL, O_KEEP},
    {"map", required_argument, NULL, O_MAP},         {"doc", required_argument, NULL, O_DOC},
    {"no-report", no_argument, NULL, O_NO_REPORT},   {"slurm", no_argument, NULL, O_SLURM},
    {"partition", required_argument, NULL, O_PARTITION}, {"tasks", required_argument, NULL, O_TASKS},
    {"wait", no_argument, NULL, O_WAIT},             {"collect", required_argument, NULL, O_COLLECT},
    {"resubmit", no_argument, NULL, O_RESUBMIT},     {"task", required_argument, NULL, O_TASK},
    {"row", required_argument, NULL, O_ROW},         {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0}};
  optind = 1;
  int ch;
  while ((ch = getopt_long(argc, argv, "hj:", longopts, NULL)) != -1) {
    int rc = ch == '?' ? -1 : sweep_option(ch, optarg, o);
    if (rc != 0)
      return rc;
  }
  // one SCENARIO, unless collecting
  int nrest = argc - optind;
  if (o->collect ? nrest != 0 : nrest != 1) {
    cli_error(CMD, o->collect ? "--collect takes no SCENARIO" : "a SCENARIO is required");
    return -1;
  }
  o->scenario = o->collect ? NULL : argv[optind];
  o->n_command = argc;
  if (o->resubmit && !o->collect) {
    cli_error(CMD, "--resubmit goes with --collect DIR");
    return -1;
  }
  if (o->spec->random > 0 && o->spec->n_axes == 0) {
    cli_error(CMD, "--random needs a --grid to draw from");
    return -1;
  }
  return 0;
}

/* ------------------------------------------------------------ files */

/* remove one entry of a tree (nftw) */
static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st, (void)flag, (void)ftw;
  return remove(path);
}

/* rm -r path */
static void remove_tree(const char *path)
{
  nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* write all of buf to fd; 0 or -1 */
static int write_all(int fd, const char *buf, size_t n)
{
  while (n > 0) {
    ssize_t w = write(fd, buf, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return -1;
    buf += w;
    n -= (size_t)w;
  }
  return 0;
}

/* the rows of a sweep's file, by point id: the last complete row of each */
typedef struct {
  long n;                       /* points of the sweep */
  char **row;                   /* [n], malloc'd rows with their newline, NULL: none yet */
  char header[HX_SWEEP_ROW_MAX]; /* the file's header, "" if none was read */
} row_set;

/* an empty set for n points; 0 or -1 */
static int rows_init(row_set *rs, long n)
{
  memset(rs, 0, sizeof *rs);
  rs->n = n;
  rs->row = calloc((size_t)n, sizeof *rs->row);
  return rs->row ? 0 : -1;
}

/* free a set */
static void rows_free(row_set *rs)
{
  for (long i = 0; rs->row && i < rs->n; i++)
    free(rs->row[i]);
  free(rs->row);
}

/* the key part "id,values...,controller," of point id */
static int point_key(const hx_sweep_spec *sp, long id, char *buf, size_t len)
{
  hx_sweep_point pt;
  hx_sweep_point_of(sp, id, &pt);
  return hx_sweep_row_key(sp, &pt, buf, len);
}

/* 1 if the row's status is crashed (run again on a rerun) */
static int row_crashed(const char *row, size_t key_len)
{
  return strncmp(row + key_len, "crashed,", 8) == 0;
}

/* read path's rows into rs; keys: each point's key part (NULL: not checked). A missing file is no
 * rows; a cut last line (the sweep was killed while writing it) is dropped and the file truncated
 * to its last whole row. 0, or -1 with a message (another header, a row of another point) */
static int rows_read(row_set *rs, const char *path, const hx_sweep_spec *sp, const char *want_header)
{
  FILE *f = fopen(path, "r+");
  if (!f)
    return errno == ENOENT ? 0 : (cli_error(CMD, "cannot read %s: %s", path, strerror(errno)), -1);
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0, good_end = 0;
  ssize_t len;
  int rc = 0;
  while (rc == 0 && (len = getline(&line, &cap, f)) > 0) {
    lineno++;
    if (line[len - 1] != '\n')
      break;
    good_end = ftell(f);
    if (lineno == 1) {
      if (want_header && strcmp(line, want_header) != 0) {
        cli_error(CMD, "%s:1: this file has other columns than this sweep's (another grid? give another --out)",
                  path);
        rc = -1;
      }
      snprintf(rs->header, sizeof rs->header, "%s", line);
      continue;
    }
    long id = hx_sweep_row_id(line);
    char key[HX_SWEEP_ROW_MAX];
    int kl = id >= 0 && id < rs->n && sp ? point_key(sp, id, key, sizeof key) : -1;
    if (sp && (kl < 0 || strncmp(line, key, (size_t)kl) != 0)) {
      cli_error(CMD, "%s:%ld: not a row of this sweep's point %ld (another grid? give another --out)", path,
                lineno, id);
      rc = -1;
    } else if (id >= 0 && id < rs->n) {
      free(rs->row[id]);
      rs->row[id] = strdup(line);
    }
  }
  free(line);
  if (rc == 0 && ftell(f) != good_end && ftruncate(fileno(f), good_end) < 0)
    rc = (cli_error(CMD, "cannot cut the partial last row of %s: %s", path, strerror(errno)), -1);
  fclose(f);
  return rc;
}

/* write the set in point order (header first) to path, through a temporary file; 0 or -1 */
static int rows_write(const row_set *rs, const char *path)
{
  char tmp[PATH_BUF];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  int bad = !f || fputs(rs->header, f) < 0;
  for (long i = 0; !bad && i < rs->n; i++)
    bad = rs->row[i] && fputs(rs->row[i], f) < 0;
  if (f && fclose(f) != 0)
    bad = 1;
  if (bad || rename(tmp, path) < 0) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* ------------------------------------------------------------ progress */

/* the progress line's state */
typedef struct {
  int tty;                      /* 1: stderr is a terminal */
  long total, done, todo;       /* points of the sweep, with a row, to run now */
  long ran;                     /* run now so far */
  struct timespec t0;           /* when this run began */
} progress;

/* seconds since p->t0 */
static double elapsed(const progress *p)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - p->t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - p->t0.tv_nsec);
}

/* "h:mm:ss" or "m:ss" */
static void fmt_time(double s, char *buf, size_t len)
{
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

/* redraw the progress line (a terminal only) */
static void progress_show(const progress *p, int last)
{
  if (!p->tty)
    return;
  char el[32], eta[32] = "?";
  double e = elapsed(p);
  fmt_time(e, el, sizeof el);
  if (p->ran > 0)
    fmt_time(e / (double)p->ran * (double)(p->todo - p->ran), eta, sizeof eta);
  fprintf(stderr, "\rsweep: %ld/%ld points (%.0f%%), %s elapsed, ETA %s   %s", p->done + p->ran, p->total,
          100.0 * (double)(p->done + p->ran) / (double)(p->total > 0 ? p->total : 1), el, eta, last ? "\n" : "");
}

/* ------------------------------------------------------------ running points */

/* one running point */
typedef struct {
  pid_t pid;                    /* its process, 0: a free slot */
  int fd;                       /* read end of its row's pipe */
  long id;                      /* the point */
} worker;

/* the child: run point id and write its row to fd; never returns */
static void child_run(const sweep_opts *o, long id, int fd)
{
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  hx_sweep_point pt;
  hx_sweep_result res;
  char dir[PATH_BUF], kept[PATH_BUF], row[HX_SWEEP_ROW_MAX];
  hx_sweep_point_of(o->spec, id, &pt);
  // a folder of this process's own: a killed sweep's orphans never share one with a rerun
  snprintf(dir, sizeof dir, "%s/runs/%ld.%ld", o->out, id, (long)getpid());
  snprintf(kept, sizeof kept, "%s/runs/%ld", o->out, id);
  hx_sweep_run(o->scenario, o->sets.item, o->sets.n, &pt, dir, &res);
  int n = hx_sweep_row(o->spec, &pt, &res, row, sizeof row);
  if (o->keep) {
    remove_tree(kept);
    rename(dir, kept);
  }
  remove_tree(dir);
  _exit(n > 0 && write_all(fd, row, (size_t)n) == 0 ? 0 : 3);
}

/* start point id in slot w; 0 or -1 */
static int worker_start(const sweep_opts *o, worker *w, long id, const worker *all, int nall)
{
  int pfd[2];
  if (pipe(pfd) < 0) {
    cli_error(CMD, "pipe: %s", strerror(errno));
    return -1;
  }
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    cli_error(CMD, "fork: %s", strerror(errno));
    close(pfd[0]);
    close(pfd[1]);
    return -1;
  }
  if (pid == 0) {
    for (int i = 0; i < nall; i++)
      if (all[i].pid)
        close(all[i].fd);
    close(pfd[0]);
    child_run(o, id, pfd[1]);
  }
  close(pfd[1]);
  w->pid = pid;
  w->fd = pfd[0];
  w->id = id;
  return 0;
}

/* the row a finished worker left (a crashed row if it left none); 0, or 1 if it was stopped by the
 * sweep's own interruption (no row: the point runs again on a rerun) */
static int worker_row(const sweep_opts *o, worker *w, int status, char *row, size_t len)
{
  size_t n = 0;
  ssize_t r;
  while (n + 1 < len && ((r = read(w->fd, row + n, len - 1 - n)) > 0 || (r < 0 && errno == EINTR)))
    n += r > 0 ? (size_t)r : 0;
  close(w->fd);
  row[n] = '\0';
  if (n > 0 && row[n - 1] == '\n' && hx_sweep_row_id(row) == w->id)
    return 0;
  if (stop_requested)
    return 1;
  hx_sweep_point pt;
  hx_sweep_result res;
  memset(&res, 0, sizeof res);
  res.status = HX_SWEEP_CRASHED;
  if (WIFSIGNALED(status))
    snprintf(res.reason, sizeof res.reason, "the point's process died of signal %d (%s)", WTERMSIG(status),
             strsignal(WTERMSIG(status)));
  else
    snprintf(res.reason, sizeof res.reason, "the point's process exited %d without a row",
             WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  hx_sweep_point_of(o->spec, w->id, &pt);
  return hx_sweep_row(o->spec, &pt, &res, row, len) > 0 ? 0 : 1;
}

/* run points ids[0..n) at most o->jobs at a time, appending each row to fd; 0, or -1 on a
 * write error; stop_requested ends it early (the running points still finish) */
static int run_points(const sweep_opts *o, const long *ids, long n, int fd, progress *pg)
{
  worker w[MAX_JOBS];
  int running = 0, bad = 0;
  long next = 0;
  memset(w, 0, sizeof w);
  while (running > 0 || (next < n && !stop_requested && !bad)) {
    for (int i = 0; i < o->jobs && next < n && !stop_requested && !bad; i++)
      if (!w[i].pid) {
        if (worker_start(o, &w[i], ids[next], w, (int)o->jobs) < 0)
          bad = 1;
        else
          next++, running++;
      }
    int status;
    pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR)
        continue;
      break;
    }
    for (int i = 0; i < o->jobs; i++)
      if (w[i].pid == pid) {
        char row[HX_SWEEP_ROW_MAX];
        if (worker_row(o, &w[i], status, row, sizeof row) == 0) {
          if (write_all(fd, row, strlen(row)) < 0 && !bad) {
            cli_error(CMD, "writing a row: %s", strerror(errno));
            bad = 1;
          }
          pg->ran++;
          progress_show(pg, 0);
        }
        w[i].pid = 0;
        running--;
      }
  }
  return bad ? -1 : 0;
}

/* ------------------------------------------------------------ a local sweep, or one task */

/* the points to run: those of task (all if task < 0, of tasks) without a finished row */
static long *todo_ids(const sweep_opts *o, const row_set *rs, long *n_todo, long *n_done)
{
  char key[HX_SWEEP_ROW_MAX];
  long *ids = malloc((size_t)(rs->n > 0 ? rs->n : 1) * sizeof *ids), n = 0, done = 0;
  for (long id = 0; ids && id < rs->n; id++) {
    if (o->task >= 0 && id % o->tasks != o->task)
      continue;
    int kl = point_key(o->spec, id, key, sizeof key);
    if (rs->row[id] && kl > 0 && !row_crashed(rs->row[id], (size_t)kl))
      done++;
    else
      ids[n++] = id;
  }
  *n_todo = n;
  *n_done = done;
  return ids;
}

/* the count of each status among the rows, into a closing line */
static void summarize(const row_set *rs, long *complete, char *buf, size_t len)
{
  static const char *const names[] = {"completed", "aborted", "refused", "crashed"};
  long count[4] = {0}, pass = 0, rows = 0;
  for (long i = 0; i < rs->n; i++) {
    const char *r = rs->row[i];
    if (!r)
      continue;
    rows++;
    char copy[HX_SWEEP_ROW_MAX], *field[64];
    snprintf(copy, sizeof copy, "%s", r);
    int nf = hx_sweep_csv_split(copy, field, 64);
    for (int s = 0; s < 4 && nf >= 13; s++)
      count[s] += strcmp(field[nf - 13], names[s]) == 0;
    pass += nf >= 13 && strcmp(field[nf - 1], "yes") == 0;
  }
  *complete = rows;
  snprintf(buf, len, "%ld completed (%ld inside the envelope), %ld aborted, %ld refused, %ld crashed", count[0],
           pass, count[1], count[2], count[3]);
}

/* the envelope of the scenario (with the --set items), for the report's captions */
static int write_envelope(const sweep_opts *o)
{
  hx_scenario *sc = malloc(sizeof *sc);
  char path[PATH_BUF], err[1024];
  if (!sc)
    return -1;
  int rc = hx_scenario_load(o->scenario, o->sets.item, o->sets.n, sc, err, sizeof err);
  if (rc < 0) {
    fprintf(stderr, "%s\n", err);
    cli_error(CMD, "the scenario does not load without the grid's settings");
    free(sc);
    return -1;
  }
  snprintf(path, sizeof path, "%s/envelope.txt", o->out);
  FILE *f = fopen(path, "w");
  rc = f ? 0 : -1;
  if (f && sc->envelope.set)
    fprintf(f, "max_tilt_deg=%.6g\nmax_position_error_m=%.6g\nmax_saturation_s=%.6g\n",
            sc->envelope.max_tilt * 180.0 / M_PI, sc->envelope.max_pos_err, sc->envelope.max_sat);
  if (f && o->spec->random > 0)
    fprintf(f, "points=random\n");
  if (f && fprintf(f, "scenario=%s\n", sc->name) < 0)
    rc = -1;
  if (f && fclose(f) != 0)
    rc = -1;
  if (rc < 0)
    cli_error(CMD, "cannot write %s", path);
  free(sc);
  return rc;
}

/* ------------------------------------------------------------ provenance */

/* DIR/sweep.json: the hexsim that makes the rows, the command as typed, the scenario, when and
 * where the sweep started; 0 or -1 */
static int write_sweep_json(const sweep_opts *o, const char *path)
{
  char host[256] = "unknown", stamp[32], tmp[PATH_BUF + 8];
  time_t now = time(NULL);
  struct tm tm;
  gethostname(host, sizeof host - 1);
  gmtime_r(&now, &tm);
  strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f)
    return -1;
  fputs("{\n  \"hexsim_version\": ", f);
  hx_json_str(f, hx_version());
  fputs(",\n  \"commit\": ", f);
  hx_json_str(f, hx_commit());
  fputs(",\n  \"scenario\": ", f);
  hx_json_str(f, o->scenario);
  fputs(",\n  \"command\": [", f);
  for (int i = 0; i < o->n_command; i++) {
    fputs(i ? ", " : "", f);
    hx_json_str(f, o->command[i]);
  }
  fprintf(f, "],\n  \"points\": %ld,\n  \"started_utc\": \"%s\",\n  \"host\": ", hx_sweep_count(o->spec),
          stamp);
  hx_json_str(f, host);
  fputs("\n}\n", f);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    unlink(tmp);
    return -1;
  }
  return 0;
}

/* the value of a top-level string member of a JSON text this program wrote, into buf; 0 or -1 */
static int json_member(const char *text, const char *name, char *buf, size_t len)
{
  char key[64];
  snprintf(key, sizeof key, "\"%s\": \"", name);
  const char *p = strstr(text, key), *q;
  if (!p || !(q = strchr(p += strlen(key), '"')))
    return -1;
  snprintf(buf, len, "%.*s", (int)(q - p), p);
  return 0;
}

/* a sweep folder holds the rows of one scenario made by one hexsim: when the sweep starts,
 * DIR/scenario.yaml (the scenario with the --set items, flattened) and DIR/sweep.json are
 * written; a rerun, a Slurm task or a resubmission goes on only with the same flattened scenario
 * and the same build (commit and version), else it stops naming the file. fresh: allowed to
 * write them (not a task); 0, or -1 after a message */
static int sweep_provenance(const sweep_opts *o, int fresh)
{
  char scen_path[PATH_BUF], json_path[PATH_BUF], err[1024], why[256], was[128];
  snprintf(scen_path, sizeof scen_path, "%s/scenario.yaml", o->out);
  snprintf(json_path, sizeof json_path, "%s/sweep.json", o->out);
  char *want = hx_scenario_flatten(o->scenario, o->sets.item, o->sets.n, err, sizeof err);
  if (!want) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  size_t len = 0;
  char *have = hx_yread_text(scen_path, &len, why, sizeof why), *json = NULL;
  int rc = 0;
  if (!have && fresh) {
    FILE *f = fopen(scen_path, "w");
    int bad = !f || fputs(want, f) < 0;
    if ((f && fclose(f) != 0) || bad || write_sweep_json(o, json_path) < 0)
      rc = (cli_error(CMD, "cannot write %s or %s: %s", scen_path, json_path, strerror(errno)), -1);
  } else if (!have) {
    rc = (cli_error(CMD, "%s: missing (a task needs the folder its sweep started)", scen_path), -1);
  } else if (strcmp(have, want) != 0) {
    rc = (cli_error(CMD, "%s: this sweep's rows are of another scenario (or other --set items) than "
                    "this command's: give another --out", scen_path), -1);
  } else if (!(json = hx_yread_text(json_path, &len, why, sizeof why))) {
    rc = (cli_error(CMD, "%s: cannot read it: %s", json_path, why[0] ? why : strerror(errno)), -1);
  } else if (json_member(json, "commit", was, sizeof was) < 0 || strcmp(was, hx_commit()) != 0 ||
             json_member(json, "hexsim_version", was, sizeof was) < 0 || strcmp(was, hx_version()) != 0) {
    rc = (cli_error(CMD, "%s: this sweep's rows were made by another hexsim (%s) than this one (%s, "
                    "commit %s): go on with that build, or give another --out", json_path,
                    json_member(json, "commit", was, sizeof was) == 0 ? was : "unknown", hx_version(),
                    hx_commit()), -1);
  }
  free(json);
  free(have);
  free(want);
  return rc;
}

/* the rows file of this run: DIR/sweep.csv, or a task's DIR/tasks/task-I.csv */
static void rows_path(const sweep_opts *o, char *path, size_t len)
{
  if (o->task >= 0)
    snprintf(path, len, "%s/tasks/task-%ld.csv", o->out, o->task);
  else
    snprintf(path, len, "%s/%s", o->out, ROWS_NAME);
}

/* run the sweep (or the task's share) here; the exit status */
static int sweep_local(const sweep_opts *o)
{
  char path[PATH_BUF], header[HX_SWEEP_ROW_MAX], line[256];
  long n = hx_sweep_count(o->spec), n_todo, n_done, rows;
  row_set rs;
  if (hx_sweep_header(o->spec, header, sizeof header) < 0 || rows_init(&rs, n) < 0) {
    cli_error(CMD, "too many columns, or out of memory");
    return 1;
  }
  rows_path(o, path, sizeof path);
  snprintf(line, sizeof line, "%s/runs", o->out);
  if (cli_make_dirs(CMD, line) < 0 || (o->task >= 0 && (snprintf(line, sizeof line, "%s/tasks", o->out), cli_make_dirs(CMD, line) < 0)) ||
      sweep_provenance(o, o->task < 0) < 0 || (o->task < 0 && write_envelope(o) < 0) ||
      rows_read(&rs, path, o->spec, header) < 0) {
    rows_free(&rs);
    return 1;
  }
  long *ids = todo_ids(o, &rs, &n_todo, &n_done);
  int fd = ids ? open(path, O_WRONLY | O_APPEND | O_CREAT, 0666) : -1;
  if (fd < 0 || (!rs.header[0] && write_all(fd, header, strlen(header)) < 0)) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    free(ids);
    rows_free(&rs);
    return 1;
  }
  snprintf(rs.header, sizeof rs.header, "%s", header);
  if (n_done > 0)
    fprintf(stderr, "hexsim sweep: %ld of the points already have a row in %s; running the other %ld\n", n_done,
            path, n_todo);
  progress pg = {isatty(STDERR_FILENO), o->task >= 0 ? n_todo + n_done : n, n_done, n_todo, 0, {0, 0}};
  clock_gettime(CLOCK_MONOTONIC, &pg.t0);
  struct sigaction sa = {.sa_handler = on_stop}, old_int, old_term;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int rc = run_points(o, ids, n_todo, fd, &pg);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  progress_show(&pg, 1);
  if (close(fd) < 0)
    rc = -1;
  free(ids);
  // the file as it now is, every point's last row
  rows_free(&rs);
  if (rows_init(&rs, n) < 0 || rows_read(&rs, path, o->spec, header) < 0) {
    rows_free(&rs);
    return 1;
  }
  summarize(&rs, &rows, line, sizeof line);
  long share = o->task >= 0 ? pg.total : n;
  if (stop_requested || rc < 0 || (o->task < 0 && rows < n)) {
    fprintf(stderr, "hexsim sweep: %s with %ld of %ld points done (%s); run the same command again to go on\n",
            stop_requested ? "interrupted" : "stopped", o->task >= 0 ? pg.done + pg.ran : rows, share, line);
    rows_free(&rs);
    return stop_requested ? CLI_EXIT_SIGNAL : CLI_EXIT_ABORT;
  }
  if (o->task < 0 && rows_write(&rs, path) < 0)
    rc = -1;
  printf("hexsim sweep: %ld points: %s; %s\n", share, line, path);
  rows_free(&rs);
  return rc < 0 ? 1 : 0;
}

/* ------------------------------------------------------------ one run folder's row */

/* print the outcome part of the row of a finished run folder; the exit status */
static int print_row(const sweep_opts *o)
{
  hx_scenario *sc = malloc(sizeof *sc);
  hx_sweep_result res;
  char err[1024], buf[HX_SWEEP_ROW_MAX], path[PATH_BUF], status[64] = "";
  if (!sc || cli_load_scenario(o->scenario, &o->sets, sc) != 0) {
    free(sc);
    return 1;
  }
  memset(&res, 0, sizeof res);
  // how the run ended: summary.json's status, abort reason and steps
  snprintf(path, sizeof path, "%s/summary.json", o->row_dir);
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof err);
  const hx_ynode *root = hx_yload_file(&ld, path);
  char steps[64] = "";
  if (root) {
    cli_yaml_text(hx_yat_path(root, "status"), status, sizeof status);
    cli_yaml_text(hx_yat_path(root, "abort_reason"), res.reason, sizeof res.reason);
    cli_yaml_text(hx_yat_path(root, "steps"), steps, sizeof steps);
    res.steps = strtol(steps, NULL, 10);
  }
  hx_yld_free(&ld);
  if (!status[0]) {
    if (root)
      cli_error(CMD, "%s: no status (not a finished run folder?)", path);
    else
      cli_error(CMD, "%s", err);
    free(sc);
    return 1;
  }
  res.status = strcmp(status, "completed") == 0 ? HX_SWEEP_COMPLETED : HX_SWEEP_ABORTED;
  if (res.status == HX_SWEEP_COMPLETED)
    res.reason[0] = '\0';
  if (hx_sweep_figures(sc, o->row_dir, &res.m, err, sizeof err) < 0) {
    cli_error(CMD, "%s", err);
    free(sc);
    return 1;
  }
  res.has_envelope = sc->envelope.set;
  res.margin = hx_sweep_margin(&sc->envelope, &res.m);
  res.pass = res.status == HX_SWEEP_COMPLETED && !(res.margin > 1);
  free(sc);
  if (hx_sweep_row_result(&res, buf, sizeof buf) < 0)
    return 1;
  fputs(buf, stdout);
  return 0;
}

/* ------------------------------------------------------------ Slurm */

/* run argv, its stdout into out (NULL: inherited); the exit status, or -1 if it did not start */
static int run_capture(char *const *argv, char *out, size_t len)
{
  int pfd[2] = {-1, -1};
  if (out && pipe(pfd) < 0)
    return -1;
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    if (out) {
      dup2(pfd[1], STDOUT_FILENO);
      close(pfd[0]);
      close(pfd[1]);
    }
    execvp(argv[0], argv);
    _exit(127);
  }
  size_t n = 0;
  if (out) {
    close(pfd[1]);
    ssize_t r;
    while (pid > 0 && n + 1 < len && ((r = read(pfd[0], out + n, len - 1 - n)) > 0 || (r < 0 && errno == EINTR)))
      n += r > 0 ? (size_t)r : 0;
    out[n] = '\0';
    close(pfd[0]);
  }
  int status;
  while (pid > 0 && waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      return -1;
  if (pid < 0)
    return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* text in single quotes for sh */
static void sh_quote(FILE *f, const char *s)
{
  fputc('\'', f);
  for (; *s; s++)
    if (*s == '\'')
      fputs("'\\''", f);
    else
      fputc(*s, f);
  fputs("' ", f);
}

/* DIR/slurm/job.sh: one task of the array runs its share as `hexsim sweep --task I --tasks T` */
static int write_job(const sweep_opts *o, const char *exe, const char *scen, const char *out, long tasks)
{
  char path[PATH_BUF];
  snprintf(path, sizeof path, "%s/slurm/job.sh", out);
  FILE *f = fopen(path, "w");
  if (!f) {
    cli_error(CMD, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  fprintf(f, "#!/bin/sh\n# one task of a hexsim sweep's Slurm array: its share of the points, in process\n");
  fprintf(f, "exec ");
  sh_quote(f, exe);
  fputs("sweep ", f);
  sh_quote(f, scen);
  for (int i = 0; i < o->sets.n; i++)
    fputs("--set ", f), sh_quote(f, o->sets.item[i]);
  for (int i = 0; i < o->spec->n_axes; i++)
    fputs("--grid ", f), sh_quote(f, o->grid_text[i]);
  if (o->ctl_text)
    fputs("--controllers ", f), sh_quote(f, o->ctl_text);
  if (o->spec->random > 0)
    fprintf(f, "--random %ld --seed %llu ", o->spec->random, (unsigned long long)o->spec->seed);
  if (o->keep)
    fputs("--keep ", f);
  fputs("--out ", f);
  sh_quote(f, out);
  fprintf(f, "--tasks %ld -j 1 --task \"$SLURM_ARRAY_TASK_ID\"\n", tasks);
  if (fclose(f) != 0 || chmod(path, 0755) < 0) {
    cli_error(CMD, "cannot write %s", path);
    return -1;
  }
  snprintf(path, sizeof path, "%s/slurm/tasks", out);
  f = fopen(path, "w");
  if (!f || fprintf(f, "%ld\n", tasks) < 0 || fclose(f) != 0) {
    cli_error(CMD, "cannot write %s", path);
    return -1;
  }
  return 0;
}

/* DIR/points.csv: the header's key part and every point's key part, for --collect */
static int write_points(const sweep_opts *o, const char *out)
{
  char path[PATH_BUF], header[HX_SWEEP_ROW_MAX], key[HX_SWEEP_ROW_MAX];
  snprintf(path, sizeof path, "%s/points.csv", out);
  FILE *f = fopen(path, "w");
  int bad = !f || hx_sweep_header(o->spec, header, sizeof header) < 0 || fputs(header, f) < 0;
  for (long id = 0; !bad && id < hx_sweep_count(o->spec); id++)
    bad = point_key(o->spec, id, key, sizeof key) < 0 || fprintf(f, "%s\n", key) < 0;
  if ((f && fclose(f) != 0) || bad) {
    cli_error(CMD, "cannot write %s", path);
    return -1;
  }
  return 0;
}

/* wait until Slurm no longer lists job id (every array task ended; a failed one is found by
 * --collect from its missing rows); polled, since sbatch --wait polls only every few seconds */
static int wait_job(const char *id)
{
  char *argv[] = {"squeue", "--noheader", "--format=%i", "--jobs", (char *)id, NULL};
  char out[4096];
  struct timespec pause = {0, 200 * 1000 * 1000};
  for (;;) {
    int rc = run_capture(argv, out, sizeof out);
    if (rc == 127 || rc < 0) {
      cli_error(CMD, "squeue not found on PATH (Debian: apt-get install slurm-client)");
      return -1;
    }
    // a job Slurm has forgotten is an error of squeue's: it ended too
    if (rc != 0 || out[strspn(out, " \n")] == '\0')
      break;
    nanosleep(&pause, NULL);
  }
  fprintf(stderr, "hexsim sweep: Slurm job %s ended\n", id);
  return 0;
}

/* sbatch the array (tasks "0-N" or a list) of DIR/slurm/job.sh, and with wait wait for it; 0, or
 * -1 with a message */
static int submit(const char *out, const char *array, const char *partition, int wait)
{
  char job[PATH_BUF], log[PATH_BUF], arr[4096], part[256], chdir_opt[PATH_BUF + 16], id[256];
  snprintf(job, sizeof job, "%s/slurm/job.sh", out);
  snprintf(log, sizeof log, "--output=%s/slurm/task-%%a.out", out);
  snprintf(arr, sizeof arr, "--array=%s", array);
  snprintf(chdir_opt, sizeof chdir_opt, "--chdir=%s", out);
  char *argv[12];
  int k = 0;
  argv[k++] = "sbatch";
  argv[k++] = "--parsable";
  argv[k++] = "--job-name=hexsim-sweep";
  argv[k++] = arr;
  argv[k++] = log;
  argv[k++] = chdir_opt;
  if (partition) {
    snprintf(part, sizeof part, "--partition=%s", partition);
    argv[k++] = part;
  }
  argv[k++] = job;
  argv[k] = NULL;
  int rc = run_capture(argv, id, sizeof id);
  id[strcspn(id, "\n;")] = '\0';
  if (rc == 127 || rc < 0) {
    cli_error(CMD, "sbatch not found on PATH (Debian: apt-get install slurm-client)");
    return -1;
  }
  if (!id[0]) {
    cli_error(CMD, "sbatch --array=%s failed (exit %d)", array, rc);
    return -1;
  }
  fprintf(stderr, "hexsim sweep: Slurm job %s, array %s\n", id, array);
  char path[PATH_BUF];
  snprintf(path, sizeof path, "%s/slurm/jobs", out);
  FILE *f = fopen(path, "a");
  if (f) {
    fprintf(f, "%s %s\n", id, array);
    fclose(f);
  }
  return wait ? wait_job(id) : 0;
}

static int collect(const sweep_opts *o, const char *dir);

/* --slurm: the points file, the job script, the array; with --wait, then --collect */
static int sweep_slurm(const sweep_opts *o)
{
  char exe[PATH_MAX], scen[PATH_MAX], out[PATH_MAX], sub[PATH_BUF], array[64];
  long n = hx_sweep_count(o->spec), tasks = o->tasks > 0 ? o->tasks : 4;
  tasks = tasks > n ? n : tasks;
  ssize_t l = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (l <= 0 || !realpath(o->scenario, scen)) {
    cli_error(CMD, "%s: %s", l <= 0 ? "this program's path" : o->scenario, strerror(errno));
    return 1;
  }
  exe[l] = '\0';
  snprintf(sub, sizeof sub, "%s/slurm", o->out);
  if (cli_make_dirs(CMD, sub) < 0 || !realpath(o->out, out))
    return 1;
  sweep_opts oo = *o;
  oo.out = out;
  snprintf(sub, sizeof sub, "%s/tasks", out);
  if (cli_make_dirs(CMD, sub) < 0 || sweep_provenance(&oo, 1) < 0 || write_envelope(&oo) < 0 ||
      write_points(&oo, out) < 0 ||
      write_job(&oo, exe, scen, out, tasks) < 0)
    return 1;
  snprintf(array, sizeof array, "0-%ld", tasks - 1);
  if (submit(out, array, o->partition, o->wait) < 0)
    return 1;
  if (!o->wait) {
    printf("hexsim sweep: %ld points in %ld tasks submitted; when they are done: hexsim sweep --collect %s\n", n,
           tasks, o->out);
    return 0;
  }
  return collect(o, out);
}

/* read DIR/points.csv: the key part of every point into keys (malloc'd), its header; the count or -1 */
static long read_points(const char *dir, char ***keys, char *header, size_t hlen)
{
  char path[PATH_BUF], *line = NULL;
  size_t cap = 0;
  long n = 0, max = 0;
  snprintf(path, sizeof path, "%s/points.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) {
    cli_error(CMD, "cannot read %s: %s (not a folder of `hexsim sweep --slurm`?)", path, strerror(errno));
    return -1;
  }
  *keys = NULL;
  header[0] = '\0';
  for (ssize_t len; (len = getline(&line, &cap, f)) > 0;) {
    line[strcspn(line, "\n")] = '\0';
    if (!header[0]) {
      snprintf(header, hlen, "%s\n", line);
      continue;
    }
    if (n == max) {
      max = max ? 2 * max : 256;
      char **k = realloc(*keys, (size_t)max * sizeof *k);
      if (!k)
        break;
      *keys = k;
    }
    (*keys)[n++] = strdup(line);
  }
  free(line);
  fclose(f);
  return n;
}

/* --collect DIR: the tasks' rows into DIR/sweep.csv; failed tasks named (and with --resubmit,
 * submitted again); the exit status */
static int collect(const sweep_opts *o, const char *dir)
{
  char header[HX_SWEEP_ROW_MAX], path[PATH_BUF], list[4096] = "", line[256];
  char **keys;
  long n = read_points(dir, &keys, header, sizeof header), tasks = 0, bad_tasks = 0;
  if (n < 0)
    return 1;
  snprintf(path, sizeof path, "%s/slurm/tasks", dir);
  FILE *f = fopen(path, "r");
  if (!f || fscanf(f, "%ld", &tasks) != 1 || tasks < 1) {
    cli_error(CMD, "cannot read the task count in %s", path);
    if (f)
      fclose(f);
    return 1;
  }
  fclose(f);
  row_set rs;
  int rc = rows_init(&rs, n);
  for (long t = 0; rc == 0 && t < tasks; t++) {
    struct stat st;
    snprintf(path, sizeof path, "%s/tasks/task-%ld.csv", dir, t);
    // a task that left no rows file (or something else there) failed: its points are missing below
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode))
      rc = rows_read(&rs, path, NULL, NULL);
  }
  if (rc == 0 && rs.header[0] && strncmp(rs.header, header, strlen(header) - strlen("status") - 1) != 0)
    rc = (cli_error(CMD, "%s: the tasks' rows have other columns than points.csv", dir), -1);
  // every point's row must be there, of that point, and not crashed
  long *missing = calloc((size_t)tasks, sizeof *missing), *of_task = calloc((size_t)tasks, sizeof *of_task);
  for (long id = 0; rc == 0 && missing && of_task && id < n; id++) {
    size_t kl = strlen(keys[id]);
    of_task[id % tasks]++;
    if (rs.row[id] && (strncmp(rs.row[id], keys[id], kl) != 0 || row_crashed(rs.row[id], kl))) {
      free(rs.row[id]);
      rs.row[id] = NULL;
    }
    missing[id % tasks] += rs.row[id] == NULL;
  }
  for (long t = 0; rc == 0 && missing && t < tasks; t++)
    if (missing[t]) {
      fprintf(stderr, "hexsim sweep: task %ld failed: %ld of its %ld points have no row (its log: %s/slurm/task-%ld.out)\n",
              t, missing[t], of_task[t], dir, t);
      size_t l = strlen(list);
      snprintf(list + l, sizeof list - l, "%s%ld", l ? "," : "", t);
      bad_tasks++;
    }
  if (rc == 0 && bad_tasks == 0) {
    snprintf(path, sizeof path, "%s/%s", dir, ROWS_NAME);
    long rows;
    rc = rows_write(&rs, path);
    summarize(&rs, &rows, line, sizeof line);
    if (rc == 0)
      printf("hexsim sweep: %ld points from %ld tasks: %s; %s\n", n, tasks, line, path);
  }
  for (long i = 0; i < n; i++)
    free(keys[i]);
  free(keys);
  free(missing);
  free(of_task);
  rows_free(&rs);
  if (rc < 0)
    return 1;
  if (bad_tasks == 0)
    return 0;
  if (!o->resubmit) {
    fprintf(stderr, "hexsim sweep: %ld of %ld tasks failed; send them again with: hexsim sweep --collect %s "
            "--resubmit [--wait]\n", bad_tasks, tasks, dir);
    return CLI_EXIT_ABORT;
  }
  if (submit(dir, list, o->partition, o->wait) < 0)
    return 1;
  if (!o->wait) {
    printf("hexsim sweep: tasks %s submitted again; when they are done: hexsim sweep --collect %s\n", list, dir);
    return 0;
  }
  sweep_opts again = *o;
  again.resubmit = 0;
  return collect(&again, dir);
}

/* ------------------------------------------------------------ main */

/* the default output folder: sweep-NAME */
static int default_out(sweep_opts *o, char *buf, size_t len)
{
  hx_scenario *sc = malloc(sizeof *sc);
  if (!sc || cli_load_scenario(o->scenario, &o->sets, sc) != 0) {
    free(sc);
    return -1;
  }
  snprintf(buf, len, "sweep-%s", sc->name);
  free(sc);
  o->out = buf;
  return 0;
}

int cli_sweep_main(int argc, char **argv)
{
  char out_buf[PATH_BUF];
  sweep_opts o;
  memset(&o, 0, sizeof o);
  o.task = -1;
  o.spec = calloc(1, sizeof *o.spec);
  if (!o.spec)
    return 1;
  o.spec->seed = 1;
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  o.jobs = cores > 0 ? (cores > MAX_JOBS ? MAX_JOBS : cores) : 1;
  // the arguments as typed, for the generated document (getopt_long reorders argv)
  char **typed = calloc((size_t)argc + 1, sizeof *typed);
  if (!typed)
    return 1;
  memcpy(typed, argv, (size_t)argc * sizeof *typed);
  int rc = parse(argc, argv, &o);
  o.command = typed;
  if (rc == 0 && o.task >= 0 && (o.tasks < 1 || o.task >= o.tasks || !o.out)) {
    cli_error(CMD, "--task I needs --tasks N with I < N, and --out");
    rc = -1;
  }
  if (rc == 0 && !o.collect && !o.row_dir && hx_sweep_count(o.spec) < 1)
    rc = (cli_error(CMD, "no points"), -1);
  if (rc != 0) {
    rc = rc == 1 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  } else if (!o.collect && !o.out && !o.row_dir && default_out(&o, out_buf, sizeof out_buf) < 0) {
    rc = CLI_EXIT_INPUT;
  } else {
    if (o.row_dir)
      rc = print_row(&o);
    else if (o.collect)
      rc = collect(&o, o.collect);
    else if (o.slurm)
      rc = sweep_slurm(&o);
    else
      rc = sweep_local(&o);
    const char *dir = o.collect ? o.collect : o.out;
    if (rc == 0 && !o.row_dir && o.task < 0 && !(o.slurm && !o.wait) && !o.no_report)
      rc = cli_sweep_report(dir, o.map, o.doc, o.command, o.n_command) < 0 ? CLI_EXIT_INPUT : CLI_EXIT_OK;
  }
  free(o.spec);
  free(typed);
  return rc;
}
