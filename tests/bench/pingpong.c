/* bench/pingpong: the floor of one lock-step exchange with hexsim's own samples (not a test;
 * meson builds it, does not run it). tests/bench/lockstep runs it beside ddsperf.
 *
 * usage: bench-pingpong [--seconds S] [--domain N] [--dds-config FILE]
 * Two processes, this one (the plant's side) and a child it forks (the controller's side),
 * exchange VehicleState and ActuatorCommand on the services' own topics, QoS and partition
 * (services/svc_dds: reliable, volatile, keep-all readers, writers keeping the default
 * window's depth),
 * each answering from its Cyclone listener on the receive thread, as the plant and the
 * controller do, but with no validation, no protocol bookkeeping and no computation: the
 * state of step k goes out, the command answering it comes back, and the next state is
 * written from the command's listener. What a step of the every-step case costs above this
 * round trip is hexsim's own work; what this costs above ddsperf's round trip (12-byte samples
 * with a key) is the samples' size and type.
 * Prints, like ddsperf, one line per second (round trips, mean us) and then
 * "pingpong: MEAN us round trip (mean of N per-second means), best second BEST us, R round trips".
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hexsim.h"
#include "svc_args.h"
#include "svc_dds.h"

#define PP_WINDOW 128        /* the clock's default window: the writers' depth follows it */
#define PP_MAX_SECONDS 600

/* one side's endpoints and, on the plant's side, the round trips measured */
typedef struct {
  dds_entity_t wr;           /* VehicleState (plant's side) or ActuatorCommand (controller's) */
  hexsim_VehicleState state; /* the next state to write (plant's side) */
  double sent;               /* s, monotonic: when the last state went out */
  double second_start;       /* s, monotonic: start of the current one-second bin */
  double end;                /* s, monotonic: no state is written after this */
  double bin_sum;            /* s, round trips in the current bin */
  long bin_n;                /* round trips in the current bin */
  double means[PP_MAX_SECONDS]; /* us, each whole second's mean round trip */
  int n_means;               /* whole seconds measured */
  long total;                /* round trips in all */
  volatile sig_atomic_t done; /* set by the listener once `end` has passed */
} pp_side;

/* a state of realistic content: the fields the plant fills, a run id of a bench's length */
static void pp_state_init(hexsim_VehicleState *s, const char *run_id)
{
  memset(s, 0, sizeof(*s));
  snprintf(s->run_id, sizeof(s->run_id), "%s", run_id);
  s->quat[0] = 1.0;
  s->n_rotors = 6;
  for (int i = 0; i < 6; i++)
    s->rotor_speed[i] = 600.0 + i;
  s->pos_o[2] = s->pos_c[2] = -1.0;
  s->altitude = 1.0;
  s->thrust = 30.0;
}

/* one round trip ended at `now` (s): into the current second's bin, which is printed and
 * closed once a second has passed */
static void pp_count(pp_side *p, double now)
{
  p->bin_sum += now - p->sent;
  p->bin_n++;
  p->total++;
  if (now - p->second_start < 1.0)
    return;
  if (p->n_means < PP_MAX_SECONDS) {
    p->means[p->n_means++] = 1e6 * p->bin_sum / (double)p->bin_n;
    printf("  second %d: %ld round trips, mean %.2f us\n", p->n_means, p->bin_n,
           p->means[p->n_means - 1]);
    fflush(stdout);
  }
  p->bin_sum = 0.0;
  p->bin_n = 0;
  p->second_start = now;
}

/* the plant's side, on the command's arrival: the round trip, then the next state */
static void pp_on_command(dds_entity_t rd, void *arg)
{
  pp_side *p = arg;
  hexsim_ActuatorCommand buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info);
  if (n <= 0 || !info[n - 1].valid_data || buf[n - 1].step != p->state.step || p->done)
    return;
  double now = svc_now();
  pp_count(p, now);
  if (now >= p->end) {
    p->done = 1;
    return;
  }
  p->state.step++;
  p->state.t = 1e-3 * (double)p->state.step;
  p->sent = svc_now();
  if (dds_write(p->wr, &p->state) < 0)
    p->done = 1;   // the main thread reports the stall
}

/* the controller's side, on a state's arrival: the command answering it */
static void pp_on_state(dds_entity_t rd, void *arg)
{
  pp_side *c = arg;
  hexsim_VehicleState buf[SVC_TAKE_MAX];
  dds_sample_info_t info[SVC_TAKE_MAX];
  int n = svc_take(rd, buf, sizeof(buf[0]), SVC_TAKE_MAX, info);
  if (n <= 0 || !info[n - 1].valid_data)
    return;
  hexsim_ActuatorCommand cmd;
  memset(&cmd, 0, sizeof(cmd));
  memcpy(cmd.run_id, buf[n - 1].run_id, sizeof(cmd.run_id));
  cmd.step = buf[n - 1].step;
  cmd.t = buf[n - 1].t;
  cmd.hold_steps = 1;
  cmd.n_rotors = 6;
  for (int i = 0; i < 6; i++)
    cmd.omega[i] = 600.0 + i;
  if (dds_write(c->wr, &cmd) < 0)
    fprintf(stderr, "bench-pingpong: the controller's side could not write command %lld\n",
            (long long)cmd.step);
}

