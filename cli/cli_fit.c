/* cli_fit: `hexsim fit-geometry`, the unknown dimensions of a scenario's vehicle fitted by least
 * squares to tables of its mass-property extremes over the arm's workspace (the paper's Tables 2
 * and 3), written as a scenario overlay.
 *
 * The tables and the parameter vector are data (scenarios/paper-tables.yaml says how): each
 * parameter sets scenario keys, so the model of one evaluation is "load the scenario with those
 * --set items, sweep the joint grid, take the extremes" (common/ident/hx_fit.c), and the fitted
 * scenario is the same settings laid over the input. Levenberg-Marquardt on a coarse grid
 * first, then on the grid `hexsim massprops --sweep` uses, so the reported residuals are what
 * that command shows for the overlay.
 */
#include "cli.h"
#include "cli_yaml.h"
#include "hx_fit.h"
#include "hx_math.h"
#include "hx_scenario.h"
#include "hx_yoverlay.h"
#include "hx_yparse.h"
#include "hx_yschema.h"

#include <errno.h>
#include <getopt.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CMD "fit-geometry"
#define FIT_MAX_KEYS 8                                          /* keys one parameter sets */
#define FIT_MAX_SETS (CLI_MAX_SETS + HX_FIT_MAX_PAR * FIT_MAX_KEYS) /* --set items of one evaluation */
#define FIT_SET_LEN 192                                         /* longest KEY=VALUE */

typedef struct {
  const char *scenario;        /* scenario file */
  char tables[PATH_MAX];       /* tables file */
  const char *out;             /* overlay to write */
  const char *name;            /* overlay's scenario name, or NULL for its file name */
  cli_sets sets;               /* --set items laid over the scenario (and kept in the overlay) */
  long steps;                  /* grid points per joint of the coarse fit */
  long final_steps;            /* grid points per joint of the final fit and the report */
  long max_iter;               /* iterations per stage, at most */
  double weight[HX_FIT_NFIG];  /* --weight overrides, NAN where none */
  int about;                   /* --inertia-about: -1 for the tables file's, else an hx_fit_about */
  int quiet;                   /* no progress */
  char command[2048];          /* the command line, for the overlay's header */
} fit_opts;

/* one fitted parameter: the scenario keys it sets */
typedef struct {
  char name[32];                   /* label */
  char unit[16];                   /* unit of its value */
  double lo, hi;                   /* range the fit stays in */
  double start;                    /* the scenario's value (first key / its factor) */
  int n_keys;                      /* keys it sets */
  char key[FIT_MAX_KEYS][128];     /* scenario keys, as --set takes them */
  double factor[FIT_MAX_KEYS];     /* key value = factor * parameter */
} fit_param;

/* one figure's row of the tables file, before it is stored in hx_fit_tables' columns */
typedef struct {
  double max, min;                 /* m or kg m^2, max > min */
  double weight;                   /* >= 0; 0 leaves the figure out of the fit */
} fit_entry;

/* what the tables file holds */
typedef struct {
  char source[128];                /* where the tables come from */
  hx_fit_about about;              /* what the tables' inertia is about */
  fit_entry entry[HX_FIT_NFIG];    /* the tables as read, in hx_fit's figure order */
  hx_fit_tables t;                 /* the tables, weights and scales */
  int n_par;                       /* parameters */
  fit_param par[HX_FIT_MAX_PAR];
} fit_spec;
_Static_assert(sizeof(hx_fit_about) == sizeof(int), "inertia_about is read as an enum");

