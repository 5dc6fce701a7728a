/* hx_sweep: a scenario run over a grid of settings (see the header). */
#include "hx_sweep.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cosim.h"
#include "hx_math.h"

#define SAT_TOL 1e-6   /* rad/s, a command this close to a rotor limit is at it (as hexsim compare) */

static const char *const status_names[] = {"completed", "aborted", "refused", "crashed"};

/* copy at most cap - 1 characters of text[0..len), trimmed of spaces; 0, or -1 if empty or long */
static int copy_trimmed(char *dst, size_t cap, const char *text, size_t len)
{
  while (len > 0 && (*text == ' ' || *text == '\t'))
    text++, len--;
  while (len > 0 && (text[len - 1] == ' ' || text[len - 1] == '\t'))
    len--;
  if (len == 0 || len >= cap)
    return -1;
  memcpy(dst, text, len);
  dst[len] = '\0';
  return 0;
}

/* a double of the whole text; 0, or -1 */
static int parse_double(const char *text, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(text, &end);
  return end == text || *end != '\0' || errno != 0 || !isfinite(*v) ? -1 : 0;
}

/* "LO:HI:N" into the axis; 1 if it is one, 0 if the text is no range (no ':'), -1 on a bad range */
static int parse_range(hx_sweep_axis *ax, const char *text, char *err, size_t errlen)
{
  char part[3][HX_SWEEP_TEXT];
  const char *c1 = strchr(text, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1)
    return 0;
  char *end = NULL;
  long n = 0;
  if (c2 && !strchr(c2 + 1, ':') && copy_trimmed(part[0], sizeof part[0], text, (size_t)(c1 - text)) == 0 &&
      copy_trimmed(part[1], sizeof part[1], c1 + 1, (size_t)(c2 - c1 - 1)) == 0 &&
      copy_trimmed(part[2], sizeof part[2], c2 + 1, strlen(c2 + 1)) == 0)
    n = strtol(part[2], &end, 10);
  if (!end || *end != '\0' || n < 1 || n > HX_SWEEP_MAX_VALUES || parse_double(part[0], &ax->lo) < 0 ||
      parse_double(part[1], &ax->hi) < 0) {
    snprintf(err, errlen, "%s: a range is LO:HI:N with numbers LO, HI and 1 <= N <= %d (got '%s')",
             ax->key, HX_SWEEP_MAX_VALUES, text);
    return -1;
  }
  ax->range = 1;
  ax->n = (int)n;
  for (int i = 0; i < ax->n; i++) {
    // the last value is HI itself, not LO plus a rounded sum
    double v = i == 0 ? ax->lo : i == ax->n - 1 ? ax->hi : ax->lo + (ax->hi - ax->lo) * i / (ax->n - 1);
    snprintf(ax->value[i], HX_SWEEP_TEXT, "%.10g", v);
  }
  return 1;
}

int hx_sweep_add_axis(hx_sweep_spec *sp, const char *text, char *err, size_t errlen)
{
  const char *eq = strchr(text, '=');
  if (sp->n_axes >= HX_SWEEP_MAX_AXES) {
    snprintf(err, errlen, "at most %d grid axes", HX_SWEEP_MAX_AXES);
    return -1;
  }
  hx_sweep_axis *ax = &sp->axis[sp->n_axes];
  memset(ax, 0, sizeof *ax);
  if (!eq || copy_trimmed(ax->key, sizeof ax->key, text, (size_t)(eq - text)) < 0 || strchr(ax->key, ' ')) {
    snprintf(err, errlen, "a grid axis is KEY=V1,V2,... or KEY=LO:HI:N (got '%s')", text);
    return -1;
  }
  for (int i = 0; i < sp->n_axes; i++)
    if (strcmp(sp->axis[i].key, ax->key) == 0) {
      snprintf(err, errlen, "%s: swept twice", ax->key);
      return -1;
    }
  int r = parse_range(ax, eq + 1, err, errlen);
  if (r < 0)
    return -1;
  for (const char *p = eq + 1; r == 0;) {
    const char *end = strchr(p, ',');
    size_t len = end ? (size_t)(end - p) : strlen(p);
    if (ax->n >= HX_SWEEP_MAX_VALUES || copy_trimmed(ax->value[ax->n], HX_SWEEP_TEXT, p, len) < 0) {
      snprintf(err, errlen, "%s: values are V1,V2,... (at most %d, none empty; got '%s')", ax->key,
               HX_SWEEP_MAX_VALUES, eq + 1);
      return -1;
    }
    ax->n++;
    if (!end)
      break;
    p = end + 1;
  }
  sp->n_axes++;
  return 0;
}