/* wait until the writer and the reader each have matched a peer; 0, or -1 after `timeout` s */
static int pp_wait_matched(dds_entity_t wr, dds_entity_t rd, double timeout)
{
  double until = svc_now() + timeout;
  while (svc_now() < until && !svc_stopping()) {
    dds_publication_matched_status_t pm;
    dds_subscription_matched_status_t sm;
    if (dds_get_publication_matched_status(wr, &pm) == 0 &&
        dds_get_subscription_matched_status(rd, &sm) == 0 &&
        pm.current_count >= 1 && sm.current_count >= 1)
      return 0;
    usleep(10000);
  }
  return -1;
}

/* the controller's side: answer every state until told to stop */
static int pp_controller(const svc_args *a)
{
  pp_side c;
  memset(&c, 0, sizeof(c));
  dds_entity_t pp = svc_participant(a, "controller");
  c.wr = svc_writer_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                       SVC_QOS_STREAM, SVC_DEPTH(PP_WINDOW));
  svc_reader_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState", SVC_QOS_STREAM,
                pp_on_state, &c);
  while (!svc_stopping())
    usleep(20000);
  svc_participant_delete(pp);
  return 0;
}

/* the plant's side: write state 0 once matched, then let the listener run for `seconds` */
static int pp_plant(const svc_args *a, double seconds, pp_side *p)
{
  dds_entity_t pp = svc_participant(a, "plant");
  p->wr = svc_writer_of(a, pp, &hexsim_VehicleState_desc, "hexsim_VehicleState",
                        SVC_QOS_STREAM, SVC_DEPTH(PP_WINDOW));
  dds_entity_t rd = svc_reader_of(a, pp, &hexsim_ActuatorCommand_desc, "hexsim_ActuatorCommand",
                                  SVC_QOS_STREAM, pp_on_command, p);
  if (pp_wait_matched(p->wr, rd, 30.0) < 0) {
    svc_log(a->prog, "the controller's side did not match within 30 s");
    svc_participant_delete(pp);
    return -1;
  }
  pp_state_init(&p->state, a->run_id);
  p->second_start = svc_now();
  p->end = p->second_start + seconds;
  p->sent = svc_now();
  SVC_CHECK(a->prog, dds_write(p->wr, &p->state), "dds_write VehicleState");
  while (!p->done && !svc_stopping() && svc_now() < p->end + 5.0)
    usleep(10000);
  int stalled = !p->done;
  svc_participant_delete(pp);
  if (stalled) {
    svc_log(a->prog, "the exchange stalled at step %lld", (long long)p->state.step);
    return -1;
  }
  return 0;
}

/* "MEAN BEST N" of the per-second means */
static void pp_report(const pp_side *p)
{
  double sum = 0.0, best = 0.0;
  for (int i = 0; i < p->n_means; i++) {
    sum += p->means[i];
    if (i == 0 || p->means[i] < best)
      best = p->means[i];
  }
  printf("pingpong: %.2f us round trip (mean of %d per-second means), best second %.2f us, "
         "%ld round trips\n", p->n_means ? sum / p->n_means : 0.0, p->n_means, best, p->total);
}

static void usage(FILE *f)
{
  fprintf(f, "usage: bench-pingpong [--seconds S] [--domain N] [--dds-config FILE]\n"
             "The round trip of hexsim's own VehicleState and ActuatorCommand between two\n"
             "processes, on the services' topics and QoS, answered from the listeners.\n"
             "  --seconds S        length of the exchange, 1..%d s (default 5)\n"
             "  --domain N         DDS domain id (default 0)\n"
             "  --dds-config FILE  Cyclone DDS configuration (default: $CYCLONEDDS_URI, else\n"
             "                     the shipped loopback-only one)\n", PP_MAX_SECONDS);
}

int main(int argc, char **argv)
{
  svc_args a;
  memset(&a, 0, sizeof(a));
  a.prog = "bench-pingpong";
  double seconds = 5.0;
  for (int i = 1; i < argc; i++) {
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(argv[i], "--seconds") && v) {
      seconds = atof(v);
      i++;
    } else if (!strcmp(argv[i], "--domain") && v) {
      a.domain = atoi(v);
      i++;
    } else if (!strcmp(argv[i], "--dds-config") && v) {
      a.dds_config = v;
      i++;
    } else {
      fprintf(stderr, "bench-pingpong: unknown or incomplete argument %s\n", argv[i]);
      usage(stderr);
      return 1;
    }
  }
  if (!(seconds >= 1.0 && seconds <= PP_MAX_SECONDS) || a.domain < 0 || a.domain > 232) {
    fprintf(stderr, "bench-pingpong: --seconds 1..%d, --domain 0..232\n", PP_MAX_SECONDS);
    return 1;
  }
  snprintf(a.run_id, sizeof(a.run_id), "bench-pingpong-%ld", (long)getpid());
  a.instance = svc_new_instance();
  a.startup_timeout = 30.0;
  svc_signals_install();
  fflush(stdout);
  pid_t child = fork();
  if (child < 0) {
    perror("bench-pingpong: fork");
    return 1;
  }
  if (child == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // the controller's side never outlives the bench
    _exit(pp_controller(&a));
  }
  static pp_side p;
  int rc = pp_plant(&a, seconds, &p);
  kill(child, SIGTERM);
  int status;
  waitpid(child, &status, 0);
  if (rc == 0)
    pp_report(&p);
  return rc == 0 ? 0 : 1;
}
