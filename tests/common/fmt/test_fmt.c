/* test_fmt: hx_fmt_g17 prints byte for byte what snprintf("%.17g") prints.
 *
 * - Special values: zeros, infinities, nans, DBL_MIN, DBL_MAX, subnormals.
 * - Every power of ten and of two and its neighbours (nextafter, both ways): the boundaries
 *   where the digit count or the exponent changes, including a value just below a power of ten
 *   whose 17 digits round up into it.
 * - Halfway cases, exact decimals of 18 digits ending in 5 (n * 2^-s, n odd): ties to even.
 * - Random doubles: from random bit patterns (every exponent), from random 53-bit significands
 *   over the exponents of the exact path and past its edges, and values as a run logs them
 *   (log-uniform in 1e-12..1e6, both signs); over ten million in all.
 * - The snprintf contract: the length returned whatever len, the text truncated and terminated.
 * Each mismatch prints the value's bits and both texts.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hx_check.h"
#include "hx_fmt.h"

static long compared;   /* values compared with snprintf */
static int mismatches;  /* of which differed */

/* the double of a bit pattern */
static double of_bits(uint64_t b)
{
  double v;
  memcpy(&v, &b, sizeof(v));
  return v;
}

/* the bit pattern of a double */
static uint64_t bits_of(double v)
{
  uint64_t b;
  memcpy(&b, &v, sizeof(b));
  return b;
}

/* splitmix64: a reproducible stream of 64-bit numbers */
static uint64_t next_rand(uint64_t *state)
{
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* compare one value with snprintf; a mismatch is printed (the first 20) and counted */
static void same(double v)
{
  char want[64], got[64];
  int nw = snprintf(want, sizeof(want), "%.17g", v);
  int ng = hx_fmt_g17(got, sizeof(got), v);
  compared++;
  if (nw == ng && strcmp(want, got) == 0)
    return;
  if (mismatches++ < 20)
    fprintf(stderr, "  bits 0x%016llx: snprintf \"%s\" (%d), hx_fmt_g17 \"%s\" (%d)\n",
            (unsigned long long)bits_of(v), want, nw, got, ng);
}

/* v and -v */
static void same_pm(double v)
{
  same(v);
  same(-v);
}

/* v, its n neighbours on either side, and their negatives */
static void around(double v, int n)
{
  double lo = v, hi = v;
  same_pm(v);
  for (int i = 0; i < n; i++) {
    lo = nextafter(lo, -INFINITY);
    hi = nextafter(hi, INFINITY);
    same_pm(lo);
    same_pm(hi);
  }
}

static void special_values(void)
{
  same_pm(0.0);
  same_pm(INFINITY);
  same_pm(NAN);
  around(DBL_MIN, 3);
  around(DBL_MAX, 3);
  around(DBL_TRUE_MIN, 3);
  same_pm(of_bits(0x000fffffffffffffULL));  /* the largest subnormal */
  same_pm(of_bits(0x0008000000000000ULL));
  same_pm(1.0);
  same_pm(0.1);
  same_pm(1.0 / 3.0);
}

static void powers(void)
{
  char s[16];
  for (int k = -325; k <= 308; k++) {  /* the double nearest 10^k, and its neighbours */
    snprintf(s, sizeof(s), "1e%d", k);
    double v;
    sscanf(s, "%lf", &v);
    around(v, 4);
  }
  for (int k = -1074; k <= 1023; k++)
    around(ldexp(1.0, k), 2);
  around(99999999999999999.0, 4);   /* the 17/18-digit boundary */
  around(9999999999999999.0, 4);
  around(1e17 - 16, 4);
}

/* exact decimals of 18 digits ending in 5: n * 2^-s with n odd and n * 5^s in [1e17, 1e18) */
static void halfway(uint64_t *rng)
{
  for (int s = 2; s <= 24; s++) {
    uint64_t p5 = 1;
    for (int i = 0; i < s; i++)
      p5 *= 5;
    uint64_t lo = (100000000000000000ULL + p5 - 1) / p5, hi = 1000000000000000000ULL / p5;
    if (hi > (1ULL << 53))
      hi = 1ULL << 53;
    for (int i = 0; i < 2000 && lo < hi; i++) {
      uint64_t n = (lo + next_rand(rng) % (hi - lo)) | 1;
      if (n >= hi)
        n -= 2;
      same_pm(ldexp((double)n, -s));
    }
  }
  same_pm(1e15 + 0.25);
  same_pm(1e15 + 0.75);
}

static void random_values(uint64_t *rng)
{
  for (long i = 0; i < 300000; i++)  /* any bit pattern: every exponent, nans (mostly snprintf's) */
    same(of_bits(next_rand(rng)));
  for (long i = 0; i < 5000000; i++) {  /* 2^-70..2^160: the exact path and past its edges */
    uint64_t r = next_rand(rng), be = 1023 - 70 + next_rand(rng) % 231;
    same(of_bits((r & 0x800fffffffffffffULL) | be << 52));
  }
  for (long i = 0; i < 4800000; i++) {  /* as a run logs them: 1e-12..1e6, both signs */
    uint64_t r = next_rand(rng);
    double v = pow(10.0, -12.0 + 18.0 * (double)(r >> 11) / 9007199254740992.0);
    same(r & 1 ? -v : v);
  }
}

/* the snprintf contract: the full length whatever len, at most len - 1 chars and a NUL */
static void contract(void)
{
  char buf[8];
  memset(buf, 'x', sizeof(buf));
  CHECK(hx_fmt_g17(NULL, 0, 0.1) == 19);
  CHECK(hx_fmt_g17(buf, 0, 0.1) == 19 && buf[0] == 'x');
  CHECK(hx_fmt_g17(buf, sizeof(buf), 0.1) == 19);
  CHECK_STR(buf, "0.10000");
  CHECK(hx_fmt_g17(buf, sizeof(buf), -1.5) == 4);
  CHECK_STR(buf, "-1.5");
  CHECK(hx_fmt_g17(buf, 1, 2.0) == 1 && buf[0] == '\0');
  char big[HX_FMT_G17_MAX];
  CHECK(hx_fmt_g17(big, sizeof(big), -DBL_MIN) < (int)sizeof(big));
  CHECK(hx_fmt_g17(big, sizeof(big), -1.2345678901234567e-100) < (int)sizeof(big));
}

int main(void)
{
  uint64_t rng = 20261217;
  special_values();
  powers();
  halfway(&rng);
  random_values(&rng);
  contract();
  printf("%ld values compared with snprintf(\"%%.17g\"), %d differ\n", compared, mismatches);
  CHECK(compared >= 10000000);
  CHECK(mismatches == 0);
  return hx_check_done();
}
