/* hx_check: the few assertions the unit tests need.
 *
 * Each check prints the file, the line, the expression and the values when it
 * fails, and counts the failure; hx_check_done() returns the exit code (0 when
 * every check passed), so a test is `return hx_check_done();`.
 */
#ifndef HX_CHECK_H
#define HX_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int hx_check_failed;
static int hx_check_count;

static inline void hx_check_fail(const char *file, int line, const char *what)
{
  hx_check_failed++;
  fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what);
}

/* cond must hold */
#define CHECK(cond) \
  do { hx_check_count++; if (!(cond)) hx_check_fail(__FILE__, __LINE__, #cond); } while (0)

/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol) \
  do { double a_ = (a), b_ = (b), t_ = (tol); hx_check_count++; \
       if (!(fabs(a_ - b_) <= t_)) { \
         fprintf(stderr, "  %s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", #a, a_, #b, b_, fabs(a_ - b_), t_); \
         hx_check_fail(__FILE__, __LINE__, "CHECK_NEAR(" #a ", " #b ")"); } } while (0)

/* |a - b| <= rel * max(|b|, floor): relative, with an absolute floor for values near zero */
#define CHECK_REL(a, b, rel, floor) \
  do { double a_ = (a), b_ = (b), r_ = (rel), f_ = (floor); hx_check_count++; \
       double s_ = fabs(b_) > f_ ? fabs(b_) : f_; \
       if (!(fabs(a_ - b_) <= r_ * s_)) { \
         fprintf(stderr, "  %s = %.17g, %s = %.17g, rel diff = %.3g > %.3g\n", #a, a_, #b, b_, fabs(a_ - b_) / s_, r_); \
         hx_check_fail(__FILE__, __LINE__, "CHECK_REL(" #a ", " #b ")"); } } while (0)

/* two strings are equal */
#define CHECK_STR(a, b) \
  do { const char *a_ = (a), *b_ = (b); hx_check_count++; \
       if (!a_ || !b_ || strcmp(a_, b_) != 0) { \
         fprintf(stderr, "  got:      %s\n  expected: %s\n", a_ ? a_ : "(null)", b_ ? b_ : "(null)"); \
         hx_check_fail(__FILE__, __LINE__, "CHECK_STR(" #a ", " #b ")"); } } while (0)

/* exit code of the test: 0 if every check passed */
static inline int hx_check_done(void)
{
  printf("%d checks, %d failed\n", hx_check_count, hx_check_failed);
  return hx_check_failed ? 1 : 0;
}

#endif
