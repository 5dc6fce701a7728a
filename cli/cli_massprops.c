/* cli_massprops: `hexsim massprops`, the vehicle's mass properties at one arm
 * pose, or their extremes over the arm's workspace (the paper's Tables 2 and 3).
 */
#include "cli.h"
#include "hx_arm.h"
#include "hx_fit.h"
#include "hx_math.h"
#include "hx_quad.h"
#include "hx_scenario.h"

#include <ctype.h>
#include <math.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#define CMD "massprops"

/* the six inertia elements in the paper's Table 4 order, as indices into a row-major 3x3 */
static const char *t4_name[6] = {"Jxx", "Jyy", "Jzz", "Jyz", "Jxy", "Jxz"};
static const int t4_index[6] = {0, 4, 8, 5, 1, 2};

typedef struct {
  const char *scenario;     /* path of the scenario file */
  cli_sets sets;            /* --set overrides */
  double q_deg[HX_MAX_JOINTS]; /* deg, --q pose */
  int n_q;                  /* values given with --q (-1: none) */
  int json;                 /* --json */
  int sweep;                /* --sweep */
  long steps;               /* --steps: grid points per joint */
  const char *csv;          /* --csv FILE, or NULL */
  long numeric;             /* --numeric [N]: Gauss-Legendre points per cell and axis (0: off) */
} massprops_opts;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim massprops SCENARIO [--q A1,A2,...] [--json] [--numeric [N]] [--set KEY=VALUE]...\n"
          "       hexsim massprops SCENARIO --sweep [--steps N] [--csv FILE] [--set KEY=VALUE]...\n"
          "\n"
          "Mass properties of the vehicle (airframe plus arm) of a scenario.\n"
          "\n"
          "  --q A1,A2,...   joint angles in degrees, one per joint (default: the\n"
          "                  initial pose of the scenario's joint trajectories)\n"
          "  --json          print {\"mass\", \"cg\", \"inertia_cg\", \"inertia_o\"} as JSON\n"
          "  --numeric [N]   also integrate the same solids numerically (point masses on\n"
          "                  N Gauss-Legendre points per cell and axis, default %d, 1..%d)\n"
          "                  and print that inertia about the CG beside the analytic one\n"
          "                  with the %% error per element (the paper's Table 4 layout);\n"
          "                  (an element zero by symmetry: %% of 1e-9 x the largest diagonal\n"
          "                  element); with --json adds \"inertia_cg_numeric\" and\n"
          "                  \"numeric_error_pct\"\n"
          "  --sweep         visit a grid over every joint's range and print the\n"
          "                  minimum and maximum of the CG (the paper's Table 2) and\n"
          "                  of the six inertia elements (Table 3)\n"
          "  --steps N       grid points per joint for --sweep (default 37)\n"
          "  --csv FILE      with --sweep, write every pose and its figures to FILE\n"
          "  --set KEY=VALUE override a scenario key (repeatable)\n"
          "\n"
          "Units: mass kg; CG m in the body frame B (FRD, origin O at the airframe's\n"
          "own CG); inertia kg m^2 in B, as the tensor (off-diagonal J_xy = -sum m x y).\n",
          HX_QUAD_DEFAULT_N, HX_QUAD_MAX_N);
}

/* true if s is a non-empty run of digits */
static int all_digits(const char *s)
{
  if (!*s)
    return 0;
  for (; *s; s++)
    if (!isdigit((unsigned char)*s))
      return 0;
  return 1;
}

/* --numeric [N]: N from --numeric=N or the next word if it is a number; returns 0 or -1 */
static int parse_numeric(int argc, char **argv, massprops_opts *o)
{
  const char *arg = optarg;
  if (!arg && optind < argc && all_digits(argv[optind]))
    arg = argv[optind++];
  o->numeric = HX_QUAD_DEFAULT_N;
  if (arg && (cli_parse_count(arg, &o->numeric) < 0 || o->numeric < 1 || o->numeric > HX_QUAD_MAX_N)) {
    cli_error(CMD, "--numeric takes an integer from 1 to %d (got '%s')", HX_QUAD_MAX_N, arg);
    return -1;
  }
  return 0;
}

