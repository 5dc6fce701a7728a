/* hx_scenario: scenario files to a validated hx_scenario, through the YAML layer (common/yaml).
 *
 * The pipeline:
 *   1. text -> tree (hx_yparse): every node remembers its source (file or --set) and line;
 *   2. bases and settings (hx_yoverlay): `base:` files under the file, KEY=VALUE over it;
 *   3. tree -> struct (hx_yschema): the scenario's tables below fill the scenario, reject
 *      unknown keys, apply the documented numeric defaults, and their check hooks apply the
 *      cross-field rules;
 *   4. flatten (hx_yemit): the merged tree as text, scalars keeping their text and their
 *      plain/quoted style, so that loading it gives a bit-identical scenario.
 * Every message is "FILE:LINE: KEY: message" (docs/scenario.md).
 */
#include "hx_scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_cascade_keys.h"
#include "hx_math.h"
#include "hx_yemit.h"
#include "hx_yoverlay.h"
#include "hx_yparse.h"
#include "hx_yschema.h"

#define HX_ASYM_TOL 1e-9     /* relative asymmetry an inertia matrix may have (rounding in the file) */
#define HX_TRIANGLE_TOL 1e-6 /* relative slack of the triangle rule: rounding in the file and in the
                              * closed-form eigenvalues (about 1e-8 near repeated ones) */
#define HX_LIMIT_TOL 1e-9    /* rad, slack when a joint trajectory touches a joint limit exactly */
#define HX_STEPS_TOL 1e-9    /* relative slack of duration / dt against an integer */

/* the enums are stored through int pointers by the table reader */
_Static_assert(sizeof(hx_shape_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_coupling) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_hold) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_integ_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_traj_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(hx_ol_kind) == sizeof(int), "enum size");

/* ------------------------------------------------------------ trajectories */

/* [[t, value], ...] into a trajectory's points */
static int read_points(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_traj *tr = base;
  (void)parent;
  if (n->kind != HX_YSEQ || n->n < 1 || n->n > HX_TRAJ_MAX_POINTS) {
    return hx_yfail(ld, n, "expected a list of 1 to %d points [t, value]", HX_TRAJ_MAX_POINTS);
  }
  for (int i = 0; i < n->n; i++) {
    double p[2];
    size_t mark = hx_ykey_push_index(ld, i);
    int rc = hx_yval_numbers(ld, n->item[i], 2, 2, 1, p);
    if (rc == 0 && i > 0 && !(p[0] > tr->t[i - 1])) {
      rc = hx_yfail(ld, n->item[i], "times must increase (%g s after %g s)", p[0], tr->t[i - 1]);
    }
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    tr->t[i] = p[0];
    tr->v[i] = p[1] * ld->vscale;
  }
  tr->n = n->n;
  return 0;
}

static const char *const traj_names[] = {"const", "sine", "steps", "waypoints", "random", NULL};

/* random: hi > lo */
static int check_traj(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_traj *tr = base;
  if (tr->kind == HX_TRAJ_RANDOM && !(tr->hi > tr->lo)) {
    size_t mark = hx_ykey_push(ld, "hi");
    hx_yfail(ld, hx_yat_key(map, parent, "hi"), "must be > lo");
    hx_ykey_pop(ld, mark);
    return -1;
  }
  return 0;
}

#define TKIND HX_YREQ("kind", HX_FT_ENUM, hx_traj, kind, HX_CK_NONE, .names = traj_names)
/* t[], v[] and n together: the field's base is the hx_traj */
#define POINTS {.key = "points", .type = HX_FT_CUSTOM, .off = 0, .req = 1, .custom = read_points}
#define TT0 HX_YOPT("t0", HX_FT_NUM, hx_traj, t0, HX_CK_NONNEG, 0)
static const hx_yfield traj_const_f[] = {
  TKIND, HX_YREQ("value", HX_FT_VAL, hx_traj, offset, HX_CK_NONE), TT0,
};
static const hx_yfield traj_sine_f[] = {
  TKIND, HX_YREQ("offset", HX_FT_VAL, hx_traj, offset, HX_CK_NONE),
  HX_YREQ("amplitude", HX_FT_VAL, hx_traj, amplitude, HX_CK_NONE), HX_YREQ("freq", HX_FT_NUM, hx_traj, freq, HX_CK_NONNEG),
  HX_YOPT("phase", HX_FT_ANG, hx_traj, phase, HX_CK_NONE, 0), TT0,
};
static const hx_yfield traj_steps_f[] = {
  TKIND, POINTS,
  HX_YOPT("rise", HX_FT_NUM, hx_traj, rise, HX_CK_NONNEG, 0), TT0,
};
static const hx_yfield traj_waypoints_f[] = {
  TKIND, POINTS, TT0,
};
static const hx_yfield traj_random_f[] = {
  TKIND, HX_YREQ("lo", HX_FT_VAL, hx_traj, lo, HX_CK_NONE), HX_YREQ("hi", HX_FT_VAL, hx_traj, hi, HX_CK_NONE),
  HX_YREQ("freq", HX_FT_NUM, hx_traj, freq, HX_CK_POS), HX_YREQ("seed", HX_FT_UINT, hx_traj, seed, HX_CK_NONE), TT0,
};
/* indexed by hx_traj_kind */
static const hx_ytable traj_tabs[] = {
  HX_YTABLE(traj_const_f, "a const trajectory", check_traj),
  HX_YTABLE(traj_sine_f, "a sine trajectory", check_traj),
  HX_YTABLE(traj_steps_f, "a steps trajectory", check_traj),
  HX_YTABLE(traj_waypoints_f, "a waypoints trajectory", check_traj),
  HX_YTABLE(traj_random_f, "a random trajectory", check_traj),
};

