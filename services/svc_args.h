/* svc_args: the process side of every co-simulation service: its common command line
 * (--run-id, --domain, --dds-config, --secure, ...), its exit codes, the stop flag set by
 * SIGINT/SIGTERM (the only global), monotonic time and the log.
 *
 * A service is a thin adapter over Cyclone DDS: it takes samples, validates them (svc_val),
 * calls its participant's functions in common/ (hx_plantsim, hx_armsim, hx_ctl, hx_records)
 * and writes what they return. All its state sits in its own context struct, handed to the
 * Cyclone listeners by argument. Step work runs in the listeners (on Cyclone's receive thread)
 * under the peer's lock (svc_peer); the main thread only waits, watches the clock and handles
 * signals. The layer's parts: svc_args (this), svc_dds (participants, topics, readers, writers),
 * svc_peer (the step protocol), svc_val (validation), svc_msg (IDL <-> common/ payloads),
 * svc_mem (heap release).
 */
#ifndef SVC_ARGS_H
#define SVC_ARGS_H

#include <stdint.h>

#define SVC_RING 1024          /* per-step ring buffers; the window is at most SVC_RING / 2 */
#define SVC_WINDOW_MAX (SVC_RING / 2)
#define SVC_MAX_SETS 64        /* --set options */

/* exit codes of every service */
enum { SVC_EXIT_OK = 0, SVC_EXIT_SETUP = 1, SVC_EXIT_ABORT = 2, SVC_EXIT_SIGNAL = 3 };

/* options a service accepts besides the common ones */
enum { SVC_OPT_SCENARIO = 1u, SVC_OPT_OUT = 2u, SVC_OPT_CLOCK = 4u };

typedef struct {
  const char *prog;                 /* program name, for messages */
  char run_id[64];                  /* run id: [A-Za-z0-9_.-], 1..63 characters */
  int domain;                       /* DDS domain id */
  const char *dds_config;           /* --dds-config file, or NULL */
  const char *secure;               /* --secure DIR (a `hexsim security init` set), or NULL */
  const char *scenario;             /* --scenario file (clock), or NULL */
  const char *sets[SVC_MAX_SETS];   /* --set KEY=VALUE (clock) */
  int nsets;                        /* number of sets */
  const char *out_dir;              /* --out directory (logger) */
  int window;                       /* W, steps granted ahead (clock) */
  int ack_every;                    /* steps between acknowledgements, 0 = W/2 (clock) */
  double deadline;                  /* s, step deadline: no progress this long aborts (clock) */
  double startup_timeout;           /* s, bound of every start-up wait */
  double timeout;                   /* s, a service gives up after this long without progress (clock) */
  const char *participants;         /* comma-separated gating participants (clock) */
  int quiet;                        /* 1: no progress lines */
  uint64_t instance;                /* this launch of the run (RunParams.instance), 0 while unknown:
                                     * the run's topics are in partition hexsim.<run_id>.<instance>,
                                     * RunParams alone in hexsim.<run_id> (--instance: the clock) */
} svc_args;

/* parse the command line; returns 0 to run, 1 after --help (exit 0), -1 after an error message */
int svc_args_parse(svc_args *a, int argc, char **argv, unsigned which, const char *what);

/* a launch instance from 16 hex digits (not all zeros); 0, or -1 */
int svc_parse_instance(const char *s, uint64_t *v);
/* a new launch instance: random, not 0 */
uint64_t svc_new_instance(void);

/* install SIGINT/SIGTERM handlers that set the stop flag */
void svc_signals_install(void);
/* 1 once SIGINT or SIGTERM arrived */
int svc_stopping(void);
/* monotonic time, s */
double svc_now(void);
/* print "prog: message" to stderr */
void svc_log(const char *prog, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
