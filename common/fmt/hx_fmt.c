/* hx_fmt: numbers as text (see the header).
 *
 * Why hx_fmt_g17 is exact. A finite nonzero double is |v| = m * 2^e, m < 2^53 an integer.
 * "%.17g" prints the 17 significant digits of v's exact value rounded to nearest, ties to even:
 * D = round(|v| * 10^q) with q = 16 - X, X the decimal exponent (10^X <= |v| < 10^(X+1)), so
 * 10^16 <= D < 10^17. With 10^q = 5^q * 2^q, the scaled value is an integer operation:
 *  - q >= 0: |v| * 10^q = (m * 5^q) * 2^(e+q). For q <= 32, m * 5^q < 2^53 * 2^74.3 fits in an
 *    unsigned __int128, and the factor 2^(e+q) is an exact shift: the bits shifted out are the
 *    exact fraction, compared with one half.
 *  - q < 0 (|v| >= 10^17 > 2^56, so e+q >= 0): |v| * 10^q = (m * 2^(e+q)) / 5^-q, the integer
 *    division gives the exact quotient and remainder, the remainder compared with half the divisor.
 * Nothing is approximated, so the rounding, ties included, is that of the exact value.
 * X is estimated from the binary exponent as X0 = floor(log10(2) * floor(log2 |v|)), which is X or
 * X - 1; when it is X - 1 the scaled integer has 18 digits and one more exact division by 10 (its
 * last digit, and whether anything was left below it) gives the 17. Rounding up can carry
 * 99999999999999999.5 into 10^17: then the digits are 10^16 and X grows by one, which can move %g
 * from the fixed to the exponent form, as printf does (it chooses the form after rounding).
 * These ranges hold 2^-53 <= |v| < 2^147 (1.1e-16..1.8e44, whole binades); smaller and larger
 * values, subnormals, inf and nan go to snprintf itself.
 */
#include "hx_fmt.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef unsigned __int128 u128;

#define P16 10000000000000000ULL   /* 10^16: the smallest 17-digit integer */
#define P17 100000000000000000ULL  /* 10^17 */
#define Q_MAX 32                   /* largest q: 2^53 * 5^32 < 2^128 */
#define K_MAX 27                   /* largest -q: 5^27 < 2^63 */

/* 5^k, k = 0..27 */
static const uint64_t pow5[K_MAX + 1] = {
  1ULL, 5ULL, 25ULL, 125ULL,
  625ULL, 3125ULL, 15625ULL, 78125ULL,
  390625ULL, 1953125ULL, 9765625ULL, 48828125ULL,
  244140625ULL, 1220703125ULL, 6103515625ULL, 30517578125ULL,
  152587890625ULL, 762939453125ULL, 3814697265625ULL, 19073486328125ULL,
  95367431640625ULL, 476837158203125ULL, 2384185791015625ULL, 11920928955078125ULL,
  59604644775390625ULL, 298023223876953125ULL, 1490116119384765625ULL, 7450580596923828125ULL,
};

/* an exact scaled value: its integer part and where its fraction lies */
typedef struct {
  uint64_t d;  /* integer part (< 10^18) */
  int half;    /* the fraction against 1/2: -1 below, 0 equal, 1 above */
  int nz;      /* 1 if the fraction is not zero */
} scaled;

/* |v| * 10^q = (m * 5^q) * 2^(e+q), q = 0..32; 0, or -1 when out of range */
static int scale_up(uint64_t m, int e, int q, scaled *s)
{
  u128 n = (u128)m * (q <= K_MAX ? pow5[q] : (u128)pow5[K_MAX] * pow5[q - K_MAX]);
  int sh = -(e + q);
  if (sh <= 0) {  /* an integer: no fraction (the result is < 10^18, so nothing overflows) */
    s->d = (uint64_t)(n << -sh);
    s->half = -1;
    s->nz = 0;
    return 0;
  }
  if (sh >= 128)
    return -1;
  u128 rest = n & (((u128)1 << sh) - 1), half = (u128)1 << (sh - 1);
  s->d = (uint64_t)(n >> sh);
  s->half = rest < half ? -1 : rest > half;
  s->nz = rest != 0;
  return 0;
}

/* |v| * 10^-k = (m * 2^(e-k)) / 5^k, k = 1..27; 0, or -1 when out of range */
static int scale_down(uint64_t m, int e, int k, scaled *s)
{
  int sh = e - k;
  if (sh < 0 || sh > 74)  /* m * 2^sh must fit in 127 bits */
    return -1;
  u128 n = (u128)m << sh, div = pow5[k];
  u128 rest = n % div;
  s->d = (uint64_t)(n / div);
  s->half = 2 * rest < div ? -1 : 2 * rest > div;
  s->nz = rest != 0;
  return 0;
}

/* the 17 digits of |v| = m * 2^e (10^16..10^17-1) into *d and the decimal exponent into *x,
 * from x0 = X or X - 1; 0, or -1 when out of the exact range */