/* a trajectory: a bare number (constant) or a mapping with `kind`; values times vscale */
static int read_traj(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, hx_traj *tr, double vscale)
{
  memset(tr, 0, sizeof(*tr));
  if (!n) {
    return hx_yfail(ld, parent, "missing key");
  }
  double saved = ld->vscale;
  ld->vscale = vscale;
  int rc;
  if (n->kind == HX_YSCALAR) {
    // shorthand: `altitude: 10` is {kind: const, value: 10}
    rc = hx_yval_number(ld, n, 0, &tr->offset);
    tr->offset *= vscale;
    tr->kind = HX_TRAJ_CONST;
  } else if (n->kind != HX_YMAP) {
    rc = hx_yfail(ld, n, "expected a trajectory (a number, or a mapping with kind), got %s", hx_ynode_what(n));
  } else {
    hx_ynode *kn = hx_ymap_get(n, "kind");
    int kind = 0;
    size_t mark = hx_ykey_push(ld, "kind");
    rc = !kn ? hx_yfail(ld, n, "missing key") : hx_yval_enum(ld, kn, traj_names, &kind);
    hx_ykey_pop(ld, mark);
    rc = rc < 0 ? -1 : hx_yread_map(ld, n, parent, &traj_tabs[kind], tr);
  }
  ld->vscale = saved;
  if (rc == 0) {
    hx_traj_prepare(tr);
  }
  return rc;
}

/* ------------------------------------------------------- airframe and arm */

static const char *const shape_names[] = {"point", "box", "cylinder", "sphere", "inertia", NULL};

/* an inertia matrix is symmetric and positive definite, and a rigid body can have it: its
 * principal moments obey the triangle inequality (J1 + J2 >= J3, since J1 + J2 - J3 =
 * 2 sum m z^2 in the principal axes), with room for the file's rounding; MuJoCo refuses
 * such a body too */
static int check_inertia(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, const double J[9])
{
  double asym = hx_m3_asymmetry(J);
  if (asym > HX_ASYM_TOL) {
    return hx_yfail_key(ld, map, parent, "inertia", "must be symmetric (asymmetry %g)", asym);
  }
  if (!hx_m3_is_spd(J)) {
    return hx_yfail_key(ld, map, parent, "inertia", "must be positive definite");
  }
  double ev[3];
  hx_m3_sym_eigenvalues(J, ev);
  if (ev[0] + ev[1] < ev[2] * (1.0 - HX_TRIANGLE_TOL)) {
    return hx_yfail_key(ld, map, parent, "inertia",
                        "principal moments %g, %g, %g kg m^2 break the triangle inequality "
                        "(%g + %g < %g): no rigid body has them", ev[0], ev[1], ev[2], ev[0],
                        ev[1], ev[2]);
  }
  return 0;
}

/* shape, size and inertia of a solid agree: size for box/cylinder/sphere, inertia for `inertia` */
static int check_solid(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  static const int nsize[] = {0, 3, 2, 1, 0};
  static const char *const need[] = {"", "[x, y, z]", "[radius, length]", "[radius]", ""};
  hx_body_cfg *b = base;
  const hx_ynode *sz = hx_ymap_get(map, "size");
  if (nsize[b->shape] == 0 && sz) {
    return hx_yfail_key(ld, map, parent, "size", "not used by shape %s", shape_names[b->shape]);
  }
  if (nsize[b->shape] && !sz) {
    return hx_yfail_key(ld, map, parent, "size", "missing key (shape %s needs size: %s)",
                        shape_names[b->shape], need[b->shape]);
  }
  if (nsize[b->shape] && sz->n != nsize[b->shape]) {
    return hx_yfail_key(ld, map, parent, "size", "shape %s needs size: %s (got %d numbers)",
                        shape_names[b->shape], need[b->shape], sz->n);
  }
  for (int i = 0; i < nsize[b->shape]; i++) {
    if (!(b->size[i] > 0)) {
      return hx_yfail_key(ld, map, parent, "size", "every dimension must be > 0 (got %g)", b->size[i]);
    }
  }
  int has_j = hx_ymap_get(map, "inertia") != NULL;
  if (b->shape == HX_SHAPE_INERTIA && !has_j) {
    return hx_yfail_key(ld, map, parent, "inertia", "missing key (shape inertia needs it)");
  }
  if (b->shape != HX_SHAPE_INERTIA && has_j) {
    return hx_yfail_key(ld, map, parent, "inertia", "only used with shape inertia (shape is %s)",
                        shape_names[b->shape]);
  }
  return b->shape == HX_SHAPE_INERTIA ? check_inertia(ld, map, parent, b->inertia) : 0;
}

#define SOLID_FIELDS(mass_check) \
  HX_YREQ("mass", HX_FT_NUM, hx_body_cfg, mass, mass_check), \
  HX_YREQ("shape", HX_FT_ENUM, hx_body_cfg, shape, HX_CK_NONE, .names = shape_names), \
  HX_YOPT("size", HX_FT_SIZE, hx_body_cfg, size, HX_CK_NONE, 0), \
  HX_YOPT("inertia", HX_FT_MAT3, hx_body_cfg, inertia, HX_CK_NONE, 0)

static const hx_yfield airframe_f[] = {SOLID_FIELDS(HX_CK_POS)};
static const hx_ytable airframe_tab = HX_YTABLE(airframe_f, NULL, check_solid);

/* the airframe: mass and a solid (or an explicit inertia) about O */
static int read_airframe(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_arm_cfg *arm = base;
  hx_body_cfg b;
  memset(&b, 0, sizeof(b));
  if (!n) {
    return hx_yfail(ld, parent, "missing key");
  }
  if (hx_yread_map(ld, n, parent, &airframe_tab, &b) < 0) {
    return -1;
  }
  if (b.shape == HX_SHAPE_POINT) {
    return hx_yfail_key(ld, n, parent, "shape", "the airframe needs an inertia: a box, cylinder, sphere or inertia");
  }
  arm->airframe_mass = b.mass;
  if (b.shape == HX_SHAPE_INERTIA) {
    hx_m3_copy(arm->airframe_inertia, b.inertia);
  } else {
    hx_shape_inertia(arm->airframe_inertia, b.shape, b.size, b.mass);
  }
  return 0;
}

