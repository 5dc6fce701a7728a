/* bench-fmt: ns per value of snprintf("%.17g") against hx_fmt_g17 (a benchmark, not a test;
 * meson builds it and never runs it).
 *
 * The values are random doubles as a run logs them (log-uniform in 1e-12..1e6, both signs) and,
 * on a second line, from random bit patterns (every exponent: mostly snprintf's own slow path,
 * which hx_fmt_g17 hands over to it). Both formatters run over the same set, alternating, best of
 * the rounds, timed in the process's CPU time (less disturbed by a loaded machine than the wall
 * clock); the texts are compared on the way (a mismatch is reported, not hidden).
 *
 * usage: bench-fmt [N values (1000000)] [rounds (5)]
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hx_fmt.h"

/* splitmix64 */
static uint64_t next_rand(uint64_t *state)
{
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* seconds of CPU time of this process */
static double now_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* seconds to format every value with snprintf (which = 0) or hx_fmt_g17 (1); *sum the lengths */
static double format_all(const double *v, long n, int which, long *sum)
{
  char buf[HX_FMT_G17_MAX];
  long total = 0;
  double t0 = now_s();
  for (long i = 0; i < n; i++)
    total += which ? hx_fmt_g17(buf, sizeof(buf), v[i]) : snprintf(buf, sizeof(buf), "%.17g", v[i]);
  *sum = total;
  return now_s() - t0;
}

/* values that differ between the two */
static long mismatches(const double *v, long n)
{
  char a[HX_FMT_G17_MAX], b[HX_FMT_G17_MAX];
  long bad = 0;
  for (long i = 0; i < n; i++) {
    snprintf(a, sizeof(a), "%.17g", v[i]);
    hx_fmt_g17(b, sizeof(b), v[i]);
    bad += strcmp(a, b) != 0;
  }
  return bad;
}

/* time both over v and print one line */
static void bench(const char *what, const double *v, long n, int rounds)
{
  double best[2] = {INFINITY, INFINITY};
  long sum[2];
  for (int r = 0; r < rounds; r++)
    for (int w = 0; w < 2; w++) {
      double t = format_all(v, n, w, &sum[w]);
      best[w] = t < best[w] ? t : best[w];
    }
  printf("%-28s snprintf %7.1f ns/value, hx_fmt_g17 %6.1f ns/value, ratio %5.1f (%ld values, "
         "%ld differ%s)\n", what, 1e9 * best[0] / (double)n, 1e9 * best[1] / (double)n,
         best[0] / best[1], n, mismatches(v, n), sum[0] == sum[1] ? "" : ", lengths differ");
}

int main(int argc, char **argv)
{
  long n = argc > 1 ? atol(argv[1]) : 1000000;
  int rounds = argc > 2 ? atoi(argv[2]) : 5;
  if (n <= 0 || rounds <= 0) {
    fprintf(stderr, "usage: bench-fmt [N values] [rounds]\n");
    return 1;
  }
  double *v = malloc((size_t)n * sizeof(*v));
  if (!v) {
    fprintf(stderr, "bench-fmt: out of memory for %ld values\n", n);
    return 1;
  }
  uint64_t rng = 1;
  for (long i = 0; i < n; i++) {
    uint64_t r = next_rand(&rng);
    double x = pow(10.0, -12.0 + 18.0 * (double)(r >> 11) / 9007199254740992.0);
    v[i] = r & 1 ? -x : x;
  }
  bench("1e-12..1e6, both signs:", v, n, rounds);
  for (long i = 0; i < n; i++) {
    uint64_t r = next_rand(&rng);
    memcpy(&v[i], &r, sizeof(r));
  }
  bench("random bit patterns:", v, n, rounds);
  free(v);
  return 0;
}