static int digits17(uint64_t m, int e, int x0, uint64_t *d, int *x)
{
  scaled s;
  int q = 16 - x0;
  if (q > Q_MAX || -q > K_MAX || (q >= 0 ? scale_up(m, e, q, &s) : scale_down(m, e, -q, &s)) < 0)
    return -1;
  *x = x0;
  if (s.d >= P17) {  /* x0 was X - 1: one digit more than wanted; fold the last one in */
    int last = (int)(s.d % 10);
    s.d /= 10;
    s.half = last < 5 ? -1 : last > 5 ? 1 : s.nz;
    s.nz = s.nz || last;
    (*x)++;
  }
  if (s.half > 0 || (s.half == 0 && (s.d & 1)))  /* to nearest, ties to even */
    s.d++;
  if (s.d == P17) {  /* 99999999999999999.5 and above carried into the next power of ten */
    s.d = P16;
    (*x)++;
  }
  *d = s.d;
  return 0;
}

/* "00".."99": two digits at a time, in independent 32-bit chunks (one digit at a time by
 * dividing the 64-bit number by ten is a chain of 17 dependent divisions) */
static const char pairs[201] =
  "0001020304050607080910111213141516171819"
  "2021222324252627282930313233343536373839"
  "4041424344454647484950515253545556575859"
  "6061626364656667686970717273747576777879"
  "8081828384858687888990919293949596979899";

/* v < 10^8 as 8 digits at p */
static inline void put8(char *p, uint32_t v)
{
  uint32_t a = v / 10000, b = v % 10000;
  memcpy(p, pairs + 2 * (a / 100), 2);
  memcpy(p + 2, pairs + 2 * (a % 100), 2);
  memcpy(p + 4, pairs + 2 * (b / 100), 2);
  memcpy(p + 6, pairs + 2 * (b % 100), 2);
}

/* "%.17g"'s text of 17 digits d and decimal exponent x (sign apart) into t (at least
 * HX_FMT_G17_MAX + 16 bytes: the digits are moved in fixed blocks of 16 or 17, and only the first
 * bytes count); its length */
static int write_g(char *t, uint64_t d, int x)
{
  char dig[17];
  uint32_t hi = (uint32_t)(d / 100000000), lo = (uint32_t)(d % 100000000);  /* hi < 10^9 */
  dig[0] = (char)('0' + hi / 100000000);
  put8(dig + 1, hi % 100000000);
  put8(dig + 9, lo);
  int nd = 17;
  while (nd > 1 && dig[nd - 1] == '0')  /* %g drops trailing zeros */
    nd--;
  if (x < -4 || x >= 17) {  /* exponent form d.ddde+XX, at least two exponent digits */
    int ax = x < 0 ? -x : x, n = nd > 1 ? nd + 1 : 1;
    t[0] = dig[0];
    t[1] = '.';
    memcpy(t + 2, dig + 1, 16);
    t[n++] = 'e';
    t[n++] = x < 0 ? '-' : '+';
    if (ax >= 100)
      t[n++] = (char)('0' + ax / 100);
    t[n++] = (char)('0' + ax / 10 % 10);
    t[n++] = (char)('0' + ax % 10);
    return n;
  }
  if (x >= 0) {  /* ddd.ddd: x + 1 digits before the point */
    int whole = x + 1;
    memcpy(t, dig, 17);
    t[whole] = '.';
    memcpy(t + whole + 1, dig + whole, 16);
    return nd > whole ? nd + 1 : whole;
  }
  memcpy(t, "0.0000", 6);  /* 0.000ddd: -x - 1 zeros after the point */
  memcpy(t + 1 - x, dig, 17);
  return 1 - x + nd;
}

int hx_fmt_g17(char *buf, size_t len, double v)
{
  uint64_t bits;
  memcpy(&bits, &v, sizeof(bits));
  int neg = (int)(bits >> 63), be = (int)(bits >> 52 & 0x7ff);
  uint64_t frac = bits & ((1ULL << 52) - 1);
  char t[HX_FMT_G17_MAX + 16];
  int n = 0;
  if (neg)
    t[n++] = '-';
  if (be == 0 && frac == 0) {
    t[n++] = '0';
  } else {
    uint64_t d;
    int x;
    /* floor(log10(2) * b) for b = floor(log2 |v|): exact for |b| <= 1100 (the shift of a
     * negative number is arithmetic in GCC and Clang) */
    int b = be - 1023, x0 = (b * 78913) >> 18;
    if (be == 0 || be == 0x7ff || digits17(frac | 1ULL << 52, be - 1075, x0, &d, &x) < 0)
      return snprintf(buf, len, "%.17g", v);
    n += write_g(t + n, d, x);
  }
  if (len) {
    size_t k = (size_t)n < len - 1 ? (size_t)n : len - 1;
    memcpy(buf, t, k);
    buf[k] = '\0';
  }
  return n;
}