/* a joint's axis is not zero (it is normalised) */
static int check_joint(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_joint_cfg *j = base;
  double len = hx_v3_norm(j->axis);
  if (!(len > 0)) {
    return hx_yfail_key(ld, map, parent, "axis", "must not be zero");
  }
  hx_v3_scale(j->axis, j->axis, 1 / len);
  if (!j->name[0]) {
    return hx_yfail_key(ld, map, parent, "name", "must not be empty");
  }
  return 0;
}

static const hx_yfield joint_f[] = {
  HX_YREQ("name", HX_FT_STR, hx_joint_cfg, name, HX_CK_NONE, .cap = HX_NAME_MAX),
  HX_YREQ("origin", HX_FT_VEC3, hx_joint_cfg, origin, HX_CK_NONE),
  HX_YREQ("axis", HX_FT_VEC3, hx_joint_cfg, axis, HX_CK_NONE),
  HX_YREQ("limits", HX_FT_RANGE, hx_joint_cfg, q_min, HX_CK_NONE),
};
_Static_assert(offsetof(hx_joint_cfg, q_max) == offsetof(hx_joint_cfg, q_min) + sizeof(double),
               "HX_FT_RANGE stores two adjacent doubles");
static const hx_ytable joint_tab = HX_YTABLE(joint_f, NULL, check_joint);

static const hx_yfield body_f[] = {
  HX_YREQ("name", HX_FT_STR, hx_body_cfg, name, HX_CK_NONE, .cap = HX_NAME_MAX),
  HX_YREQ("frame", HX_FT_INT, hx_body_cfg, frame, HX_CK_NONNEG),
  HX_YREQ("pos", HX_FT_VEC3, hx_body_cfg, pos, HX_CK_NONE),
  HX_YOPT("rot", HX_FT_EULER, hx_body_cfg, rot, HX_CK_NONE, 0),
  SOLID_FIELDS(HX_CK_NONNEG),  /* an arm body may weigh nothing: a payload of 0 kg */
};
static const hx_ytable body_tab = HX_YTABLE(body_f, NULL, check_solid);

static const hx_ylist joints_list = {&joint_tab, sizeof(hx_joint_cfg), 0, HX_MAX_JOINTS,
                                    offsetof(hx_arm_cfg, joint), offsetof(hx_arm_cfg, n_joints), NULL};
static const hx_ylist bodies_list = {&body_tab, sizeof(hx_body_cfg), 0, HX_MAX_BODIES,
                                    offsetof(hx_arm_cfg, body), offsetof(hx_arm_cfg, n_bodies), NULL};

/* distinct joint names; every body rides on an existing frame; then derive the shape inertias */
static int check_arm(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_arm_cfg *arm = base;
  const hx_ynode *joints = hx_ymap_get(map, "joints"), *bodies = hx_ymap_get(map, "bodies");
  for (int i = 0; i < arm->n_joints; i++) {
    for (int k = 0; k < i; k++) {
      if (strcmp(arm->joint[i].name, arm->joint[k].name) == 0) {
        size_t mark = hx_ykey_push(ld, "joints");
        hx_ykey_push_index(ld, i);
        hx_yfail_key(ld, joints->item[i], joints, "name", "duplicate joint name '%s'", arm->joint[i].name);
        hx_ykey_pop(ld, mark);
        return -1;
      }
    }
  }
  for (int i = 0; i < arm->n_bodies; i++) {
    if (arm->body[i].frame > arm->n_joints) {
      size_t mark = hx_ykey_push(ld, "bodies");
      hx_ykey_push_index(ld, i);
      hx_yfail_key(ld, bodies->item[i], bodies, "frame", "must be 0 (the airframe) to %d (after the last joint), got %d",
                   arm->n_joints, arm->body[i].frame);
      hx_ykey_pop(ld, mark);
      return -1;
    }
  }
  (void)parent;
  hx_arm_derive(arm);
  return 0;
}

static const hx_yfield arm_f[] = {
  HX_YREQ("joints", HX_FT_LIST, hx_arm_cfg, joint, HX_CK_NONE, .list = &joints_list),
  HX_YREQ("bodies", HX_FT_LIST, hx_arm_cfg, body, HX_CK_NONE, .list = &bodies_list),
};
static const hx_ytable arm_tab = HX_YTABLE(arm_f, NULL, check_arm);

/* ------------------------------------------------------------------ plant */

static const char *const coupling_names[] = {"full", "quasi-static", "none", NULL};
static const char *const hold_names[] = {"exact", "zoh", "foh", NULL};

/* one rotor of the geometry list, before it is stored in the parallel arrays */
typedef struct {
  double angle;  /* rad */
  int spin;      /* +1 / -1 */
} hx_rotor_entry;
_Static_assert(sizeof(hx_rotor_entry) <= HX_YLIST_SCRATCH, "a rotor fits the list reader's scratch");

/* spin is +1 or -1 */
static int check_rotor_pos(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const hx_rotor_entry *r = base;
  if (r->spin != 1 && r->spin != -1) {
    return hx_yfail_key(ld, map, parent, "spin", "must be +1 or -1 (got %d)", r->spin);
  }
  return 0;
}

/* store one rotor of the list in hx_rotor_cfg's arrays */
static void store_rotor(void *base, int i, const void *elem)
{
  hx_rotor_cfg *rc = base;
  const hx_rotor_entry *r = elem;
  rc->angle[i] = r->angle;
  rc->spin[i] = r->spin;
}

static const hx_yfield rotor_pos_f[] = {
  HX_YREQ("angle", HX_FT_ANG, hx_rotor_entry, angle, HX_CK_NONE),
  HX_YREQ("spin", HX_FT_INT, hx_rotor_entry, spin, HX_CK_NONE),
};
static const hx_ytable rotor_pos_tab = HX_YTABLE(rotor_pos_f, NULL, check_rotor_pos);
static const hx_ylist rotors_list = {&rotor_pos_tab, sizeof(hx_rotor_entry), 3, HX_MAX_ROTORS, 0,
                                    offsetof(hx_rotor_cfg, n), store_rotor};

