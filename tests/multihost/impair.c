/* impair: a userspace link impairer for the multi-host tests, for kernels without
 * sch_netem. It attaches to an existing TUN device (IFF_TUN, no packet information),
 * reads the IP packets the kernel routes into it and writes each one back into the
 * same device after the impairment, where the kernel routes it on:
 *
 *   - loss: each packet is dropped with probability --loss (independent draws);
 *   - delay: every packet that is kept is written back --delay ms after it was read;
 *   - reordering: a kept packet is, with probability --reorder, held for --hold ms
 *     more, so that the packets read after it within that time overtake it.
 *
 * The draws come from splitmix64 seeded with --seed: the same packet sequence gets
 * the same fate on every run. Single-threaded: poll() on the TUN device, a timerfd
 * (the next release) and a signalfd (SIGTERM, SIGINT); no busy loop. On SIGTERM or
 * SIGINT it prints its counts on stdout and exits 0:
 *
 *   impair: seen N dropped D held H reordered R delivered X overflow O failed F
 *
 * "reordered" counts the packets written back after a packet that was read later
 * than they were (each out-of-order delivery, whatever its cause).
 *
 * usage: impair --dev NAME [--delay MS] [--loss P] [--reorder P] [--hold MS] [--seed N]
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

enum { SLOT_BYTES = 2048, QUEUE_SLOTS = 8192 };

/* the impairment, from the command line */
typedef struct {
  const char *dev;    /* TUN device name (made beforehand, e.g. `ip tuntap add`) */
  double delay_ms;    /* delay of every kept packet, ms */
  double loss;        /* probability of a drop, 0..1 */
  double reorder;     /* probability that a kept packet is held, 0..1 */
  double hold_ms;     /* extra delay of a held packet, ms */
  uint64_t seed;      /* PRNG seed */
} impair_config;

/* one packet waiting for its release */
typedef struct {
  int64_t release_ns; /* CLOCK_MONOTONIC time of its release, ns */
  uint64_t seq;       /* its rank in reading order, from 1 */
  uint16_t len;       /* bytes in data */
  unsigned char data[SLOT_BYTES];
} packet;

/* a FIFO of packets; release times increase along it (one fixed delay per queue) */
typedef struct {
  packet *slot;       /* QUEUE_SLOTS packets */
  size_t head, count; /* oldest slot, packets waiting */
} queue;

/* what the impairer has done (printed at the end) */
typedef struct {
  uint64_t seen, dropped, held, reordered, delivered;
  uint64_t overflow;     /* dropped because a queue was full or the packet too big */
  uint64_t failed;       /* writes back the kernel refused */
} counts;

/* the running impairer */
typedef struct {
  int tun, timer, sig;   /* file descriptors */
  uint64_t rng;          /* splitmix64 state */
  uint64_t max_out;      /* the highest seq written back so far */
  queue q[2];            /* 0: delayed, 1: held (delayed + hold) */
  counts n;
  unsigned char buf[65536]; /* the packet being read */
} impair_state;

/* the next number of the splitmix64 sequence */
static uint64_t splitmix64(uint64_t *s)
{
  uint64_t z = (*s += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

/* a uniform draw in [0, 1) */
static double uniform(impair_state *st)
{
  return (double)(splitmix64(&st->rng) >> 11) * 0x1.0p-53;
}

static int64_t now_ns(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static void die(const char *what)
{
  fprintf(stderr, "impair: %s: %s\n", what, strerror(errno));
  exit(1);
}

static void usage(FILE *f)
{
  fprintf(f,
    "usage: impair --dev NAME [--delay MS] [--loss P] [--reorder P] [--hold MS] [--seed N]\n"
    "  Reads IP packets from the existing TUN device NAME and writes them back into it\n"
    "  impaired: each dropped with probability P (--loss, default 0.05), the others\n"
    "  delayed by --delay ms (default 5), and with probability --reorder (default 0.25)\n"
    "  held --hold ms longer (default 5) so that later packets overtake them. Draws from\n"
    "  splitmix64 seeded with --seed (default 1). On SIGTERM/SIGINT prints\n"
    "  'impair: seen N dropped D held H reordered R delivered X overflow O failed F'\n"
    "  and exits 0.\n");
}

/* a number argument in [lo, hi], or exit 2 */
static double number(const char *opt, const char *s, double lo, double hi)
{
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end || !(v >= lo && v <= hi)) {
    fprintf(stderr, "impair: %s wants a number in [%g, %g], not '%s'\n", opt, lo, hi, s);
    exit(2);
  }
  return v;
}

static impair_config parse(int argc, char **argv)
{
  impair_config c = { NULL, 5.0, 0.05, 0.25, 5.0, 1 };
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); exit(0); }
    if (!v) { fprintf(stderr, "impair: %s needs a value (see --help)\n", a); exit(2); }
    if (!strcmp(a, "--dev")) c.dev = v;
    else if (!strcmp(a, "--delay")) c.delay_ms = number(a, v, 0, 10000);
    else if (!strcmp(a, "--loss")) c.loss = number(a, v, 0, 1);
    else if (!strcmp(a, "--reorder")) c.reorder = number(a, v, 0, 1);
    else if (!strcmp(a, "--hold")) c.hold_ms = number(a, v, 0, 10000);
    else if (!strcmp(a, "--seed")) c.seed = (uint64_t)number(a, v, 0, 9007199254740992.0);
    else { fprintf(stderr, "impair: unknown argument %s (see --help)\n", a); exit(2); }
    i++;
  }
  if (!c.dev) { usage(stderr); exit(2); }
  return c;
}

