/* hx_openloop: scripted actuator inputs (see hx_openloop.h). */
#include "hx_openloop.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* name of a kind */
const char *hx_openloop_kind_name(hx_ol_kind kind)
{
  static const char *const names[] = {"rotor", "virtual", "wrench"};
  return (kind >= HX_OL_ROTOR && kind <= HX_OL_WRENCH) ? names[kind] : "unknown";
}

/* an empty script of that kind */
void hx_openloop_init(hx_openloop_cfg *cfg, const hx_rotor_cfg *rotor, hx_ol_kind kind)
{
  memset(cfg, 0, sizeof(*cfg));
  cfg->rotor = *rotor;
  cfg->kind = kind;
  cfg->n_ch = kind == HX_OL_ROTOR ? rotor->n : 4;
  if (cfg->n_ch > HX_OL_MAX_CH)
    cfg->n_ch = HX_OL_MAX_CH;
  for (int c = 0; c < HX_OL_MAX_CH; c++)
    cfg->traj[c].kind = HX_TRAJ_CONST;
}

/* skip spaces, tabs and commas */
static const char *skip_sep(const char *p, const char *end)
{
  while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r'))
    p++;
  return p;
}

/* parse the numbers of one line [p, end) into v (at most max); returns the count, or -1 */
static int parse_line(const char *p, const char *end, double *v, int max)
{
  char buf[64];
  int n = 0;
  for (p = skip_sep(p, end); p < end && *p != '#'; p = skip_sep(p, end)) {
    const char *q = p;
    while (q < end && *q != ' ' && *q != '\t' && *q != ',' && *q != '\r' && *q != '#')
      q++;
    size_t len = (size_t)(q - p);
    if (n >= max || len >= sizeof(buf))
      return -1;
    memcpy(buf, p, len);
    buf[len] = 0;
    char *stop;
    v[n] = strtod(buf, &stop);
    if (*stop != 0 || !isfinite(v[n]))
      return -1;
    n++;
    p = q;
  }
  return n;
}

/* check one row's count and time against the previous; returns 0 or -1 with a message */
static int check_row(const hx_openloop_cfg *cfg, int got, double t, char *msg, size_t len)
{
  if (got != cfg->n_ch + 1) {
    snprintf(msg, len, "expected t and %d values (got %d numbers)", cfg->n_ch, got);
    return -1;
  }
  if (cfg->n_rows >= HX_OL_MAX_ROWS) {
    snprintf(msg, len, "more than %d rows", HX_OL_MAX_ROWS);
    return -1;
  }
  if (cfg->n_rows > 0 && !(t > cfg->t[cfg->n_rows - 1])) {
    snprintf(msg, len, "time %g not after the previous row's %g", t, cfg->t[cfg->n_rows - 1]);
    return -1;
  }
  return 0;
}

/* fill the table from text */
int hx_openloop_parse_table(hx_openloop_cfg *cfg, const char *text, size_t len, const char *name,
                            char *err, size_t errlen)
{
  const char *p = text, *end = text + len;
  int line = 0;
  cfg->n_rows = 0;
  cfg->source = HX_OL_TABLE;
  while (p < end) {
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    if (!eol)
      eol = end;
    line++;
    double v[HX_OL_MAX_CH + 2];
    char msg[160];
    int got = parse_line(p, eol, v, cfg->n_ch + 2);
    if (got < 0) {
      snprintf(err, errlen, "%s:%d: not a row of numbers", name, line);
      return -1;
    }
    if (got > 0) {
      if (check_row(cfg, got, v[0], msg, sizeof(msg)) != 0) {
        snprintf(err, errlen, "%s:%d: %s", name, line, msg);
        return -1;
      }
      cfg->t[cfg->n_rows] = v[0];
      memcpy(cfg->v[cfg->n_rows], v + 1, sizeof(double) * cfg->n_ch);
      cfg->n_rows++;
    }
    p = eol + 1;
  }
  if (cfg->n_rows == 0) {
    snprintf(err, errlen, "%s:%d: no rows", name, line);
    return -1;
  }
  return 0;
}

/* index of the last row at or before t (0 before the first) */
static int table_row(const hx_openloop_cfg *cfg, double t)
{
  int lo = 0, hi = cfg->n_rows - 1;
  if (t >= cfg->t[hi])
    return hi;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (cfg->t[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* table values at t: held outside the rows, held or interpolated between them */
static void table_values(const hx_openloop_cfg *cfg, double t, double *values)
{
  int r = table_row(cfg, t);
  double f = 0;
  if (cfg->interp == HX_OL_LINEAR && r + 1 < cfg->n_rows && t > cfg->t[r])
    f = (t - cfg->t[r]) / (cfg->t[r + 1] - cfg->t[r]);
  for (int c = 0; c < cfg->n_ch; c++) {
    double a = cfg->v[r][c];
    values[c] = f > 0 ? a + f * (cfg->v[r + 1][c] - a) : a;
  }
}

/* channel values at time t, base included */
void hx_openloop_values(const hx_openloop_cfg *cfg, double t, double *values)
{
  if (cfg->source == HX_OL_TABLE && cfg->n_rows > 0) {
    table_values(cfg, t, values);
  } else {
    for (int c = 0; c < cfg->n_ch; c++)
      hx_traj_eval(&cfg->traj[c], t, &values[c], NULL, NULL);
  }
  for (int c = 0; c < cfg->n_ch; c++)
    values[c] += cfg->base[c];
}

/* channel values to rotor speeds, before clamping (wrench: allocated, which clamps) */
static void to_speeds(const hx_openloop_cfg *cfg, hx_openloop_out *out)
{
  if (cfg->kind == HX_OL_ROTOR) {
    for (int i = 0; i < cfg->rotor.n; i++)
      out->omega[i] = out->values[i];
  } else if (cfg->kind == HX_OL_VIRTUAL) {
    hx_mix(&cfg->rotor, out->values, out->omega);
  } else {
    hx_alloc al;
    hx_alloc_result res;
    if (hx_alloc_build(&al, &cfg->rotor, NULL) != 0) {
      for (int i = 0; i < cfg->rotor.n; i++)
        out->omega[i] = cfg->rotor.omega_min;
      return;
    }
    hx_alloc_solve(&al, out->values, &res);
    memcpy(out->omega, res.omega, sizeof(out->omega));
    memcpy(out->sat_pos, res.sat_pos, sizeof(out->sat_pos));
    memcpy(out->sat_neg, res.sat_neg, sizeof(out->sat_neg));
    out->clamped = res.clamped;
  }
}

/* rotor commands at time t */
int hx_openloop_eval(const hx_openloop_cfg *cfg, double t, hx_openloop_out *out)
{
  memset(out, 0, sizeof(*out));
  out->n = cfg->rotor.n;
  hx_openloop_values(cfg, t, out->values);
  to_speeds(cfg, out);
  for (int i = 0; i < cfg->rotor.n; i++)
    if (!isfinite(out->omega[i]))
      out->omega[i] = cfg->rotor.omega_min;  // a non-finite script value stops that rotor
  out->clamped += hx_rotor_clamp(&cfg->rotor, out->omega);
  hx_alloc_virtual(&cfg->rotor, out->omega, out->u);
  return out->clamped;
}