/* one variant "NAME" or "LABEL=NAME+KEY=VALUE+..." of text[0..len) */
static int add_ctl(hx_sweep_spec *sp, const char *text, size_t len, char *err, size_t errlen)
{
  char item[HX_SWEEP_TEXT * 2];
  if (sp->n_ctl >= HX_SWEEP_MAX_CTL || copy_trimmed(item, sizeof item, text, len) < 0) {
    snprintf(err, errlen, "--controllers: at most %d variants, none empty", HX_SWEEP_MAX_CTL);
    return -1;
  }
  hx_sweep_ctl *c = &sp->ctl[sp->n_ctl];
  memset(c, 0, sizeof *c);
  char *eq = strchr(item, '='), *name = eq ? eq + 1 : item;
  char *plus = strchr(name, '+');
  size_t name_len = plus ? (size_t)(plus - name) : strlen(name);
  if ((eq && copy_trimmed(c->label, sizeof c->label, item, (size_t)(eq - item)) < 0) || name_len == 0 ||
      snprintf(c->set[0], HX_SWEEP_TEXT, "%s=%.*s", HX_SWEEP_CTL_KEY, (int)name_len, name) >= HX_SWEEP_TEXT) {
    snprintf(err, errlen, "--controllers: a variant is NAME or LABEL=NAME+KEY=VALUE+... (got '%s')", item);
    return -1;
  }
  if (!eq)
    snprintf(c->label, sizeof c->label, "%.*s", (int)name_len, name);
  c->n_sets = 1;
  for (char *p = plus; p; p = strchr(p + 1, '+')) {
    char *end = strchr(p + 1, '+');
    size_t l = end ? (size_t)(end - p - 1) : strlen(p + 1);
    if (c->n_sets >= HX_SWEEP_MAX_CTL_SETS || copy_trimmed(c->set[c->n_sets], HX_SWEEP_TEXT, p + 1, l) < 0 ||
        !strchr(c->set[c->n_sets], '=')) {
      snprintf(err, errlen, "--controllers: %s: each +KEY=VALUE needs a key and a '=' (at most %d)",
               c->label, HX_SWEEP_MAX_CTL_SETS - 1);
      return -1;
    }
    c->n_sets++;
  }
  for (int i = 0; i < sp->n_ctl; i++)
    if (strcmp(sp->ctl[i].label, c->label) == 0) {
      snprintf(err, errlen, "--controllers: %s given twice", c->label);
      return -1;
    }
  sp->n_ctl++;
  return 0;
}

int hx_sweep_add_controllers(hx_sweep_spec *sp, const char *list, char *err, size_t errlen)
{
  for (const char *p = list;;) {
    const char *end = strchr(p, ',');
    if (add_ctl(sp, p, end ? (size_t)(end - p) : strlen(p), err, errlen) < 0)
      return -1;
    if (!end)
      return 0;
    p = end + 1;
  }
}

/* points per controller variant */
static long per_ctl(const hx_sweep_spec *sp)
{
  if (sp->random > 0)
    return sp->random;
  long n = 1;
  for (int i = 0; i < sp->n_axes; i++)
    n *= sp->axis[i].n;
  return n;
}

long hx_sweep_count(const hx_sweep_spec *sp)
{
  return per_ctl(sp) * (sp->n_ctl > 0 ? sp->n_ctl : 1);
}