/* attach to TUN device `name`, non-blocking */
static int open_tun(const char *name)
{
  int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) die("/dev/net/tun");
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
  if (strlen(name) >= sizeof ifr.ifr_name) { errno = ENAMETOOLONG; die(name); }
  strcpy(ifr.ifr_name, name);
  if (ioctl(fd, TUNSETIFF, &ifr) < 0) die("TUNSETIFF");
  return fd;
}

/* SIGTERM and SIGINT as a file descriptor (blocked as signals) */
static int open_signals(void)
{
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGINT);
  if (sigprocmask(SIG_BLOCK, &s, NULL) < 0) die("sigprocmask");
  int fd = signalfd(-1, &s, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd < 0) die("signalfd");
  return fd;
}

/* the oldest packet of q, or NULL */
static packet *front(queue *q)
{
  return q->count ? &q->slot[q->head] : NULL;
}

/* a free slot at the back of q (counted in), or NULL when full */
static packet *push(queue *q)
{
  if (q->count == QUEUE_SLOTS) return NULL;
  packet *p = &q->slot[(q->head + q->count) % QUEUE_SLOTS];
  q->count++;
  return p;
}

static void pop(queue *q)
{
  q->head = (q->head + 1) % QUEUE_SLOTS;
  q->count--;
}

/* arm the timer for the earliest release of both queues (disarm if none) */
static void arm_timer(impair_state *st)
{
  int64_t t = INT64_MAX;
  for (int i = 0; i < 2; i++) {
    packet *p = front(&st->q[i]);
    if (p && p->release_ns < t) t = p->release_ns;
  }
  struct itimerspec its;
  memset(&its, 0, sizeof its);
  if (t != INT64_MAX) {
    if (t <= 0) t = 1;   /* 0 would disarm */
    its.it_value.tv_sec = t / 1000000000;
    its.it_value.tv_nsec = t % 1000000000;
  }
  if (timerfd_settime(st->timer, TFD_TIMER_ABSTIME, &its, NULL) < 0) die("timerfd_settime");
}

/* decide the fate of one packet read at time t and queue it (or drop it) */
static void admit(const impair_config *c, impair_state *st, const unsigned char *buf, size_t len, int64_t t)
{
  st->n.seen++;
  if (uniform(st) < c->loss) { st->n.dropped++; return; }
  int held = uniform(st) < c->reorder;
  packet *p = len <= SLOT_BYTES ? push(&st->q[held]) : NULL;
  if (!p) { st->n.overflow++; return; }
  st->n.held += held;
  p->seq = st->n.seen;
  p->len = (uint16_t)len;
  p->release_ns = t + (int64_t)((c->delay_ms + (held ? c->hold_ms : 0)) * 1e6);
  memcpy(p->data, buf, len);
}

/* read every packet waiting on the TUN device */
static void read_packets(const impair_config *c, impair_state *st)
{
  for (;;) {
    ssize_t r = read(st->tun, st->buf, sizeof st->buf);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno == EAGAIN) return;
    if (r < 0) die("read from the TUN device");
    admit(c, st, st->buf, (size_t)r, now_ns());
  }
}

/* write back every packet whose release time has come, oldest release first */
static void release_due(impair_state *st)
{
  int64_t t = now_ns();
  for (;;) {
    packet *a = front(&st->q[0]), *b = front(&st->q[1]);
    int i = a && (!b || a->release_ns <= b->release_ns) ? 0 : 1;
    packet *p = i ? b : a;
    if (!p || p->release_ns > t) return;
    if (write(st->tun, p->data, p->len) < 0) st->n.failed++;   /* e.g. the device went down */
    else st->n.delivered++;
    if (p->seq < st->max_out) st->n.reordered++;
    else st->max_out = p->seq;
    pop(&st->q[i]);
  }
}

static void print_counts(const counts *n)
{
  printf("impair: seen %llu dropped %llu held %llu reordered %llu delivered %llu overflow %llu failed %llu\n",
    (unsigned long long)n->seen, (unsigned long long)n->dropped, (unsigned long long)n->held,
    (unsigned long long)n->reordered, (unsigned long long)n->delivered, (unsigned long long)n->overflow,
    (unsigned long long)n->failed);
  fflush(stdout);
}

int main(int argc, char **argv)
{
  impair_config c = parse(argc, argv);
  impair_state st;
  memset(&st, 0, sizeof st);
  st.rng = c.seed;
  for (int i = 0; i < 2; i++)
    if (!(st.q[i].slot = malloc(sizeof(packet) * QUEUE_SLOTS))) die("malloc");
  st.sig = open_signals();
  st.tun = open_tun(c.dev);
  st.timer = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (st.timer < 0) die("timerfd_create");

  struct pollfd fds[3] = { { st.tun, POLLIN, 0 }, { st.timer, POLLIN, 0 }, { st.sig, POLLIN, 0 } };
  for (;;) {
    if (poll(fds, 3, -1) < 0) {
      if (errno == EINTR) continue;
      die("poll");
    }
    if (fds[2].revents) break;
    if (fds[1].revents) {
      uint64_t expirations;
      if (read(st.timer, &expirations, sizeof expirations) < 0 && errno != EAGAIN) die("timerfd read");
    }
    if (fds[0].revents & (POLLERR | POLLHUP | POLLNVAL)) { errno = EIO; die("the TUN device"); }
    if (fds[0].revents & POLLIN) read_packets(&c, &st);
    release_due(&st);
    arm_timer(&st);
  }
  print_counts(&st.n);
  return 0;
}