/* rotor limits: omega_min < omega_max; the hub table is prepared */
static int check_rotors(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_rotor_cfg *r = base;
  if (!(r->omega_max > r->omega_min)) {
    return hx_yfail_key(ld, map, parent, "omega_max", "must be > omega_min (got %g <= %g)", r->omega_max,
                        r->omega_min);
  }
  hx_rotor_prepare(r);
  return 0;
}

static const hx_yfield rotors_f[] = {
  HX_YREQ("geometry", HX_FT_LIST, hx_rotor_cfg, angle, HX_CK_NONE, .list = &rotors_list),
  HX_YREQ("arm_length", HX_FT_NUM, hx_rotor_cfg, arm_length, HX_CK_POS),
  HX_YREQ("z", HX_FT_NUM, hx_rotor_cfg, z, HX_CK_NONE),
  HX_YREQ("rho", HX_FT_NUM, hx_rotor_cfg, rho, HX_CK_POS),
  HX_YREQ("c_t", HX_FT_NUM, hx_rotor_cfg, c_t, HX_CK_POS),
  HX_YREQ("c_q", HX_FT_NUM, hx_rotor_cfg, c_q, HX_CK_POS),
  HX_YREQ("disc_area", HX_FT_NUM, hx_rotor_cfg, disc_area, HX_CK_POS),
  HX_YREQ("radius", HX_FT_NUM, hx_rotor_cfg, radius, HX_CK_POS),
  HX_YREQ("omega_min", HX_FT_NUM, hx_rotor_cfg, omega_min, HX_CK_NONNEG),
  HX_YREQ("omega_max", HX_FT_NUM, hx_rotor_cfg, omega_max, HX_CK_POS),
  HX_YREQ("tau_m", HX_FT_NUM, hx_rotor_cfg, tau_m, HX_CK_NONNEG),
};
static const hx_ytable rotors_tab = HX_YTABLE(rotors_f, NULL, check_rotors);

/* wind: a steady [n, e, d] vector, or a mapping of steady wind, turbulence and gusts (hx_wind.h) */
static const char *const turb_names[] = {"off", "light", "moderate", "severe", NULL};

/* the sinusoids' band is not empty */
static int check_turb(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const hx_turb_cfg *tc = base;
  if (!(tc->f_max > tc->f_min)) {
    return hx_yfail_key(ld, map, parent, "f_max", "must be > f_min (got %g <= %g)", tc->f_max, tc->f_min);
  }
  return 0;
}

static const hx_yfield turb_f[] = {
  HX_YOPT("level", HX_FT_ENUM, hx_turb_cfg, level, HX_CK_NONE, HX_TURB_OFF, .names = turb_names),
  HX_YOPT("altitude", HX_FT_NUM, hx_turb_cfg, altitude, HX_CK_NONNEG, NAN),
  HX_YOPT("airspeed", HX_FT_NUM, hx_turb_cfg, airspeed, HX_CK_NONNEG, 0),
  HX_YOPT("w20", HX_FT_NUM, hx_turb_cfg, w20, HX_CK_NONNEG, 0),
  HX_YOPT("f_min", HX_FT_NUM, hx_turb_cfg, f_min, HX_CK_POS, 0.001),
  HX_YOPT("f_max", HX_FT_NUM, hx_turb_cfg, f_max, HX_CK_POS, 20),
};
static const hx_ytable turb_tab = HX_YTABLE(turb_f, NULL, check_turb);

static const hx_yfield gust_f[] = {
  HX_YREQ("start", HX_FT_NUM, hx_gust, start, HX_CK_NONNEG),
  HX_YREQ("length", HX_FT_NUM, hx_gust, length, HX_CK_POS),
  HX_YOPT("hold", HX_FT_NUM, hx_gust, hold, HX_CK_NONNEG, 0),
  HX_YREQ("amplitude", HX_FT_VEC3, hx_gust, amp, HX_CK_NONE),
};
static const hx_ytable gust_tab = HX_YTABLE(gust_f, NULL, NULL);
static const hx_ylist gusts_list = {&gust_tab, sizeof(hx_gust), 0, HX_WIND_MAX_GUSTS,
                                    offsetof(hx_wind_cfg, gust), offsetof(hx_wind_cfg, n_gusts), NULL};

static const hx_yfield wind_f[] = {
  HX_YOPT("steady", HX_FT_VEC3, hx_wind_cfg, steady, HX_CK_NONE, 0),
  HX_YOPT("turbulence", HX_FT_SUB, hx_wind_cfg, turb, HX_CK_NONE, 0, .sub = &turb_tab),
  HX_YOPT("gusts", HX_FT_LIST, hx_wind_cfg, gust, HX_CK_NONE, 0, .list = &gusts_list),
};
static const hx_ytable wind_tab = HX_YTABLE(wind_f, NULL, NULL);

static int read_wind(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_wind_cfg *w = base;
  memset(w, 0, sizeof(*w));
  if (n && n->kind == HX_YSEQ) {
    w->turb.altitude = NAN;
    return hx_yval_numbers(ld, n, 3, 3, 1, w->steady);
  }
  return hx_yread_map(ld, n, parent, &wind_tab, w);
}

/* the turbulence's lines from the run's seed, its altitude by default the initial one */
static int prepare_wind(hx_yld *ld, const hx_ynode *root, hx_scenario *sc)
{
  char msg[512];
  hx_turb_cfg *tc = &sc->plant.wind.turb;
  if (isnan(tc->altitude)) {
    tc->altitude = -sc->init_pos[2];
  }
  if (hx_wind_prepare(&sc->plant.wind, sc->seed, msg, sizeof(msg)) == 0) {
    return 0;
  }
  const hx_ynode *plant = hx_ymap_get(root, "plant"), *wind = hx_ymap_get(plant, "wind");
  size_t mark = hx_ykey_push(ld, "plant");
  hx_ykey_push(ld, "wind");
  int rc = hx_yfail_key(ld, wind, plant, "turbulence", "%s", msg);
  hx_ykey_pop(ld, mark);
  return rc;
}