/* splitmix64: a well-mixed 64-bit function of x */
static uint64_t mix64(uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/* the draw of axis a in sample i: uniform in [0, 1), a function of (seed, i, a) alone */
static double draw(const hx_sweep_spec *sp, long i, int a)
{
  uint64_t x = mix64(sp->seed ^ mix64((uint64_t)i * HX_SWEEP_MAX_AXES + (uint64_t)a));
  return (double)(x >> 11) * 0x1.0p-53;
}

void hx_sweep_point_of(const hx_sweep_spec *sp, long id, hx_sweep_point *pt)
{
  long n = per_ctl(sp), rem = id % n;
  memset(pt, 0, sizeof *pt);
  pt->id = id;
  pt->ctl = sp->n_ctl > 0 ? (int)(id / n) : -1;
  for (int a = sp->n_axes - 1; a >= 0; a--) {
    const hx_sweep_axis *ax = &sp->axis[a];
    if (sp->random > 0 && ax->range) {
      snprintf(pt->value[a], HX_SWEEP_TEXT, "%.9g", ax->lo + (ax->hi - ax->lo) * draw(sp, rem, a));
    } else {
      long k = sp->random > 0 ? (long)(draw(sp, rem, a) * ax->n) : rem % ax->n;
      snprintf(pt->value[a], HX_SWEEP_TEXT, "%s", ax->value[k < ax->n ? k : ax->n - 1]);
    }
    if (sp->random == 0)
      rem /= ax->n;
  }
  for (int a = 0; a < sp->n_axes; a++)
    snprintf(pt->set[pt->n_sets++], HX_SWEEP_TEXT, "%.*s=%s", HX_SWEEP_TEXT / 2, sp->axis[a].key,
             pt->value[a]);
  for (int s = 0; pt->ctl >= 0 && s < sp->ctl[pt->ctl].n_sets; s++)
    snprintf(pt->set[pt->n_sets++], HX_SWEEP_TEXT, "%s", sp->ctl[pt->ctl].set[s]);
}

const char *hx_sweep_ctl_label(const hx_sweep_spec *sp, const hx_sweep_point *pt)
{
  return pt->ctl >= 0 ? sp->ctl[pt->ctl].label : "scenario";
}

int hx_sweep_figures(const hx_scenario *sc, const char *dir, hx_compare_metrics *m, char *err,
                     size_t errlen)
{
  hx_compare_cfg cfg = {.t0 = 0, .t1 = sc->duration, .n_rotors = sc->plant.rotor.n,
                        .omega_min = sc->plant.rotor.omega_min, .omega_max = sc->plant.rotor.omega_max,
                        .sat_tol = SAT_TOL};
  return hx_compare_run(sc, &cfg, dir, NULL, m, err, errlen);
}

/* figure / limit, 0 without a limit */
static double ratio(double figure, double limit)
{
  if (isinf(limit))
    return 0;
  return limit > 0 ? figure / limit : (figure > 0 ? INFINITY : 0);
}

double hx_sweep_margin(const hx_envelope *env, const hx_compare_metrics *m)
{
  double r = fmax(ratio(m->tilt_max, env->max_tilt), ratio(m->pos_max, env->max_pos_err));
  return fmax(r, ratio(m->sat_time, env->max_sat));
}

/* the point's outcome after a run that started */
static void judge(const hx_scenario *sc, const char *dir, hx_sweep_result *res)
{
  char err[HX_SWEEP_REASON_MAX - 16];
  if (hx_sweep_figures(sc, dir, &res->m, err, sizeof err) < 0) {
    if (res->status == HX_SWEEP_COMPLETED) {
      res->status = HX_SWEEP_ABORTED;
      snprintf(res->reason, sizeof res->reason, "figures: %s", err);
    }
    return;
  }
  if (res->status == HX_SWEEP_COMPLETED && !(isfinite(res->m.pos_rmse) && isfinite(res->m.att_rmse))) {
    res->status = HX_SWEEP_ABORTED;
    snprintf(res->reason, sizeof res->reason, "diverged: the state is not finite");
  }
  res->has_envelope = sc->envelope.set;
  res->margin = hx_sweep_margin(&sc->envelope, &res->m);
  res->pass = res->status == HX_SWEEP_COMPLETED && !(res->margin > 1);
}

void hx_sweep_run(const char *path, const char *const *sets, int nsets, const hx_sweep_point *pt,
                  const char *dir, hx_sweep_result *res)
{
  const char *all[256];
  int n = 0;
  memset(res, 0, sizeof *res);
  res->margin = NAN;
  for (int i = 0; i < nsets && n < 256; i++)
    all[n++] = sets[i];
  for (int i = 0; i < pt->n_sets && n < 256; i++)
    all[n++] = pt->set[i];
  hx_scenario *sc = malloc(sizeof *sc);
  if (!sc) {
    res->status = HX_SWEEP_CRASHED;
    snprintf(res->reason, sizeof res->reason, "out of memory");
    return;
  }
  if (hx_scenario_load(path, all, n, sc, res->reason, sizeof res->reason) < 0) {
    res->status = HX_SWEEP_REFUSED;
    free(sc);
    return;
  }
  res->has_envelope = sc->envelope.set;
  hx_cosim_result cr;
  int rc = hx_cosim_run(sc, "sweep", dir, &cr);
  res->steps = cr.steps;
  res->status = rc == 0 ? HX_SWEEP_COMPLETED : HX_SWEEP_ABORTED;
  snprintf(res->reason, sizeof res->reason, "%s", rc == 0 ? "" : cr.reason);
  if (cr.started)
    judge(sc, dir, res);
  free(sc);
}

/* ------------------------------------------------------------ CSV rows */

int hx_sweep_csv_field(char *buf, size_t len, size_t *n, const char *text)
{
  int quote = text[0] == ' ' || (text[0] && text[strlen(text) - 1] == ' ') || strpbrk(text, ",\"\r\n") != NULL;
  size_t k = *n;
  if (quote && k < len)
    buf[k++] = '"';
  for (const char *p = text; *p && k < len; p++) {
    char c = *p == '\n' || *p == '\r' ? ' ' : *p;
    if (c == '"' && k < len)
      buf[k++] = '"';
    if (k < len)
      buf[k++] = c;
  }
  if (quote && k < len)
    buf[k++] = '"';
  if (k >= len)
    return -1;
  buf[k] = '\0';
  *n = k;
  return 0;
}

int hx_sweep_csv_split(char *line, char **field, int max)
{
  int n = 0;
  char *r = line, *w = line;
  line[strcspn(line, "\r\n")] = '\0';
  while (n < max) {
    field[n++] = w;
    int quoted = *r == '"';
    r += quoted;
    for (; *r; r++) {
      if (quoted && *r == '"') {
        if (r[1] != '"') {
          quoted = 0;
          continue;
        }
        r++;
      } else if (!quoted && *r == ',') {
        break;
      }
      *w++ = *r;
    }
    int more = *r == ',';
    *w++ = '\0';
    if (!more)
      break;
    r++;
  }
  return n;
}

/* append formatted text to buf at *n; -1 when full */
static int put(char *buf, size_t len, size_t *n, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int put(char *buf, size_t len, size_t *n, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int r = *n < len ? vsnprintf(buf + *n, len - *n, fmt, ap) : -1;
  va_end(ap);
  if (r < 0 || (size_t)r >= len - *n)
    return -1;
  *n += (size_t)r;
  return 0;
}

/* the figure columns, in row order */
static const char *const figure_cols =
  "status,reason,steps,max_tilt[deg],pos_rmse[m],pos_max[m],att_rmse[deg],att_max[deg],alt_max[m],"
  "sat_time[s],effort[s],margin,pass\n";

int hx_sweep_header(const hx_sweep_spec *sp, char *buf, size_t len)
{
  size_t n = 0;
  if (put(buf, len, &n, "point,") < 0)
    return -1;
  for (int a = 0; a < sp->n_axes; a++)
    if (hx_sweep_csv_field(buf, len, &n, sp->axis[a].key) < 0 || put(buf, len, &n, ",") < 0)
      return -1;
  return put(buf, len, &n, "controller,%s", figure_cols) < 0 ? -1 : (int)n;
}

int hx_sweep_row_key(const hx_sweep_spec *sp, const hx_sweep_point *pt, char *buf, size_t len)
{
  size_t n = 0;
  if (put(buf, len, &n, "%ld,", pt->id) < 0)
    return -1;
  for (int a = 0; a < sp->n_axes; a++)
    if (hx_sweep_csv_field(buf, len, &n, pt->value[a]) < 0 || put(buf, len, &n, ",") < 0)
      return -1;
  if (hx_sweep_csv_field(buf, len, &n, hx_sweep_ctl_label(sp, pt)) < 0 || put(buf, len, &n, ",") < 0)
    return -1;
  return (int)n;
}

int hx_sweep_row_result(const hx_sweep_result *res, char *buf, size_t len)
{
  size_t n = 0;
  const hx_compare_metrics *m = &res->m;
  if (put(buf, len, &n, "%s,", status_names[res->status]) < 0 ||
      hx_sweep_csv_field(buf, len, &n, res->reason) < 0 || put(buf, len, &n, ",%ld,", res->steps) < 0)
    return -1;
  // no figures: refused, crashed, or aborted before the first state; such a point fails an envelope
  if (res->status == HX_SWEEP_REFUSED || res->status == HX_SWEEP_CRASHED || m->n_state == 0)
    return put(buf, len, &n, ",,,,,,,,,%s\n", res->has_envelope ? "no" : "") < 0 ? -1 : (int)n;
  if (put(buf, len, &n, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,", hx_rad2deg(m->tilt_max), m->pos_rmse,
          m->pos_max, hx_rad2deg(m->att_rmse), hx_rad2deg(m->att_max), m->alt_max, m->sat_time, m->effort) < 0)
    return -1;
  if (!res->has_envelope)
    return put(buf, len, &n, ",\n") < 0 ? -1 : (int)n;
  return put(buf, len, &n, "%.6g,%s\n", res->margin, res->pass ? "yes" : "no") < 0 ? -1 : (int)n;
}

int hx_sweep_row(const hx_sweep_spec *sp, const hx_sweep_point *pt, const hx_sweep_result *res,
                 char *buf, size_t len)
{
  int k = hx_sweep_row_key(sp, pt, buf, len);
  int r = k < 0 ? -1 : hx_sweep_row_result(res, buf + k, len - (size_t)k);
  return r < 0 ? -1 : k + r;
}

long hx_sweep_row_id(const char *row)
{
  char *end;
  errno = 0;
  long id = strtol(row, &end, 10);
  return end == row || *end != ',' || errno != 0 || id < 0 || row[0] == '-' || row[0] == '+' ? -1 : id;
}
