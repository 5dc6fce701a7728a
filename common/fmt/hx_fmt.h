/* hx_fmt: numbers as text, fast and byte for byte what the C library prints.
 *
 * hx_fmt_g17 prints a double exactly as glibc's printf("%.17g") does (17 significant digits,
 * which read back as the very same double), without going through printf's multi-precision
 * path: for 2^-53 <= |v| < 2^147 (1.1e-16..1.8e44) the 17 digits come from one exact 128-bit
 * integer product or quotient, rounded half to even on the exact value; other values
 * (subnormals, the extremes, inf, nan) are passed to snprintf. See hx_fmt.c for why it is exact.
 */
#ifndef HX_FMT_H
#define HX_FMT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HX_FMT_G17_MAX 32  /* bytes that always hold a "%.17g" text and its NUL */

/* v as "%.17g" into buf (len bytes, NUL-terminated, truncated like snprintf); its length in chars */
int hx_fmt_g17(char *buf, size_t len, double v);

#ifdef __cplusplus
}
#endif

#endif