/* the state of one fit */
typedef struct {
  const fit_opts *o;
  const fit_spec *spec;
  hx_scenario *sc;                       /* the scenario of the last evaluation */
  int steps;                             /* grid of the current stage */
  char buf[FIT_MAX_SETS][FIT_SET_LEN];   /* KEY=VALUE texts of the last evaluation */
  const char *sets[FIT_MAX_SETS];        /* pointers to them (and to the user's --set items) */
  int n_sets;
  char err[1024];                        /* why the last evaluation failed */
  hx_fit_extremes ex;                    /* extremes of the last evaluation */
} fit_ctx;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim fit-geometry SCENARIO [--tables FILE] [--out FILE] [--name NAME]\n"
          "                           [--steps N] [--final-steps N] [--max-iter N]\n"
          "                           [--weight FIGURE=W]... [--inertia-about cg|o]\n"
          "                           [--set KEY=VALUE]... [--quiet]\n"
          "\n"
          "Fit the unknown dimensions of a scenario's vehicle (airframe box, link lengths, mount\n"
          "offsets: the parameters listed in the tables file) so that the extremes of its CG and\n"
          "inertia over the arm's workspace match tables such as the paper's Tables 2 and 3, by\n"
          "least squares (Levenberg-Marquardt, finite-difference Jacobian). Prints each\n"
          "parameter and, for every table entry, ours, the table's and the difference; writes\n"
          "the fitted dimensions as a scenario overlay (base: SCENARIO) for\n"
          "`hexsim massprops OVERLAY --sweep` or `hexsim run`.\n"
          "\n"
          "  --tables FILE      tables and parameters (default: paper-tables.yaml beside SCENARIO;\n"
          "                     the format is described at the top of scenarios/paper-tables.yaml)\n"
          "  --out FILE         overlay to write (default fitted-geometry.yaml)\n"
          "  --name NAME        the overlay's scenario name (default: its file name)\n"
          "  --steps N          grid points per joint of the first, coarse fit (default 13)\n"
          "  --final-steps N    grid points per joint of the final fit and of the reported\n"
          "                     residuals (default 37, as hexsim massprops --sweep)\n"
          "  --max-iter N       iterations per stage, at most (default 100)\n"
          "  --weight FIG=W     weight of one figure (X_B, Y_B, Z_B, Jxx, Jyy, Jzz, Jxy, Jxz,\n"
          "                     Jyz), over the tables file's; 0 leaves it out (repeatable)\n"
          "  --inertia-about cg|o  take the inertia about the composite CG (as hexsim massprops\n"
          "                     prints it) or about O, over the tables file's inertia_about\n"
          "  --set KEY=VALUE    override a scenario key; kept in the overlay (repeatable)\n"
          "  --quiet            no progress on stderr\n"
          "\n"
          "A residual is weight * (ours - table) / (the table's max - min of that figure); the\n"
          "cost is their sum of squares. Units: m for the CG, kg m^2 for the inertia.\n");
}

/* parse --weight FIG=W; 0, or -1 with a message */
static int parse_weight(const char *arg, fit_opts *o)
{
  const char *eq = strchr(arg, '=');
  char name[16], *end = NULL;
  snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - arg) : 0, arg);
  int fig = eq ? hx_fit_figure_index(name) : -1;
  double w = eq ? strtod(eq + 1, &end) : -1.0;
  if (fig < 0 || end == eq + 1 || *end != '\0' || !(w >= 0.0) || !isfinite(w)) {
    cli_error(CMD, "--weight takes FIGURE=W, FIGURE one of X_B, Y_B, Z_B, Jxx, Jyy, Jzz, Jxy, "
              "Jxz, Jyz and W >= 0 (got '%s')", arg);
    return -1;
  }
  o->weight[fig] = w;
  return 0;
}

/* parse a count option >= min; 0, or -1 with a message */
static int parse_count_opt(const char *opt, const char *arg, long min, long *out)
{
  if (cli_parse_count(arg, out) != 0 || *out < min) {
    cli_error(CMD, "--%s takes an integer >= %ld (got '%s')", opt, min, arg);
    return -1;
  }
  return 0;
}

/* the default tables file: paper-tables.yaml in the scenario's folder */
static void default_tables(const char *scenario, char *path, size_t len)
{
  char copy[PATH_MAX];
  snprintf(copy, sizeof copy, "%s", scenario);
  snprintf(path, len, "%s/paper-tables.yaml", dirname(copy));
}

/* handle one option; 0, 1 for --help, -1 on a usage error */
static int parse_option(int ch, const char *arg, void *ctx)
{
  fit_opts *o = ctx;
  switch (ch) {
  case 't': snprintf(o->tables, sizeof o->tables, "%s", arg); return 0;
  case 'o': o->out = arg; return 0;
  case 'n': o->name = arg; return 0;
  case 'S': return parse_count_opt("steps", arg, 2, &o->steps);
  case 'F': return parse_count_opt("final-steps", arg, 2, &o->final_steps);
  case 'i': return parse_count_opt("max-iter", arg, 1, &o->max_iter);
  case 'w': return parse_weight(arg, o);
  case 's': return cli_sets_add(&o->sets, CMD, arg);
  case 'a':
    if (strcmp(arg, "cg") != 0 && strcmp(arg, "o") != 0) {
      cli_error(CMD, "--inertia-about takes cg or o (got '%s')", arg);
      return -1;
    }
    o->about = strcmp(arg, "o") == 0 ? HX_FIT_ABOUT_O : HX_FIT_ABOUT_CG;
    return 0;
  case 'q': o->quiet = 1; return 0;
  case 'h': return 1;
  default: return -1;
  }
}

/* the command line as one text, arguments with shell metacharacters single-quoted */
static void command_text(int argc, char **argv, char *out, size_t len)
{
  size_t used = (size_t)snprintf(out, len, "hexsim");
  for (int i = 0; i < argc && used < len; i++) {
    int quote = argv[i][strcspn(argv[i], " []{}'\"*?$;&|<>()")] != '\0';
    used += (size_t)snprintf(out + used, len - used, quote ? " '%s'" : " %s", argv[i]);
  }
}