/* parse the command line; returns 0, 1 for --help, or -1 on a usage error */
static int parse_args(int argc, char **argv, massprops_opts *o)
{
  static const struct option longopts[] = {
    {"q", required_argument, NULL, 'q'},     {"json", no_argument, NULL, 'j'},
    {"sweep", no_argument, NULL, 'w'},       {"steps", required_argument, NULL, 'n'},
    {"csv", required_argument, NULL, 'c'},   {"set", required_argument, NULL, 's'},
    {"numeric", optional_argument, NULL, 'u'},
    {"help", no_argument, NULL, 'h'},        {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->n_q = -1;
  o->steps = 37;
  optind = 1;
  int ch;
  while ((ch = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
    switch (ch) {
    case 'q':
      o->n_q = cli_parse_list(optarg, o->q_deg, HX_MAX_JOINTS);
      if (o->n_q < 0) {
        cli_error(CMD, "--q takes comma-separated angles in degrees (got '%s')", optarg);
        return -1;
      }
      break;
    case 'j': o->json = 1; break;
    case 'w': o->sweep = 1; break;
    case 'n':
      if (cli_parse_count(optarg, &o->steps) < 0 || o->steps < 2 || o->steps > 100000) {
        cli_error(CMD, "--steps takes an integer from 2 to 100000 (got '%s')", optarg);
        return -1;
      }
      break;
    case 'c': o->csv = optarg; break;
    case 'u':
      if (parse_numeric(argc, argv, o) < 0)
        return -1;
      break;
    case 's':
      if (cli_sets_add(&o->sets, CMD, optarg) < 0)
        return -1;
      break;
    case 'h': return 1;
    default: return -1;
    }
  }
  if (optind != argc - 1) {
    cli_error(CMD, "expected one SCENARIO file");
    return -1;
  }
  o->scenario = argv[optind];
  if (o->csv && !o->sweep) {
    cli_error(CMD, "--csv goes with --sweep");
    return -1;
  }
  if (o->sweep && (o->json || o->n_q >= 0 || o->numeric)) {
    cli_error(CMD, "--sweep takes no --q, --json or --numeric");
    return -1;
  }
  return 0;
}

/* the pose to report: --q (checked against the joint limits) or the trajectories at t = 0 */
static int pose_from_opts(const hx_scenario *sc, const massprops_opts *o, double *q)
{
  const hx_arm_cfg *arm = &sc->arm;
  if (o->n_q < 0) {
    for (int j = 0; j < arm->n_joints; j++)
      hx_traj_eval(&sc->joint[j], 0.0, &q[j], NULL, NULL);
    return 0;
  }
  if (o->n_q != arm->n_joints) {
    cli_error(CMD, "--q has %d angles; %s has %d joints", o->n_q, o->scenario, arm->n_joints);
    return -1;
  }
  for (int j = 0; j < arm->n_joints; j++) {
    q[j] = hx_deg2rad(o->q_deg[j]);
    const hx_joint_cfg *jc = &arm->joint[j];
    if (q[j] < jc->q_min - 1e-12 || q[j] > jc->q_max + 1e-12) {
      cli_error(CMD, "joint %s: %g deg is outside its limits [%g, %g] deg", jc->name, o->q_deg[j],
                hx_rad2deg(jc->q_min), hx_rad2deg(jc->q_max));
      return -1;
    }
  }
  return 0;
}

/* print a 3x3 matrix as JSON rows */
static void json_matrix(const double m[9])
{
  printf("[");
  for (int i = 0; i < 3; i++)
    printf("%s[%.12g, %.12g, %.12g]", i ? ", " : "", m[3 * i], m[3 * i + 1], m[3 * i + 2]);
  printf("]");
}

/* print a 3x3 matrix as an indented table */
static void table_matrix(const char *title, const double m[9])
{
  printf("%s\n", title);
  for (int i = 0; i < 3; i++)
    printf("    %14.6f %14.6f %14.6f\n", m[3 * i], m[3 * i + 1], m[3 * i + 2]);
}

/* % error of element k of the analytic a against the numeric n: 100 |a - n| / |n|, where |n| is
 * floored at 1e-9 of the largest diagonal element (an element that is zero by symmetry) */
static double pct_error(const double a[9], const double n[9], int k)
{
  double floor = 1e-9 * fmax(fabs(n[0]), fmax(fabs(n[4]), fabs(n[8])));
  return 100.0 * fabs(a[k] - n[k]) / fmax(fabs(n[k]), floor);
}

/* the JSON members of the numerical integration: its inertia about the CG and the % errors */
static void json_numeric(const hx_massprops *mp, const hx_quad_props *qp, long n)
{
  printf(", \"numeric_n\": %ld, \"numeric_points\": %ld, \"inertia_cg_numeric\": ", n, qp->points);
  json_matrix(qp->J_c);
  printf(", \"numeric_error_pct\": {");
  for (int i = 0; i < 6; i++)
    printf("%s\"%s\": %.6g", i ? ", " : "", t4_name[i],
           pct_error(mp->J_c, qp->J_c, t4_index[i]));
  printf("}");
}

/* the numerical integration as a table: analytic, numeric and % error per element */
static void table_numeric(const hx_massprops *mp, const hx_quad_props *qp, long n)
{
  printf("  analytic vs numerical integration of the same solids (%ld Gauss-Legendre points per\n"
         "  cell and axis, %ld point masses; airframe tensor as given), about the CG:\n", n, qp->points);
  printf("    %-4s %16s %16s %12s\n", "", "analytic kg m^2", "numeric kg m^2", "error %");
  for (int i = 0; i < 6; i++) {
    int k = t4_index[i];
    printf("    %-4s %16.9f %16.9f %12.3e\n", t4_name[i], mp->J_c[k], qp->J_c[k],
           pct_error(mp->J_c, qp->J_c, k));
  }
}

/* print the mass properties of one pose, as a table or as JSON; qp (NULL: none) is the numeric one */
static void print_pose(const hx_scenario *sc, const double *q, const hx_massprops *mp, int json,
                       const hx_quad_props *qp, long n)
{
  if (json) {
    printf("{\"mass\": %.12g, \"cg\": [%.12g, %.12g, %.12g], \"inertia_cg\": ", mp->mass, mp->c[0],
           mp->c[1], mp->c[2]);
    json_matrix(mp->J_c);
    printf(", \"inertia_o\": ");
    json_matrix(mp->J_o);
    if (qp)
      json_numeric(mp, qp, n);
    printf("}\n");
    return;
  }
  printf("Mass properties of %s (%s)\n", sc->name, sc->path);
  printf("  pose (deg):");
  for (int j = 0; j < sc->arm.n_joints; j++)
    printf(" %s = %.3f", sc->arm.joint[j].name, hx_rad2deg(q[j]));
  printf("%s\n", sc->arm.n_joints ? "" : " (no arm)");
  printf("  mass:            %.6f kg\n", mp->mass);
  printf("  CG in B (m):     x = %.6f   y = %.6f   z = %.6f\n", mp->c[0], mp->c[1], mp->c[2]);
  table_matrix("  inertia about the CG (kg m^2):", mp->J_c);
  table_matrix("  inertia about O (kg m^2):", mp->J_o);
  if (qp)
    table_numeric(mp, qp, n);
}

/* print one row of extremes with the poses where they occur */
static void print_extreme_row(const char *label, const double *v, double (*poses)[HX_MAX_JOINTS],
                              int from, int to, int n_joints)
{
  printf("  %-4s", label);
  for (int i = from; i < to; i++)
    printf(" %10.4f", v[i]);
  printf("    at (deg)");
  for (int i = from; i < to; i++) {
    printf(" (");
    for (int j = 0; j < n_joints; j++)
      printf("%s%.0f", j ? "," : "", hx_rad2deg(poses[i][j]));
    printf(")");
  }
  printf("\n");
}

/* print the sweep's min/max tables in the paper's Table 2 and Table 3 layout */
static void print_extremes(const hx_scenario *sc, const hx_fit_extremes *ex, long steps)
{
  int nj = sc->arm.n_joints;
  printf("Mass properties of %s (%s) over the arm's workspace\n", sc->name, sc->path);
  printf("  %ld poses: %ld grid points per joint over", ex->poses, steps);
  for (int j = 0; j < nj; j++)
    printf(" %s [%.0f, %.0f]", sc->arm.joint[j].name, hx_rad2deg(sc->arm.joint[j].q_min),
           hx_rad2deg(sc->arm.joint[j].q_max));
  printf(" deg\n\n");
  printf("Centre of gravity in B, m (the paper's Table 2)\n        ");
  for (int i = 0; i < 3; i++)
    printf(" %10s", hx_fit_figure_name(i));
  printf("\n");
  print_extreme_row("Max", ex->max, (double (*)[HX_MAX_JOINTS])ex->q_max, 0, 3, nj);
  print_extreme_row("Min", ex->min, (double (*)[HX_MAX_JOINTS])ex->q_min, 0, 3, nj);
  printf("\nInertia about the composite CG, kg m^2 (the paper's Table 3)\n        ");
  for (int i = 3; i < HX_FIT_NFIG; i++)
    printf(" %10s", hx_fit_figure_name(i));
  printf("\n");
  print_extreme_row("Max", ex->max, (double (*)[HX_MAX_JOINTS])ex->q_max, 3, HX_FIT_NFIG, nj);
  print_extreme_row("Min", ex->min, (double (*)[HX_MAX_JOINTS])ex->q_min, 3, HX_FIT_NFIG, nj);
}

/* write the CSV header naming each column and its unit */
static void csv_header(FILE *csv, const hx_arm_cfg *arm)
{
  for (int j = 0; j < arm->n_joints; j++)
    fprintf(csv, "%s_deg,", arm->joint[j].name);
  fprintf(csv, "mass_kg,cg_x_m,cg_y_m,cg_z_m,Jxx_kgm2,Jyy_kgm2,Jzz_kgm2,Jxy_kgm2,Jxz_kgm2,Jyz_kgm2\n");
}

/* the CSV file of a sweep and its joint count */
typedef struct {
  FILE *f;
  int n_joints;
} csv_out;

/* write one pose as a CSV row (a sweep's per-pose callback; ctx is a csv_out) */
static void csv_row(void *ctx, const double *q, const hx_massprops *mp, const double f[HX_FIT_NFIG])
{
  const csv_out *csv = ctx;
  for (int j = 0; j < csv->n_joints; j++)
    fprintf(csv->f, "%.6f,", hx_rad2deg(q[j]));
  fprintf(csv->f, "%.9g", mp->mass);
  for (int i = 0; i < HX_FIT_NFIG; i++)
    fprintf(csv->f, ",%.9g", f[i]);
  fprintf(csv->f, "\n");
}

/* visit the grid (hx_fit's sweep), print the extremes and write the CSV; returns 0, or -1 if
 * FILE cannot be written */
static int sweep(const hx_scenario *sc, const massprops_opts *o)
{
  const hx_arm_cfg *arm = &sc->arm;
  FILE *csv = NULL;
  if (o->csv) {
    csv = fopen(o->csv, "w");
    if (!csv) {
      cli_error(CMD, "cannot write %s", o->csv);
      return -1;
    }
    csv_header(csv, arm);
  }
  hx_fit_extremes ex;
  csv_out out = {csv, arm->n_joints};
  hx_fit_sweep_poses(arm, (int)o->steps, HX_FIT_ABOUT_CG, csv ? csv_row : NULL, &out, &ex);
  if (csv && fclose(csv) != 0) {
    cli_error(CMD, "error writing %s", o->csv);
    return -1;
  }
  print_extremes(sc, &ex, o->steps);
  if (o->csv)
    printf("\n%ld poses written to %s\n", ex.poses, o->csv);
  return 0;
}

/* `hexsim massprops`: see usage() */
int cli_massprops_main(int argc, char **argv)
{
  massprops_opts o;
  int rc = parse_args(argc, argv, &o);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  static hx_scenario sc;
  if (cli_load_scenario(o.scenario, &o.sets, &sc) != 0)
    return 1;
  if (o.sweep)
    return sweep(&sc, &o) == 0 ? 0 : 1;
  double q[HX_MAX_JOINTS] = {0}, zero[HX_MAX_JOINTS] = {0};
  if (pose_from_opts(&sc, &o, q) != 0)
    return CLI_EXIT_USAGE;
  hx_massprops mp;
  hx_arm_massprops(&sc.arm, q, zero, zero, &mp);
  hx_quad_props qp;
  if (o.numeric)
    hx_quad_massprops(&sc.arm, q, (int)o.numeric, &qp);
  print_pose(&sc, q, &mp, o.json, o.numeric ? &qp : NULL, o.numeric);
  return 0;
}