static const hx_yfield plant_f[] = {
  HX_YREQ("rotors", HX_FT_SUB, hx_plant_cfg, rotor, HX_CK_NONE, .sub = &rotors_tab),
  HX_YREQ("gravity", HX_FT_NUM, hx_plant_cfg, gravity, HX_CK_NONNEG),
  HX_YREQ("k_t", HX_FT_NUM, hx_plant_cfg, k_t, HX_CK_NONNEG),
  HX_YREQ("k_r", HX_FT_NUM, hx_plant_cfg, k_r, HX_CK_NONNEG),
  HX_YREQ("wind", HX_FT_CUSTOM, hx_plant_cfg, wind, HX_CK_NONE, .custom = read_wind),
  HX_YOPT("coupling", HX_FT_ENUM, hx_plant_cfg, coupling, HX_CK_NONE, HX_COUPLING_FULL, .names = coupling_names),
  HX_YOPT("arm_hold", HX_FT_ENUM, hx_plant_cfg, arm_hold, HX_CK_NONE, HX_HOLD_EXACT, .names = hold_names),
};
static const hx_ytable plant_tab = HX_YTABLE(plant_f, NULL, NULL);

static const char *const integ_names[] = {"cvode", "rk2", "rk4", NULL};
static const hx_yfield integ_f[] = {
  HX_YREQ("kind", HX_FT_ENUM, hx_integ_cfg, kind, HX_CK_NONE, .names = integ_names),
  HX_YOPT("rtol", HX_FT_NUM, hx_integ_cfg, rtol, HX_CK_POS, 1e-8),
  HX_YOPT("atol", HX_FT_NUM, hx_integ_cfg, atol, HX_CK_POS, 1e-10),
  HX_YOPT("max_steps", HX_FT_INT, hx_integ_cfg, max_steps, HX_CK_GE1, 10000),
  HX_YOPT("substeps", HX_FT_INT, hx_integ_cfg, substeps, HX_CK_GE1, 1),
};
static const hx_ytable integ_tab = HX_YTABLE(integ_f, NULL, NULL);

/* --------------------------------------------------- run, motion, control */

/* duration is a whole number of steps of dt */
static int check_run(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_scenario *sc = base;
  double r = sc->duration / sc->dt;
  if (!(r < 1e15)) {
    return hx_yfail_key(ld, map, parent, "duration", "too many steps of dt (%g)", r);
  }
  double steps = round(r);
  if (fabs(r - steps) > HX_STEPS_TOL * (steps > 1 ? steps : 1)) {
    return hx_yfail_key(ld, map, parent, "duration", "must be a multiple of dt = %g s (got %g s = %.6g steps)",
                        sc->dt, sc->duration, r);
  }
  sc->steps = (long)steps;
  return 0;
}

static const hx_yfield run_f[] = {
  HX_YREQ("dt", HX_FT_NUM, hx_scenario, dt, HX_CK_POS),
  HX_YREQ("duration", HX_FT_NUM, hx_scenario, duration, HX_CK_POS),
  HX_YREQ("log_every", HX_FT_INT, hx_scenario, log_every, HX_CK_GE1),
  HX_YOPT("seed", HX_FT_UINT, hx_scenario, seed, HX_CK_NONE, 1),
  HX_YOPT("arm_speed", HX_FT_NUM, hx_scenario, arm_speed, HX_CK_POS, 1),
};
static const hx_ytable run_tab = HX_YTABLE(run_f, NULL, check_run);

/* a joint trajectory stays within its joint's limits over the run */
static int check_motion_limits(hx_yld *ld, const hx_ynode *n, const hx_scenario *sc, int j)
{
  const hx_joint_cfg *jc = &sc->arm.joint[j];
  double lo, hi;
  hx_traj_bounds(&sc->joint[j], 0, sc->duration, &lo, &hi);
  if (lo < jc->q_min - HX_LIMIT_TOL || hi > jc->q_max + HX_LIMIT_TOL) {
    return hx_yfail(ld, n, "range [%.6g, %.6g] deg over [0, %g] s leaves the limits [%.6g, %.6g] deg of joint '%s'",
                    hx_rad2deg(lo), hx_rad2deg(hi), sc->duration, hx_rad2deg(jc->q_min),
                   hx_rad2deg(jc->q_max), jc->name);
  }
  return 0;
}