/* parse the command line; 0, 1 for --help, -1 on a usage error */
static int parse_args(int argc, char **argv, fit_opts *o)
{
  static const struct option longopts[] = {
    {"tables", required_argument, NULL, 't'},      {"out", required_argument, NULL, 'o'},
    {"name", required_argument, NULL, 'n'},        {"steps", required_argument, NULL, 'S'},
    {"final-steps", required_argument, NULL, 'F'}, {"max-iter", required_argument, NULL, 'i'},
    {"weight", required_argument, NULL, 'w'},      {"set", required_argument, NULL, 's'},
    {"inertia-about", required_argument, NULL, 'a'}, {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->out = "fitted-geometry.yaml";
  o->steps = 13;
  o->final_steps = 37;
  o->max_iter = 100;
  o->about = -1;
  for (int i = 0; i < HX_FIT_NFIG; i++)
    o->weight[i] = NAN;
  command_text(argc, argv, o->command, sizeof o->command);
  int rc = cli_getopt(CMD, argc, argv, longopts, parse_option, o, 1, &o->scenario);
  if (rc != 0)
    return rc;
  if (!o->tables[0])
    default_tables(o->scenario, o->tables, sizeof o->tables);
  return 0;
}

/* ------------------------------------------------------------ the tables file */

/* a table entry's max above its min */
static int check_entry(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const fit_entry *e = base;
  if (!(e->max > e->min))
    return hx_yfail_key(ld, map, parent, "max", "must be > min (got %g <= %g)", e->max, e->min);
  return 0;
}

static const hx_yfield entry_f[] = {
  HX_YREQ("max", HX_FT_NUM, fit_entry, max, HX_CK_NONE),
  HX_YREQ("min", HX_FT_NUM, fit_entry, min, HX_CK_NONE),
  HX_YOPT("weight", HX_FT_NUM, fit_entry, weight, HX_CK_NONNEG, 1),
};
static const hx_ytable entry_tab = HX_YTABLE(entry_f, NULL, check_entry);

/* the figures in hx_fit's order (hx_fit_figure_name) */
#define ENTRY(fig, i) HX_YREQ(fig, HX_FT_SUB, fit_spec, entry[i], HX_CK_NONE, .sub = &entry_tab)
static const hx_yfield tables_f[] = {
  ENTRY("X_B", 0), ENTRY("Y_B", 1), ENTRY("Z_B", 2), ENTRY("Jxx", 3), ENTRY("Jyy", 4),
  ENTRY("Jzz", 5), ENTRY("Jxy", 6), ENTRY("Jxz", 7), ENTRY("Jyz", 8),
};
static const hx_ytable tables_tab = HX_YTABLE(tables_f, NULL, NULL);

/* a parameter's range [lo, hi] */
static int read_param_range(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  fit_param *p = base;
  double v[2];
  (void)parent;
  if (hx_yval_numbers(ld, n, 2, 2, 1, v) < 0)
    return -1;
  if (!(v[0] < v[1]))
    return hx_yfail(ld, n, "expected [lo, hi] with lo < hi (got [%g, %g])", v[0], v[1]);
  p->lo = v[0];
  p->hi = v[1];
  return 0;
}

/* a parameter's keys {KEY: factor, ...}, each factor a nonzero number */
static int read_param_keys(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  fit_param *p = base;
  (void)parent;
  if (n->kind != HX_YMAP || n->n < 1 || n->n > FIT_MAX_KEYS)
    return hx_yfail(ld, n, "expected a mapping of 1 to %d {KEY: factor}", FIT_MAX_KEYS);
  for (int k = 0; k < n->n; k++) {
    size_t mark = hx_ykey_push(ld, n->key[k]);
    int rc = hx_yval_number(ld, n->item[k], 0, &p->factor[k]);
    if (rc == 0 && p->factor[k] == 0.0)
      rc = hx_yfail(ld, n->item[k], "the factor must not be 0");
    if (rc == 0 && strlen(n->key[k]) >= sizeof p->key[k])
      rc = hx_yfail(ld, n->item[k], "key too long (at most %zu characters)", sizeof p->key[k] - 1);
    hx_ykey_pop(ld, mark);
    if (rc != 0)
      return -1;
    snprintf(p->key[k], sizeof p->key[k], "%s", n->key[k]);
  }
  p->n_keys = n->n;
  return 0;
}

/* a parameter has a name */
static int check_param(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const fit_param *p = base;
  return p->name[0] ? 0 : hx_yfail_key(ld, map, parent, "name", "must not be empty");
}

static const hx_yfield param_f[] = {
  HX_YREQ("name", HX_FT_STR, fit_param, name, HX_CK_NONE, .cap = sizeof(((fit_param *)0)->name)),
  HX_YOPT("unit", HX_FT_STR, fit_param, unit, HX_CK_NONE, 0, .cap = sizeof(((fit_param *)0)->unit),
          .defs = "m"),
  {.key = "range", .type = HX_FT_CUSTOM, .off = 0, .req = 1, .custom = read_param_range},
  {.key = "keys", .type = HX_FT_CUSTOM, .off = 0, .req = 1, .custom = read_param_keys},
};
static const hx_ytable param_tab = HX_YTABLE(param_f, NULL, check_param);
static const hx_ylist params_list = {&param_tab, sizeof(fit_param), 1, HX_FIT_MAX_PAR,
                                     offsetof(fit_spec, par), offsetof(fit_spec, n_par), NULL};

/* the entries into hx_fit's columns */
static int check_spec(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  fit_spec *s = base;
  (void)ld, (void)map, (void)parent;
  for (int i = 0; i < HX_FIT_NFIG; i++) {
    s->t.max[i] = s->entry[i].max;
    s->t.min[i] = s->entry[i].min;
    s->t.weight[i] = s->entry[i].weight;
    s->t.scale[i] = s->entry[i].max - s->entry[i].min;
  }
  return 0;
}

static const char *const about_names[] = {"cg", "o", NULL};   /* indexed by hx_fit_about */
static const hx_yfield spec_f[] = {
  HX_YOPT("source", HX_FT_STR, fit_spec, source, HX_CK_NONE, 0, .cap = sizeof(((fit_spec *)0)->source)),
  HX_YOPT("inertia_about", HX_FT_ENUM, fit_spec, about, HX_CK_NONE, HX_FIT_ABOUT_CG, .names = about_names),
  {.key = "tables", .type = HX_FT_SUB, .off = 0, .req = 1, .sub = &tables_tab},
  HX_YREQ("parameters", HX_FT_LIST, fit_spec, par, HX_CK_NONE, .list = &params_list),
};
static const hx_ytable spec_tab = HX_YTABLE(spec_f, NULL, check_spec);

/* read the tables file; 0, or -1 with "FILE:LINE: KEY: message" */
static int load_spec(const char *file, fit_spec *s)
{
  char err[1024];
  hx_yld ld;
  hx_yld_init(&ld, err, sizeof err);
  memset(s, 0, sizeof *s);
  hx_ynode *root = hx_yload_file(&ld, file);
  int rc = root ? hx_yread_map(&ld, root, root, &spec_tab, s) : -1;
  hx_yld_free(&ld);
  if (rc != 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  if (!s->source[0])
    snprintf(s->source, sizeof s->source, "%.127s", file);
  return 0;
}

/* ------------------------------------------------------------ the scenario */

/* the scenario with the settings laid over it, flattened (so checked whole) and parsed again
 * into ld; NULL with a message */
static hx_ynode *flattened_tree(hx_yld *ld, const char *scenario, const char *const *sets, int n)
{
  char err[1024];
  char *text = hx_scenario_flatten(scenario, sets, n, err, sizeof err);
  if (!text) {
    fprintf(stderr, "%s\n", err);
    return NULL;
  }
  int src = hx_yld_add_src(ld, scenario), empty = 0;
  hx_ynode *root = src >= 0 ? hx_yparse(ld, text, strlen(text), src, 0, "(syntax)", &empty) : NULL;
  free(text);
  if (!root)
    cli_error(CMD, "cannot parse the flattened %s", scenario);
  return root;
}

/* a parameter's start: the scenario's value of its first key / factor; warns when its keys
 * disagree (the fit sets them all); 0, or -1 if a key is not a number of the scenario */
static int param_start(const fit_opts *o, const hx_ynode *root, fit_param *par)
{
  for (int k = 0; k < par->n_keys; k++) {
    double v;
    if (cli_yaml_number(hx_yat_path(root, par->key[k]), &v) != 0) {
      cli_error(CMD, "%s: parameter %s: '%s' is not a number in %s", o->tables, par->name,
                par->key[k], o->scenario);
      return -1;
    }
    if (k == 0)
      par->start = v / par->factor[0];
    else if (fabs(v / par->factor[k] - par->start) > 1e-9 * fmax(1.0, fabs(par->start)))
      fprintf(stderr, "hexsim fit-geometry: warning: parameter %s: %s is %g in %s, not %g x %g; "
              "the fit sets it from the parameter\n", par->name, par->key[k], v, o->scenario,
              par->factor[k], par->start);
  }
  return 0;
}

/* the scenario's own value of every parameter (its first key / factor), from the flattened
 * scenario; also checks that every key exists; 0, or -1 with a message */
static int read_starts(const fit_opts *o, fit_spec *s)
{
  hx_yld ld;
  hx_yld_init(&ld, NULL, 0);
  const hx_ynode *root = flattened_tree(&ld, o->scenario, o->sets.item, o->sets.n);
  int rc = root ? 0 : -1;
  for (int i = 0; i < s->n_par && rc == 0; i++)
    rc = param_start(o, root, &s->par[i]);
  hx_yld_free(&ld);
  return rc;
}

/* lay the --weight and --inertia-about options over the file's */
static void apply_options(const fit_opts *o, fit_spec *s)
{
  if (o->about >= 0)
    s->about = (hx_fit_about)o->about;
  for (int i = 0; i < HX_FIT_NFIG; i++)
    if (!isnan(o->weight[i]))
      s->t.weight[i] = o->weight[i];
}

/* the --set items of an evaluation at p: the user's, then every parameter's keys */
static void make_sets(fit_ctx *c, const double *p)
{
  c->n_sets = 0;
  for (int i = 0; i < c->o->sets.n; i++)
    c->sets[c->n_sets++] = c->o->sets.item[i];
  for (int j = 0; j < c->spec->n_par; j++) {
    const fit_param *par = &c->spec->par[j];
    for (int k = 0; k < par->n_keys; k++) {
      char *b = c->buf[c->n_sets];
      snprintf(b, FIT_SET_LEN, "%s=%.15g", par->key[k], par->factor[k] * p[j]);
      c->sets[c->n_sets++] = b;
    }
  }
}

/* the residual function: load the scenario at p, sweep, compare with the tables */
static int fit_residuals(void *ctx, const double *p, double *r)
{
  fit_ctx *c = ctx;
  make_sets(c, p);
  if (hx_scenario_load(c->o->scenario, c->sets, c->n_sets, c->sc, c->err, sizeof c->err) != 0)
    return -1;
  hx_fit_sweep(&c->sc->arm, c->steps, c->spec->about, &c->ex);
  hx_fit_table_residuals(&c->spec->t, &c->ex, r);
  return 0;
}

/* progress after each iteration */
static void fit_progress(void *ctx, int iter, double cost, double lambda)
{
  const fit_ctx *c = ctx;
  if (!c->o->quiet)
    fprintf(stderr, "hexsim fit-geometry: %d^%d grid: iteration %d, cost %.6g (damping %.0e)\n",
            c->steps, c->sc->arm.n_joints, iter, cost, lambda);
}

/* one stage of the fit on a grid of `steps`; 0, or -1 with a message */
static int run_stage(fit_ctx *c, int steps, double *p, hx_fit_lm_result *res)
{
  hx_fit_lm_cfg cfg;
  hx_fit_lm_defaults(&cfg, c->spec->n_par, HX_FIT_NRES);
  for (int j = 0; j < c->spec->n_par; j++) {
    cfg.lo[j] = c->spec->par[j].lo;
    cfg.hi[j] = c->spec->par[j].hi;
    cfg.fd_step[j] = 1e-6 * (cfg.hi[j] - cfg.lo[j]);
  }
  cfg.max_iter = (int)c->o->max_iter;
  cfg.tol = 1e-6;
  c->steps = steps;
  c->err[0] = '\0';
  if (hx_fit_lm_solve(&cfg, fit_residuals, fit_progress, c, p, res) != 0) {
    cli_error(CMD, "cannot evaluate the start: %s", c->err[0] ? c->err : "invalid fit settings");
    return -1;
  }
  return 0;
}

/* what the inertia is about, in words */
static const char *about_text(hx_fit_about about)
{
  return about == HX_FIT_ABOUT_O ? "O, the airframe's own CG" : "the composite CG";
}

/* round each parameter to 6 significant digits, as the overlay writes it */
static void round_params(int n, double *p)
{
  for (int j = 0; j < n; j++) {
    char b[32];
    snprintf(b, sizeof b, "%.6g", p[j]);
    p[j] = strtod(b, NULL);
  }
}

/* print the fitted parameters to out, each line led by lead */
static void print_params(FILE *out, const char *lead, const fit_spec *s, const double *p)
{
  fprintf(out, "%s%-10s %10s %10s %5s  %s\n", lead, "parameter", "start", "fitted", "unit",
          "scenario keys (key = factor x parameter)");
  for (int j = 0; j < s->n_par; j++) {
    const fit_param *par = &s->par[j];
    const char *bound = p[j] <= par->lo   ? " (at its lower bound)"
                        : p[j] >= par->hi ? " (at its upper bound)"
                                          : "";
    fprintf(out, "%s%-10s %10.4f %10.4f %5s ", lead, par->name, par->start, p[j], par->unit);
    for (int k = 0; k < par->n_keys; k++) {
      if (par->factor[k] == 1.0)
        fprintf(out, " %s", par->key[k]);
      else
        fprintf(out, " %s (x %g)", par->key[k], par->factor[k]);
    }
    fprintf(out, "%s\n", bound);
  }
}

/* the pose (deg) of an extreme as "(a,b,c)" */
static void pose_text(const double *q, int nj, char *buf, size_t len)
{
  size_t used = (size_t)snprintf(buf, len, "(");
  for (int j = 0; j < nj && used < len; j++)
    used += (size_t)snprintf(buf + used, len - used, "%s%.0f", j ? "," : "", hx_rad2deg(q[j]));
  if (used < len)
    snprintf(buf + used, len - used, ")");
}

/* print every table entry: ours, the table's, the difference, relative to the column's span */
static void print_residuals(FILE *out, const char *lead, const fit_spec *s, const hx_fit_extremes *ex, int nj)
{
  fprintf(out, "%s%-9s %10s %10s %10s %9s %6s  %s\n", lead, "entry", "ours", "table", "diff",
          "diff/span", "weight", "our pose (deg)");
  for (int i = 0; i < HX_FIT_NFIG; i++)
    for (int m = 0; m < 2; m++) {
      double ours = m ? ex->min[i] : ex->max[i], table = m ? s->t.min[i] : s->t.max[i];
      char entry[16], pose[64];
      snprintf(entry, sizeof entry, "%s %s", hx_fit_figure_name(i), m ? "min" : "max");
      pose_text(m ? ex->q_min[i] : ex->q_max[i], nj, pose, sizeof pose);
      fprintf(out, "%s%-9s %10.4f %10.4f %+10.4f %+8.1f%% %6.3g  %s\n", lead, entry, ours, table,
              ours - table, 100.0 * (ours - table) / s->t.scale[i], s->t.weight[i], pose);
    }
}

/* 1 if joint 1 turns fully about an axis parallel to z_B */
static int full_turn_about_z(const hx_arm_cfg *arm)
{
  return arm->n_joints > 0 && fabs(fabs(arm->joint[0].axis[2]) - 1.0) < 1e-9 &&
         arm->joint[0].q_max - arm->joint[0].q_min >= 2.0 * HX_PI - 1e-9;
}

/* 1 if joint 1 turns fully about z but the tables' X_B and Y_B widths differ by over 5 % */
static int symmetry_broken(const fit_spec *s, const hx_scenario *sc)
{
  double wx = s->t.scale[0], wy = s->t.scale[1];
  return full_turn_about_z(&sc->arm) && fabs(wx - wy) > 0.05 * fmax(wx, wy);
}

/* what a full turn of joint 1 about z implies for tables whose X_B and Y_B widths differ */
static void print_symmetry_note(FILE *out, const char *lead, const fit_spec *s, const hx_scenario *sc,
                                const hx_fit_extremes *ex)
{
  double wx = s->t.scale[0], wy = s->t.scale[1];
  if (!symmetry_broken(s, sc))
    return;
  fprintf(out,
          "%sNote: joint %s turns fully about an axis parallel to z_B, so the composite CG circles\n"
          "%sthat axis and our X_B and Y_B ranges have the same width (here %.4f m and %.4f m).\n"
          "%sThe table's X_B is %.4f m wide but its Y_B %.4f m: no dimensions match both. Y_B has\n"
          "%sweight %g, X_B weight %g. A Y_B range that stops near zero suggests a sweep of %s over\n"
          "%sabout half a turn: --weight Y_B=1 --set 'arm.joints[0].limits=[-180,0]' tries that.\n",
          lead, sc->arm.joint[0].name, lead, ex->max[0] - ex->min[0], ex->max[1] - ex->min[1], lead,
          wx, wy, lead, s->t.weight[1], s->t.weight[0], sc->arm.joint[0].name, lead);
}

/* the summary of the fit: cost and RMS of the weighted residuals */
static void fit_figures(const fit_spec *s, const hx_fit_extremes *ex, double *cost, double *rms, int *n_used)
{
  double r[HX_FIT_NRES];
  hx_fit_table_residuals(&s->t, ex, r);
  *cost = 0.0;
  *n_used = 0;
  for (int i = 0; i < HX_FIT_NRES; i++) {
    *cost += r[i] * r[i];
    *n_used += s->t.weight[i / 2] > 0.0;
  }
  *rms = *n_used ? sqrt(*cost / *n_used) : 0.0;
}

/* the relative path from directory from_dir to file to (both must exist); 0 or -1 */
static int relative_path(const char *from_dir, const char *to, char *res, size_t len)
{
  char a[PATH_MAX], b[PATH_MAX];
  if (!realpath(from_dir, a) || !realpath(to, b))
    return -1;
  size_t i = 0, common;
  while (a[i] && a[i] == b[i])
    i++;
  if (a[i] == '\0' && b[i] == '/') {
    common = i;                   /* from_dir holds the file */
  } else {
    while (i > 0 && a[i - 1] != '/')
      i--;
    common = i - 1;               /* the last '/' both share */
  }
  res[0] = '\0';
  if (a[common] == '/' && a[common + 1] != '\0') {
    strncat(res, "../", len - strlen(res) - 1);
    for (const char *p = a + common + 1; *p; p++)
      if (*p == '/')
        strncat(res, "../", len - strlen(res) - 1);
  }
  strncat(res, b + common + 1, len - strlen(res) - 1);
  return 0;
}

/* the overlay units of the settings: deduplicated, none inside another; returns their count */
static int overlay_units(const fit_ctx *c, char units[][128], const char **ptrs, int max)
{
  int n = 0;
  for (int i = 0; i < c->n_sets && n < max; i++) {
    char key[128];
    snprintf(key, sizeof key, "%.*s", (int)strcspn(c->sets[i], "="), c->sets[i]);
    cli_yaml_overlay_unit(key, units[n], sizeof units[n]);
    int skip = strcmp(units[n], "name") == 0 || strcmp(units[n], "description") == 0;
    for (int j = 0; j < n && !skip; j++)
      skip = strcmp(units[j], units[n]) == 0;
    n += !skip;
  }
  int m = 0;
  for (int i = 0; i < n; i++) {
    int inside = 0;
    size_t li;
    for (int j = 0; j < n && !inside; j++)
      inside = j != i && (li = strlen(units[j])) < strlen(units[i]) &&
               strncmp(units[j], units[i], li) == 0 && units[i][li] == '.';
    if (!inside)
      ptrs[m++] = units[i];
  }
  return m;
}

/* the overlay's name: --name, or its file name without .yaml */
static void overlay_name(const fit_opts *o, char *name, size_t len)
{
  char copy[PATH_MAX];
  snprintf(copy, sizeof copy, "%s", o->out);
  const char *base = o->name ? o->name : basename(copy);
  size_t n = strlen(base);
  if (!o->name && n > 5 && strcmp(base + n - 5, ".yaml") == 0)
    n -= 5;
  snprintf(name, len, "%.*s", (int)(n < 63 ? n : 63), base);
}

/* the overlay's comment header: what it is, how it was made, its residuals */
static void overlay_header(FILE *f, const fit_ctx *c, const char *name, const double *p, double rms)
{
  const fit_opts *o = c->o;
  fprintf(f, "# %s: %s with the unknown dimensions of its vehicle fitted to\n# %s.\n", name,
          c->sc->name, c->spec->source);
  char steps[32] = "";
  if (o->final_steps != 37)
    snprintf(steps, sizeof steps, " --steps %ld", o->final_steps);
  fprintf(f, "# It reproduces those tables (the extremes of the composite CG and of the inertia\n"
             "# about %s over the arm's workspace) as closely as this model allows; check with\n"
             "#   hexsim massprops %s --sweep%s%s\n", about_text(c->spec->about), o->out, steps,
          c->spec->about == HX_FIT_ABOUT_O ? "\n# (which prints the inertia about the composite CG; "
          "--q POSE --json gives inertia_o)" : "");
  fprintf(f, "# Written by\n#   %s\n"
             "# (least squares, each residual weighted and divided by the table's span of that\n"
             "# figure; RMS %.2f %% of the spans) over the tables file's parameter vector:\n#\n",
          o->command, 100.0 * rms);
  print_params(f, "#   ", c->spec, p);
  fprintf(f, "#\n# Every table entry on the %ld^%d grid of hexsim massprops --sweep (m, kg m^2):\n#\n",
          o->final_steps, c->sc->arm.n_joints);
  print_residuals(f, "#   ", c->spec, &c->ex, c->sc->arm.n_joints);
  if (symmetry_broken(c->spec, c->sc))
    fprintf(f, "#\n");
  print_symmetry_note(f, "# ", c->spec, c->sc, &c->ex);
  fprintf(f, "#\n# What the tables imply, and other readings of them: the comments of %s.\n",
          o->tables);
  fprintf(f, "#\n# Sequences replace their base's whole, so the lists holding a fitted key are given\n"
             "# whole below (every other value in them is the base's).\n");
}

/* write the overlay: base, name, description and the settings' subtrees of the flattened scenario */
static int write_overlay(fit_ctx *c, const double *p, double rms)
{
  const fit_opts *o = c->o;
  char dir[PATH_MAX], rel[PATH_MAX], name[64];
  snprintf(dir, sizeof dir, "%s", o->out);
  if (relative_path(dirname(dir), o->scenario, rel, sizeof rel) != 0) {
    cli_error(CMD, "cannot resolve the folder of %s: %s", o->out, strerror(errno));
    return -1;
  }
  make_sets(c, p);
  hx_yld ld;
  hx_yld_init(&ld, NULL, 0);
  const hx_ynode *root = flattened_tree(&ld, o->scenario, c->sets, c->n_sets);
  if (!root) {
    hx_yld_free(&ld);
    return -1;
  }
  char units[FIT_MAX_SETS][128];
  const char *ptrs[FIT_MAX_SETS];
  int n = overlay_units(c, units, ptrs, FIT_MAX_SETS);
  FILE *f = fopen(o->out, "w");
  if (!f) {
    cli_error(CMD, "cannot write %s: %s", o->out, strerror(errno));
    hx_yld_free(&ld);
    return -1;
  }
  overlay_name(o, name, sizeof name);
  overlay_header(f, c, name, p, rms);
  fprintf(f, "base: %s\n\nname: %s\ndescription: \"%.60s with its dimensions fitted to %.100s\"\n\n", rel,
          name, c->sc->name, c->spec->source);
  int rc = cli_yaml_emit_subset(f, root, ptrs, n);
  rc |= fclose(f) != 0 ? -1 : 0;
  hx_yld_free(&ld);
  if (rc != 0)
    cli_error(CMD, "error writing %s", o->out);
  return rc;
}

/* run both stages from the scenario's values; p gets the (rounded) result; 0 or -1 */
static int fit(fit_ctx *c, double *p, int *iters, int *evals)
{
  hx_fit_lm_result res;
  int n = c->spec->n_par;
  for (int j = 0; j < n; j++)
    p[j] = c->spec->par[j].start;
  *iters = *evals = 0;
  if (c->o->steps != c->o->final_steps) {
    if (run_stage(c, (int)c->o->steps, p, &res) != 0)
      return -1;
    *iters += res.iterations;
    *evals += res.evaluations;
  }
  if (run_stage(c, (int)c->o->final_steps, p, &res) != 0)
    return -1;
  *iters += res.iterations;
  *evals += res.evaluations;
  round_params(n, p);
  double r[HX_FIT_NRES];
  return fit_residuals(c, p, r);
}

/* print the fit's outcome */
static void print_report(const fit_ctx *c, const double *p, int iters, int evals, double secs)
{
  const fit_opts *o = c->o;
  double cost, rms;
  int used;
  fit_figures(c->spec, &c->ex, &cost, &rms, &used);
  printf("Fit of %s (%s) to %s (%s)\n", c->sc->name, o->scenario, c->spec->source, o->tables);
  printf("  %d parameters, %d weighted table entries of %d; grids %ld^%d then %ld^%d poses\n",
         c->spec->n_par, used, HX_FIT_NRES, o->steps, c->sc->arm.n_joints, o->final_steps,
         c->sc->arm.n_joints);
  printf("  cost %.6g, RMS %.2f %% of the table's spans, after %d iterations, %d sweeps, %.1f s\n\n",
         cost, 100.0 * rms, iters, evals, secs);
  print_params(stdout, "  ", c->spec, p);
  printf("\nEvery table entry on the %ld^%d grid (CG m; inertia kg m^2, about %s; diff = ours - "
         "table)\n", o->final_steps, c->sc->arm.n_joints, about_text(c->spec->about));
  print_residuals(stdout, "  ", c->spec, &c->ex, c->sc->arm.n_joints);
  if (symmetry_broken(c->spec, c->sc))
    printf("\n");
  print_symmetry_note(stdout, "", c->spec, c->sc, &c->ex);
}

/* monotonic seconds */
static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* `hexsim fit-geometry`: see usage() */
int cli_fit_main(int argc, char **argv)
{
  fit_opts o;
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  fit_spec *spec = calloc(1, sizeof *spec);
  fit_ctx *c = calloc(1, sizeof *c);
  hx_scenario *sc = calloc(1, sizeof *sc);
  double p[HX_FIT_MAX_PAR], t0 = now_s();
  int iters = 0, evals = 0;
  rc = 1;
  if (spec && c && sc && load_spec(o.tables, spec) == 0 && read_starts(&o, spec) == 0) {
    apply_options(&o, spec);
    c->o = &o;
    c->spec = spec;
    c->sc = sc;
    if (fit(c, p, &iters, &evals) == 0) {
      double cost, rms;
      int used;
      fit_figures(spec, &c->ex, &cost, &rms, &used);
      print_report(c, p, iters, evals, now_s() - t0);
      rc = write_overlay(c, p, rms) == 0 ? 0 : 1;
      if (rc == 0)
        printf("\nWrote %s: hexsim massprops %s --sweep shows the table above.\n", o.out, o.out);
    } else if (c->err[0]) {
      fprintf(stderr, "%s\n", c->err);
    }
  }
  free(sc);
  free(c);
  free(spec);
  return rc;
}
