/* hx_arm: the airframe plus a serial arm of revolute joints; forward
 * kinematics and the composite mass properties of the whole vehicle.
 *
 * Frames (docs/model.md §3): everything is expressed in the body frame B
 * (FRD, origin O at the airframe's own centre of gravity). Frame 0 is B
 * itself; frame k (k = 1..n_joints) is attached after joint k:
 *   R_k = R_{k-1} * Rot(axis_k, q_k),   p_k = p_{k-1} + R_{k-1} * origin_k.
 * A body rides on one frame, with its CG at `pos` and its principal axes
 * turned by `rot` in that frame.
 *
 * The arm's motion is prescribed, so given (q, qd, qdd) every rate below is
 * analytic: cd, cdd, Jc_dot, h_rel, h_rel_dot (rates taken in B).
 */
#ifndef HX_ARM_H
#define HX_ARM_H

#define HX_MAX_JOINTS 6
#define HX_MAX_BODIES 8
#define HX_NAME_MAX 32

typedef enum {
  HX_SHAPE_POINT = 0,   /* point mass: no inertia of its own */
  HX_SHAPE_BOX,         /* solid cuboid, size = full edge lengths (x, y, z), m */
  HX_SHAPE_CYLINDER,    /* solid cylinder along local z, size = (radius, length, unused), m */
  HX_SHAPE_SPHERE,      /* solid sphere, size = (radius, unused, unused), m */
  HX_SHAPE_INERTIA      /* inertia given explicitly in `inertia` */
} hx_shape_kind;

typedef struct {
  char name[HX_NAME_MAX];  /* label used in messages and output */
  double origin[3];        /* m, joint origin in the parent frame (B for joint 1) */
  double axis[3];          /* unit axis, in the parent frame */
  double q_min;            /* rad, lower joint limit */
  double q_max;            /* rad, upper joint limit */
} hx_joint_cfg;

typedef struct {
  char name[HX_NAME_MAX];  /* label used in messages and output */
  int frame;               /* frame it rides on: 0 = B, k = after joint k (1..n_joints) */
  double mass;             /* kg, > 0 */
  double pos[3];           /* m, CG in its frame */
  double rot[9];           /* principal axes in its frame (row-major rotation matrix) */
  hx_shape_kind shape;     /* solid it is modelled as */
  double size[3];          /* m, shape dimensions, see hx_shape_kind */
  double inertia[9];       /* kg m^2, about its own CG in its principal axes (given or from shape) */
} hx_body_cfg;

typedef struct {
  double airframe_mass;      /* kg, airframe without the arm; its CG is O */
  double airframe_inertia[9];/* kg m^2, airframe about O, axes of B */
  int n_joints;              /* number of revolute joints, 0..HX_MAX_JOINTS */
  hx_joint_cfg joint[HX_MAX_JOINTS]; /* joints, base to tip */
  int n_bodies;              /* number of arm bodies, 0..HX_MAX_BODIES */
  hx_body_cfg body[HX_MAX_BODIES];   /* arm bodies (airframe excluded) */
} hx_arm_cfg;

/* Composite mass properties of airframe + arm at one instant, all in B. */
typedef struct {
  double mass;          /* kg, M, total */
  double c[3];          /* m, composite CG */
  double cd[3];         /* m/s, dc/dt in B */
  double cdd[3];        /* m/s^2, d2c/dt2 in B */
  double J_o[9];        /* kg m^2, inertia about O */
  double J_c[9];        /* kg m^2, inertia about the composite CG */
  double J_c_dot[9];    /* kg m^2/s, dJ_c/dt in B */
  double h_rel[3];      /* kg m^2/s, angular momentum of the relative motion about the composite CG */
  double h_rel_dot[3];  /* kg m^2/s^2, dh_rel/dt in B */
} hx_massprops;

/* The joints over one step [t_k, t_k + h]: angles (rad), rates (rad/s) and accelerations
 * (rad/s^2) at both ends, each taken from inside the step (at t_k the limit from after it, at
 * t_k + h from before it), so a motion that starts or stops at a step boundary is seen on the
 * side where it runs. n_joints entries of each are used. */