/* motion: one trajectory per joint, keyed by joint name, degrees */
static int read_motion(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_scenario *sc = base;
  if (!n) {
    return sc->arm.n_joints ? hx_yfail(ld, parent, "missing key") : 0;
  }
  if (n->kind != HX_YMAP) {
    return hx_yfail(ld, n, "expected a mapping of joint name to trajectory, got %s", hx_ynode_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    int found = 0;
    for (int j = 0; j < sc->arm.n_joints && !found; j++) {
      found = strcmp(n->key[i], sc->arm.joint[j].name) == 0;
    }
    if (!found) {
      size_t mark = hx_ykey_push(ld, n->key[i]);
      hx_yerr_at(ld, n->item[i]->src, n->key_line[i], ld->key, "no joint of that name in arm.joints");
      hx_ykey_pop(ld, mark);
      return -1;
    }
  }
  for (int j = 0; j < sc->arm.n_joints; j++) {
    hx_ynode *t = hx_ymap_get(n, sc->arm.joint[j].name);
    size_t mark = hx_ykey_push(ld, sc->arm.joint[j].name);
    int rc = read_traj(ld, t, n, &sc->joint[j], hx_deg2rad(1));
    if (rc == 0)
      hx_traj_time_scale(&sc->joint[j], sc->arm_speed);
    rc = rc < 0 ? -1 : check_motion_limits(ld, t, sc, j);
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return 0;
}

/* ------------------------------------------------------------ cascade */

/* a cascade key's value as numbers: a bool (for a bool key), a number, a list of numbers or a
 * list of rows of numbers; returns the count, or -1 with a message */
static int cascade_numbers(hx_yld *ld, const hx_ynode *n, const hx_cascade_key *k, double *v)
{
  int b = 0, count = 0;
  if (n->kind == HX_YSCALAR && k->kind == HX_CKEY_BOOL) {
    return hx_yval_bool(ld, n, &b) < 0 ? -1 : (v[0] = b, 1);
  }
  if (n->kind == HX_YSCALAR) {
    return hx_yval_number(ld, n, 0, v) < 0 ? -1 : 1;
  }
  if (n->kind != HX_YSEQ || n->n == 0) {
    return hx_yfail(ld, n, "expected a number or a list of numbers, got %s", hx_ynode_what(n));
  }
  for (int i = 0; i < n->n; i++) {
    const hx_ynode *row = n->item[i];
    int cells = row->kind == HX_YSEQ ? row->n : 1;
    size_t mark = hx_ykey_push_index(ld, i);
    int rc = count + cells > HX_CASC_MAX_VALUES ? hx_yfail(ld, row, "more than %d numbers", HX_CASC_MAX_VALUES) : 0;
    for (int j = 0; rc == 0 && j < cells; j++) {
      rc = hx_yval_number(ld, row->kind == HX_YSEQ ? row->item[j] : row, 0, &v[count++]);
    }
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
  }
  return count;
}

/* the keys of a `cascade:` mapping as settings, each checked, in file order; *count gets how many */
static int read_cascade_settings(hx_yld *ld, const hx_ynode *n, hx_cascade_setting *set, int *count)
{
  *count = 0;
  if (n->kind != HX_YMAP) {
    return hx_yfail(ld, n, "expected a mapping, got %s", hx_ynode_what(n));
  }
  if (n->n > HX_CASC_MAX_SETTINGS) {
    return hx_yfail(ld, n, "more than %d keys", HX_CASC_MAX_SETTINGS);
  }
  for (int i = 0; i < n->n; i++) {
    const hx_cascade_key *k = hx_cascade_key_find(n->key[i]);
    hx_cascade_setting *one = &set[i];
    size_t mark = hx_ykey_push(ld, n->key[i]);
    int rc = 0;
    char msg[HX_YMSG_MAX / 2];
    if (!k) {
      hx_cascade_key_list(msg, sizeof(msg));
      rc = hx_yerr_at(ld, n->item[i]->src, n->key_line[i], ld->key, "unknown key (valid keys: %s)", msg);
    } else if ((one->nv = cascade_numbers(ld, n->item[i], k, one->v)) < 0) {
      rc = -1;
    } else if (hx_cascade_key_check(k, one->v, one->nv, msg, sizeof(msg)) != 0) {
      rc = hx_yfail(ld, n->item[i], "%s", msg);
    }
    hx_ykey_pop(ld, mark);
    if (rc < 0) {
      return -1;
    }
    snprintf(one->key, sizeof(one->key), "%s", k->name);
    one->line = n->key_line[i];
    *count = i + 1;
  }
  return 0;
}

/* cascade: the cascade controller's settings (docs/controllers.md), each key checked here and
 * kept as given; hx_cascade_apply_scenario lays them over the gains derived from the vehicle */
static int read_cascade(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_scenario *sc = base;
  (void)parent;
  sc->n_cascade = 0;
  return n ? read_cascade_settings(ld, n, sc->cascade, &sc->n_cascade) : 0;
}

/* output limits in order */
static int check_pid(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  const hx_pid_cfg *p = base;
  if (!(p->u_max > p->u_min)) {
    return hx_yfail_key(ld, map, parent, "u_max", "must be > u_min (got %g <= %g)", p->u_max, p->u_min);
  }
  return 0;
}

static const hx_yfield pid_f[] = {
  HX_YREQ("kc", HX_FT_NUM, hx_pid_cfg, kc, HX_CK_NONE),
  HX_YREQ("ti", HX_FT_NUM, hx_pid_cfg, ti, HX_CK_NONNEG),
  HX_YREQ("td", HX_FT_NUM, hx_pid_cfg, td, HX_CK_NONNEG),
  HX_YOPT("n_filter", HX_FT_NUM, hx_pid_cfg, n_filter, HX_CK_NONNEG, 0),
  HX_YOPT("u_min", HX_FT_NUM, hx_pid_cfg, u_min, HX_CK_INF, -INFINITY),
  HX_YOPT("u_max", HX_FT_NUM, hx_pid_cfg, u_max, HX_CK_INF, INFINITY),
};
static const hx_ytable pid_tab = HX_YTABLE(pid_f, NULL, check_pid);

#define LOOP(k, i) HX_YREQ(k, HX_FT_SUB, hx_scenario, pid.loop[i], HX_CK_NONE, .sub = &pid_tab)
static const hx_yfield ctl_f[] = {
  HX_YOPT("name", HX_FT_STR, hx_scenario, controller, HX_CK_NONE, 0, .cap = HX_NAME_MAX, .defs = "pid"),
  HX_YREQ("period", HX_FT_INT, hx_scenario, ctrl_period, HX_CK_GE1),
  HX_YREQ("attitude_in_degrees", HX_FT_BOOL, hx_scenario, pid.attitude_in_degrees, HX_CK_NONE),
  LOOP("altitude", HX_LOOP_ALT), LOOP("roll", HX_LOOP_ROLL), LOOP("pitch", HX_LOOP_PITCH),
  LOOP("yaw", HX_LOOP_YAW),
};
static const hx_ytable ctl_tab = HX_YTABLE(ctl_f, NULL, NULL);

/* a trajectory in metres */
static int read_traj_m(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  return read_traj(ld, n, parent, base, 1);
}

/* a trajectory in degrees */
static int read_traj_deg(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  return read_traj(ld, n, parent, base, hx_deg2rad(1));
}

/* an optional trajectory in metres; absent: kind const with a NaN value, which check_root
 * replaces by the initial position (read after the references) */
static int read_opt_traj(hx_yld *ld, hx_ynode *n, const hx_ynode *parent, void *base)
{
  hx_traj *tr = base;
  if (n) {
    return read_traj(ld, n, parent, tr, 1);
  }
  memset(tr, 0, sizeof(*tr));
  tr->kind = HX_TRAJ_CONST;
  tr->offset = NAN;
  return 0;
}

static const hx_yfield ref_f[] = {
  HX_YREQ("altitude", HX_FT_CUSTOM, hx_scenario, ref[HX_LOOP_ALT], HX_CK_NONE, .custom = read_traj_m),
  HX_YREQ("roll", HX_FT_CUSTOM, hx_scenario, ref[HX_LOOP_ROLL], HX_CK_NONE, .custom = read_traj_deg),
  HX_YREQ("pitch", HX_FT_CUSTOM, hx_scenario, ref[HX_LOOP_PITCH], HX_CK_NONE, .custom = read_traj_deg),
  HX_YREQ("yaw", HX_FT_CUSTOM, hx_scenario, ref[HX_LOOP_YAW], HX_CK_NONE, .custom = read_traj_deg),
  {.key = "north", .type = HX_FT_CUSTOM, .off = offsetof(hx_scenario, ref_ne[0]), .custom = read_opt_traj},
  {.key = "east", .type = HX_FT_CUSTOM, .off = offsetof(hx_scenario, ref_ne[1]), .custom = read_opt_traj},
};
static const hx_ytable ref_tab = HX_YTABLE(ref_f, NULL, NULL);

static const hx_yfield band_f[] = {
  HX_YOPT("altitude", HX_FT_NUM, hx_scenario, metric_band[HX_LOOP_ALT], HX_CK_POS, 0.01),
  HX_YOPT("roll", HX_FT_ANG, hx_scenario, metric_band[HX_LOOP_ROLL], HX_CK_POS, 0.05),
  HX_YOPT("pitch", HX_FT_ANG, hx_scenario, metric_band[HX_LOOP_PITCH], HX_CK_POS, 0.05),
  HX_YOPT("yaw", HX_FT_ANG, hx_scenario, metric_band[HX_LOOP_YAW], HX_CK_POS, 0.05),
};
static const hx_ytable band_tab = HX_YTABLE(band_f, NULL, NULL);

static const hx_yfield init_f[] = {
  HX_YREQ("position", HX_FT_VEC3, hx_scenario, init_pos, HX_CK_NONE),
  HX_YREQ("euler", HX_FT_ANG3, hx_scenario, init_euler, HX_CK_NONE),
  HX_YOPT("trim", HX_FT_BOOL, hx_scenario, init_trim, HX_CK_NONE, 1),
};
static const hx_ytable init_tab = HX_YTABLE(init_f, NULL, NULL);

/* openloop: the open-loop controller's channels and its table of deviations (a path, resolved
 * against the file that names it by resolve_paths) */
static const char *const ol_kind_names[] = {"rotor", "virtual", "wrench", NULL};
static const hx_yfield openloop_f[] = {
  HX_YOPT("kind", HX_FT_ENUM, hx_scenario, openloop_kind, HX_CK_NONE, HX_OL_ROTOR, .names = ol_kind_names),
  HX_YOPT("table", HX_FT_STR, hx_scenario, openloop_table, HX_CK_NONE, 0, .cap = HX_PATH_MAX),
};
static const hx_ytable openloop_tab = HX_YTABLE(openloop_f, NULL, NULL);

/* ----------------------------------------------------------- envelope */

/* an envelope names at least one limit; absent: none */
static int check_envelope(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_envelope *env = base;
  (void)parent;
  env->set = map != NULL;
  if (map && map->n == 0) {
    return hx_yfail(ld, map, "give at least one of max_tilt_deg, max_position_error_m, max_saturation_s");
  }
  return 0;
}

static const hx_yfield envelope_f[] = {
  HX_YOPT("max_tilt_deg", HX_FT_ANG, hx_envelope, max_tilt, HX_CK_POS, INFINITY),
  HX_YOPT("max_position_error_m", HX_FT_NUM, hx_envelope, max_pos_err, HX_CK_POS, INFINITY),
  HX_YOPT("max_saturation_s", HX_FT_NUM, hx_envelope, max_sat, HX_CK_NONNEG, INFINITY),
};
static const hx_ytable envelope_tab = HX_YTABLE(envelope_f, NULL, check_envelope);

/* a mapping that only groups keys: its fields' offsets are from the scenario itself */
#define GROUP(k, t) {.key = (k), .type = HX_FT_SUB, .off = 0, .req = 1, .sub = (t)}
static const hx_yfield root_f[] = {
  HX_YREQ("name", HX_FT_STR, hx_scenario, name, HX_CK_NONE, .cap = HX_NAME_MAX * 2),
  HX_YOPT("description", HX_FT_STR, hx_scenario, description, HX_CK_NONE, 0, .cap = HX_TEXT_MAX),
  HX_YREQ("airframe", HX_FT_CUSTOM, hx_scenario, arm, HX_CK_NONE, .custom = read_airframe),
  HX_YREQ("arm", HX_FT_SUB, hx_scenario, arm, HX_CK_NONE, .sub = &arm_tab),
  HX_YREQ("plant", HX_FT_SUB, hx_scenario, plant, HX_CK_NONE, .sub = &plant_tab),
  HX_YREQ("integrator", HX_FT_SUB, hx_scenario, integ, HX_CK_NONE, .sub = &integ_tab),
  GROUP("run", &run_tab),
  {.key = "motion", .type = HX_FT_CUSTOM, .off = 0, .custom = read_motion},
  GROUP("controller", &ctl_tab),
  GROUP("references", &ref_tab),
  {.key = "settling_band", .type = HX_FT_SUB, .off = 0, .sub = &band_tab},
  GROUP("initial", &init_tab),
  {.key = "cascade", .type = HX_FT_CUSTOM, .off = 0, .custom = read_cascade},
  {.key = "openloop", .type = HX_FT_SUB, .off = 0, .sub = &openloop_tab},
  {.key = "envelope", .type = HX_FT_SUB, .off = offsetof(hx_scenario, envelope), .sub = &envelope_tab},
};

/* absent north / east references hold the initial position; the wind is prepared */
static int check_root(hx_yld *ld, const hx_ynode *map, const hx_ynode *parent, void *base)
{
  hx_scenario *sc = base;
  (void)parent;
  for (int i = 0; i < 2; i++) {
    if (sc->ref_ne[i].kind == HX_TRAJ_CONST && isnan(sc->ref_ne[i].offset)) {
      sc->ref_ne[i].offset = sc->init_pos[i];
      hx_traj_prepare(&sc->ref_ne[i]);
    }
  }
  return prepare_wind(ld, map, sc);
}
static const hx_ytable root_tab = HX_YTABLE(root_f, NULL, check_root);

/* ----------------------------------------------------------- entry points */

/* keys naming a file, relative to the file that names them: openloop.table (a setting's stays
 * relative to the working directory); 0 or -1 */
static int resolve_paths(hx_yld *ld, hx_ynode *root)
{
  hx_ynode *ol = hx_ymap_get(root, "openloop");
  hx_ynode *t = ol && ol->kind == HX_YMAP ? hx_ymap_get(ol, "table") : NULL;
  if (!t || t->kind != HX_YSCALAR || !t->text[0] || strcmp(ld->src[t->src], HX_YSET_SOURCE) == 0) {
    return 0;
  }
  t->text = hx_ypath_beside(ld, ld->src[t->src], t->text);
  return t->text ? 0 : -1;
}

/* file + bases + settings -> one merged tree with its file paths resolved, or NULL */
static hx_ynode *load_tree(hx_yld *ld, const char *path, const char *const *sets, int nsets)
{
  hx_ynode *root = hx_yload_tree(ld, path, sets, nsets);
  return root && resolve_paths(ld, root) == 0 ? root : NULL;
}

/* the scenario from a merged tree */
static int read_scenario(hx_yld *ld, hx_ynode *root, const char *path, hx_scenario *sc)
{
  memset(sc, 0, sizeof(*sc));
  if (root->kind != HX_YMAP) {
    return hx_yfail(ld, root, "expected a mapping, got %s", hx_ynode_what(root));
  }
  if (hx_yread_map(ld, root, root, &root_tab, sc) < 0) {
    return -1;
  }
  snprintf(sc->path, sizeof(sc->path), "%s", path);
  return 0;
}

/* load, merge and validate a scenario file with settings laid over it */
int hx_scenario_load(const char *path, const char *const *sets, int nsets, hx_scenario *sc,
                     char *err, size_t errlen)
{
  hx_yld ld;
  hx_yld_init(&ld, err, errlen);
  hx_ynode *root = load_tree(&ld, path, sets, nsets);
  int rc = root ? read_scenario(&ld, root, path, sc) : -1;
  hx_yld_free(&ld);
  return rc;
}

/* the same from text in memory (no base) */
int hx_scenario_load_string(const char *text, size_t len, const char *name, hx_scenario *sc,
                            char *err, size_t errlen)
{
  hx_yld ld;
  hx_yld_init(&ld, err, errlen);
  int src = hx_yld_add_src(&ld, name ? name : "<string>");
  int empty = 0;
  hx_ynode *root = src >= 0 ? hx_yparse(&ld, text, len, src, 0, "(syntax)", &empty) : NULL;
  int rc = -1;
  if (!root && empty) {
    hx_yerr_at(&ld, src, 1, "(root)", "expected a mapping, got an empty document");
  } else if (root && hx_ymap_find(root, "base") >= 0) {
    int i = hx_ymap_find(root, "base");
    hx_yerr_at(&ld, src, root->key_line[i], "base", "not allowed in a scenario given as text (flatten it first)");
  } else if (root) {
    rc = read_scenario(&ld, root, "<string>", sc);
  }
  hx_yld_free(&ld);
  return rc;
}

/* one self-contained YAML text of a file with its bases and settings merged */
char *hx_scenario_flatten(const char *path, const char *const *sets, int nsets, char *err,
                          size_t errlen)
{
  hx_yld ld;
  hx_yld_init(&ld, err, errlen);
  hx_scenario *sc = malloc(sizeof(*sc));
  hx_ynode *root = sc ? load_tree(&ld, path, sets, nsets) : NULL;
  char *text = NULL;
  // only a valid scenario is flattened, so a receiving host never sees a text that fails
  if (root && read_scenario(&ld, root, path, sc) == 0) {
    char *body = hx_yemit(root);
    if (body && strlen(body) > (size_t)HX_YTEXT_MAX) {
      // what is sent must load again where it is received
      hx_yerr_at(&ld, 0, 0, "(flatten)", "the text is %zu bytes, more than the limit of %ld bytes",
                 strlen(body), HX_YTEXT_MAX);
      free(body);
      body = NULL;
    }
    if (body) {
      const char *head = "# flattened scenario: bases and settings merged\n";
      text = malloc(strlen(head) + strlen(body) + 1);
      if (text) {
        strcpy(text, head);
        strcat(text, body);
      }
      free(body);
    }
    if (!text) {
      hx_yerr_at(&ld, 0, 0, "(flatten)", "cannot emit the YAML text");
    }
  } else if (!sc) {
    hx_yerr_at(&ld, 0, 0, "(memory)", "out of memory");
  }
  free(sc);
  hx_yld_free(&ld);
  return text;
}

/* the `cascade:` section of a YAML text, read as in a scenario */
int hx_scenario_load_cascade(const char *text, size_t len, const char *name, hx_cascade_setting *set,
                             int *n, char *err, size_t errlen)
{
  hx_yld ld;
  hx_yld_init(&ld, err, errlen);
  *n = 0;
  int src = hx_yld_add_src(&ld, name ? name : "<string>");
  int empty = 0;
  hx_ynode *root = src >= 0 ? hx_yparse(&ld, text, len, src, 0, "(syntax)", &empty) : NULL;
  const hx_ynode *sec = hx_ymap_get(root, "cascade");
  int rc = root || empty ? 0 : -1;
  if (sec) {
    size_t mark = hx_ykey_push(&ld, "cascade");
    rc = read_cascade_settings(&ld, sec, set, n);
    hx_ykey_pop(&ld, mark);
  }
  hx_yld_free(&ld);
  return rc;
}

int hx_scenario_hold(const hx_scenario *sc)
{
  return sc->ctrl_period > 0 ? sc->ctrl_period : 1;
}