typedef struct {
  double q0[HX_MAX_JOINTS];    /* rad, angles at t_k */
  double qd0[HX_MAX_JOINTS];   /* rad/s, rates at t_k */
  double qdd0[HX_MAX_JOINTS];  /* rad/s^2, accelerations at t_k */
  double q1[HX_MAX_JOINTS];    /* rad, angles at t_k + h */
  double qd1[HX_MAX_JOINTS];   /* rad/s, rates at t_k + h */
  double qdd1[HX_MAX_JOINTS];  /* rad/s^2, accelerations at t_k + h */
} hx_arm_motion;

/* Pose and rates of every arm body at one instant, in B. */
typedef struct {
  double r[HX_MAX_BODIES][3];     /* m, body CG */
  double rd[HX_MAX_BODIES][3];    /* m/s, body CG velocity relative to B */
  double rdd[HX_MAX_BODIES][3];   /* m/s^2, body CG acceleration relative to B */
  double R[HX_MAX_BODIES][9];     /* body principal axes in B */
  double w[HX_MAX_BODIES][3];     /* rad/s, body angular velocity relative to B */
  double wd[HX_MAX_BODIES][3];    /* rad/s^2, its rate in B */
  double I[HX_MAX_BODIES][9];     /* kg m^2, body inertia about its CG, axes of B */
  double I_dot[HX_MAX_BODIES][9]; /* kg m^2/s, its rate in B */
} hx_arm_kin;

/* principal inertia (kg m^2, diagonal 3x3) of a solid shape of mass m; point: zero */
void hx_shape_inertia(double res[9], hx_shape_kind shape, const double size[3], double m);

/* fill each body's `inertia` from its shape (bodies of HX_SHAPE_INERTIA are kept) */
void hx_arm_derive(hx_arm_cfg *cfg);

/* forward kinematics of every arm body at joint angles q, rates qd, accelerations qdd (rad, rad/s, rad/s^2);
 * any of q, qd, qdd may be NULL, meaning zero. Body inertias come from the shape (or `inertia` for
 * HX_SHAPE_INERTIA), so they are right even if hx_arm_derive was not called */
void hx_arm_kinematics(const hx_arm_cfg *cfg, const double *q, const double *qd,
                       const double *qdd, hx_arm_kin *kin);

/* composite mass properties and their rates from the kinematics */
void hx_arm_massprops_kin(const hx_arm_cfg *cfg, const hx_arm_kin *kin, hx_massprops *mp);

/* composite mass properties at (q, qd, qdd); the same as kinematics followed by massprops_kin
 * (NULL q, qd or qdd: zero) */
void hx_arm_massprops(const hx_arm_cfg *cfg, const double *q, const double *qd,
                      const double *qdd, hx_massprops *mp);

/* joints at fraction s of a step of h s (0..1) of motion m (n joints): the quintic Hermite
 * interpolant matching angle, rate and acceleration at both ends, and its two derivatives;
 * the ends themselves exactly at s <= 0 and s >= 1 */
void hx_arm_motion_at(const hx_arm_motion *m, int n, double h, double s, double *q, double *qd,
                      double *qdd);

/* force (N) and moment about O (N m) that the arm exerts on the airframe, in B,
 * given the airframe's motion: a_o the inertial acceleration of O minus gravity
 * (specific force, m/s^2, in B; at hover (0,0,-g)), w and wd the body rates (rad/s, rad/s^2) */
void hx_arm_wrench(const hx_arm_cfg *cfg, const hx_arm_kin *kin, const double a_o_minus_g[3],
                   const double w[3], const double wd[3], double force[3], double moment[3]);

/* the pose at grid index idx (n_joints entries): steps points per joint over its limits, both included */
void hx_arm_grid_pose(const hx_arm_cfg *cfg, const int *idx, int steps, double *q);

/* advance the grid index idx over n joints; returns 0 once every pose has been visited */
int hx_arm_grid_next(int *idx, int n, int steps);

#endif
