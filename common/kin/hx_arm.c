/* hx_arm: forward kinematics of the arm and the composite mass properties
 * of airframe + arm (docs/model.md §3), see hx_arm.h.
 *
 * Every rate is relative to B and differentiated in B. A frame k carries its
 * pose (R_k, p_k) and its motion relative to B: angular velocity W_k and
 * acceleration A_k, origin velocity v_k and acceleration a_k. Joint k turns
 * about z_k = R_{k-1} axis_k, an axis fixed in frame k-1, so
 *   W_k = W_{k-1} + z_k qd_k,   A_k = A_{k-1} + W_{k-1} x z_k qd_k + z_k qdd_k,
 * and the joint origin rides rigidly on frame k-1.
 */
#include "hx_arm.h"

#include <string.h>

#include "hx_math.h"

/* motion of one frame relative to B, all in B */
typedef struct {
  double R[9];   /* orientation */
  double p[3];   /* m, origin */
  double v[3];   /* m/s, origin velocity */
  double a[3];   /* m/s^2, origin acceleration */
  double W[3];   /* rad/s, angular velocity */
  double A[3];   /* rad/s^2, angular acceleration */
} hx_frame;

//---------------------------------- shapes --------------------------------------------------------

/* principal inertia of a solid shape of mass m */
void hx_shape_inertia(double res[9], hx_shape_kind shape, const double size[3], double m)
{
  hx_m3_zero(res);
  switch (shape) {
  case HX_SHAPE_BOX: {
    double x2 = size[0] * size[0], y2 = size[1] * size[1], z2 = size[2] * size[2];
    res[0] = m * (y2 + z2) / 12.0;
    res[4] = m * (x2 + z2) / 12.0;
    res[8] = m * (x2 + y2) / 12.0;
    break;
  }
  case HX_SHAPE_CYLINDER: {
    double r2 = size[0] * size[0], l2 = size[1] * size[1];
    res[0] = res[4] = m * (3.0 * r2 + l2) / 12.0;
    res[8] = m * r2 / 2.0;
    break;
  }
  case HX_SHAPE_SPHERE:
    res[0] = res[4] = res[8] = 0.4 * m * size[0] * size[0];
    break;
  case HX_SHAPE_POINT:
  case HX_SHAPE_INERTIA:
  default:
    // a point has none; an explicit inertia is not the shape's to compute
    break;
  }
}

/* inertia of a body about its CG in its principal axes: the shape's, unless given explicitly */
static void body_inertia_local(double res[9], const hx_body_cfg *b)
{
  // computed from the shape here too, so a cfg that skipped hx_arm_derive is still right
  if (b->shape == HX_SHAPE_INERTIA) {
    hx_m3_copy(res, b->inertia);
  } else {
    hx_shape_inertia(res, b->shape, b->size, b->mass);
  }
}

/* fill each body's inertia from its shape */
void hx_arm_derive(hx_arm_cfg *cfg)
{
  for (int i = 0; i < cfg->n_bodies && i < HX_MAX_BODIES; i++) {
    hx_body_cfg *b = &cfg->body[i];
    if (b->shape != HX_SHAPE_INERTIA) {
      hx_shape_inertia(b->inertia, b->shape, b->size, b->mass);
    }
  }
}

//---------------------------------- kinematics ----------------------------------------------------

/* a = A x s + W x (W x s): acceleration of a point rigidly at s on a turning frame, less the origin's */
static void rigid_accel(double res[3], const double W[3], const double A[3], const double s[3])
{
  double ws[3], wws[3], as[3];
  hx_v3_cross(as, A, s);
  hx_v3_cross(ws, W, s);
  hx_v3_cross(wws, W, ws);
  hx_v3_add(res, as, wws);
}

/* frame k from frame k-1 and joint k at (q, qd, qdd) */
static void joint_step(hx_frame *f, const hx_frame *prev, const hx_joint_cfg *j,
                       double q, double qd, double qdd)
{
  // the joint origin is a point fixed in the parent frame
  double d[3], wd[3], acc[3];
  hx_m3_mulv(d, prev->R, j->origin);
  hx_v3_add(f->p, prev->p, d);
  hx_v3_cross(wd, prev->W, d);
  hx_v3_add(f->v, prev->v, wd);
  rigid_accel(acc, prev->W, prev->A, d);
  hx_v3_add(f->a, prev->a, acc);

  // orientation: turn about the joint axis, given in the parent frame
  double rot[9], u[3], n = hx_v3_norm(j->axis);
  hx_m3_axis_angle(rot, j->axis, q);
  hx_m3_mul(f->R, prev->R, rot);
  hx_v3_scale(u, j->axis, n > 0.0 ? 1.0 / n : 0.0);

  // z is fixed in the parent frame, so its rate is W_{k-1} x z
  double z[3], wz[3];
  hx_m3_mulv(z, prev->R, u);
  hx_v3_addscl(f->W, prev->W, z, qd);
  hx_v3_cross(wz, prev->W, z);
  hx_v3_addscl(f->A, prev->A, wz, qd);
  hx_v3_addscl(f->A, f->A, z, qdd);
}

/* I_dot = [w]x I - I [w]x: the rate of a tensor turning at w */
static void tensor_rate(double res[9], const double w[3], const double I[9])
{
  double wx[9], a[9], b[9];
  hx_m3_skew(wx, w);
  hx_m3_mul(a, wx, I);
  hx_m3_mul(b, I, wx);
  hx_m3_sub(res, a, b);
}

/* one body's pose and rates in B: a row of hx_arm_kin */
typedef struct {
  double r[3];      /* m, CG */
  double rd[3];     /* m/s, CG velocity relative to B */
  double rdd[3];    /* m/s^2, CG acceleration relative to B */
  double R[9];      /* principal axes in B */
  double w[3];      /* rad/s, angular velocity relative to B */
  double wd[3];     /* rad/s^2, its rate */
  double I[9];      /* kg m^2, inertia about the CG, axes of B */
  double I_dot[9];  /* kg m^2/s, its rate */
} body_motion;

/* pose and rates of one body riding on frame f */
static void body_kin(const hx_body_cfg *b, const hx_frame *f, body_motion *bm)
{
  double s[3], ws[3], acc[3];
  hx_m3_mulv(s, f->R, b->pos);
  hx_v3_add(bm->r, f->p, s);
  hx_v3_cross(ws, f->W, s);
  hx_v3_add(bm->rd, f->v, ws);
  rigid_accel(acc, f->W, f->A, s);
  hx_v3_add(bm->rdd, f->a, acc);

  hx_m3_mul(bm->R, f->R, b->rot);
  hx_v3_copy(bm->w, f->W);
  hx_v3_copy(bm->wd, f->A);

  double jl[9];
  body_inertia_local(jl, b);
  hx_m3_rotate(bm->I, bm->R, jl);
  tensor_rate(bm->I_dot, bm->w, bm->I);
}

/* frames 1..n_joints at (q, qd, qdd) after frame 0 = B at rest; returns n_joints (clamped) */
static int arm_frames(const hx_arm_cfg *cfg, const double *q, const double *qd, const double *qdd,
                      hx_frame frame[HX_MAX_JOINTS + 1])
{
  int nj = cfg->n_joints < HX_MAX_JOINTS ? cfg->n_joints : HX_MAX_JOINTS;
  memset(&frame[0], 0, sizeof(frame[0]));
  hx_m3_eye(frame[0].R);
  for (int k = 1; k <= nj; k++) {
    joint_step(&frame[k], &frame[k-1], &cfg->joint[k-1],
               q ? q[k-1] : 0.0, qd ? qd[k-1] : 0.0, qdd ? qdd[k-1] : 0.0);
  }
  return nj;
}

/* the frame body i rides on; an out-of-range index falls back to B rather than reading past
 * the frames */
static const hx_frame *body_frame(const hx_arm_cfg *cfg, const hx_frame *frame, int nj, int i)
{
  int f = cfg->body[i].frame;
  return &frame[f < 0 || f > nj ? 0 : f];
}

/* number of arm bodies (clamped) */
static int arm_bodies(const hx_arm_cfg *cfg)
{
  return cfg->n_bodies < HX_MAX_BODIES ? cfg->n_bodies : HX_MAX_BODIES;
}

/* forward kinematics of every arm body; NULL q, qd or qdd count as zero */
void hx_arm_kinematics(const hx_arm_cfg *cfg, const double *q, const double *qd,
                       const double *qdd, hx_arm_kin *kin)
{
  hx_frame frame[HX_MAX_JOINTS + 1];
  int nj = arm_frames(cfg, q, qd, qdd, frame), nb = arm_bodies(cfg);
  for (int i = 0; i < nb; i++) {
    body_motion bm;
    body_kin(&cfg->body[i], body_frame(cfg, frame, nj, i), &bm);
    hx_v3_copy(kin->r[i], bm.r);
    hx_v3_copy(kin->rd[i], bm.rd);
    hx_v3_copy(kin->rdd[i], bm.rdd);
    hx_m3_copy(kin->R[i], bm.R);
    hx_v3_copy(kin->w[i], bm.w);
    hx_v3_copy(kin->wd[i], bm.wd);
    hx_m3_copy(kin->I[i], bm.I);
    hx_m3_copy(kin->I_dot[i], bm.I_dot);
  }
}

//---------------------------------- mass properties -----------------------------------------------

/* res = 2 (r . rd) I - rd r^T - r rd^T: the rate of |r|^2 I - r r^T */
static void steiner_rate(double res[9], const double r[3], const double rd[3])
{
  double d = 2.0 * hx_v3_dot(r, rd);
  double x = r[0], y = r[1], z = r[2], u = rd[0], v = rd[1], w = rd[2];
  // off the diagonal 0.0 - a - b, not -a - b: the same bits where a product is zero
  res[0] = d - u * x - x * u;   res[1] = 0.0 - u * y - x * v; res[2] = 0.0 - u * z - x * w;
  res[3] = 0.0 - v * x - y * u; res[4] = d - v * y - y * v;   res[5] = 0.0 - v * z - y * w;
  res[6] = 0.0 - w * x - z * u; res[7] = 0.0 - w * y - z * v; res[8] = d - w * z - z * w;
}

/* the sums over the bodies that the composite mass properties come from */
typedef struct {
  double mr[3];       /* kg m, sum m r */
  double mrd[3];      /* kg m/s, sum m rd */
  double mrdd[3];     /* kg m/s^2, sum m rdd */
  double Jo_dot[9];   /* kg m^2/s, rate of the inertia about O */
  double h_o[3];      /* kg m^2/s, relative angular momentum about O */
  double h_o_dot[3];  /* kg m^2/s^2, its rate */
} mp_sums;

/* the airframe's share: it sits at O at rest in B, so it adds mass and J, nothing to the sums
 * of m r */
static void mp_begin(const hx_arm_cfg *cfg, hx_massprops *mp, mp_sums *s)
{
  memset(s, 0, sizeof(*s));
  mp->mass = cfg->airframe_mass;
  hx_m3_copy(mp->J_o, cfg->airframe_inertia);
}

/* add one body of mass m moving by bm */
static void mp_add_body(double m, const body_motion *bm, hx_massprops *mp, mp_sums *s)
{
  double tmp[9], v[3];
  const double *r = bm->r, *rd = bm->rd, *rdd = bm->rdd;
  mp->mass += m;
  hx_v3_addscl(s->mr, s->mr, r, m);
  hx_v3_addscl(s->mrd, s->mrd, rd, m);
  hx_v3_addscl(s->mrdd, s->mrdd, rdd, m);

  // J_o = sum R J R^T + m (|r|^2 I - r r^T), and its rate
  hx_m3_add(mp->J_o, mp->J_o, bm->I);
  hx_m3_steiner(tmp, r);
  hx_m3_addscl(mp->J_o, mp->J_o, tmp, m);
  hx_m3_add(s->Jo_dot, s->Jo_dot, bm->I_dot);
  steiner_rate(tmp, r, rd);
  hx_m3_addscl(s->Jo_dot, s->Jo_dot, tmp, m);

  // relative angular momentum about O: J w + m r x rd; its rate I_dot w + J wd + m r x rdd
  hx_m3_mulv(v, bm->I, bm->w);
  hx_v3_add(s->h_o, s->h_o, v);
  hx_v3_cross(v, r, rd);
  hx_v3_addscl(s->h_o, s->h_o, v, m);
  hx_m3_mulv(v, bm->I_dot, bm->w);
  hx_v3_add(s->h_o_dot, s->h_o_dot, v);
  hx_m3_mulv(v, bm->I, bm->wd);
  hx_v3_add(s->h_o_dot, s->h_o_dot, v);
  hx_v3_cross(v, r, rdd);
  hx_v3_addscl(s->h_o_dot, s->h_o_dot, v, m);
}

/* the composite CG and the properties about it from the sums */
static void mp_end(const mp_sums *s, hx_massprops *mp)
{
  double M = mp->mass, inv = M > 0.0 ? 1.0 / M : 0.0;
  hx_v3_scale(mp->c, s->mr, inv);
  hx_v3_scale(mp->cd, s->mrd, inv);
  hx_v3_scale(mp->cdd, s->mrdd, inv);

  // move from O to the composite CG: J_c = J_o - M S(c), J_c_dot = J_o_dot - M S_dot(c, cd)
  double tmp[9];
  hx_m3_steiner(tmp, mp->c);
  hx_m3_addscl(mp->J_c, mp->J_o, tmp, -M);
  steiner_rate(tmp, mp->c, mp->cd);
  hx_m3_addscl(mp->J_c_dot, s->Jo_dot, tmp, -M);

  // h_rel = h_o - M c x cd: this term is the airframe's own share, rho = -c (docs/model.md §3)
  double v[3];
  hx_v3_cross(v, mp->c, mp->cd);
  hx_v3_addscl(mp->h_rel, s->h_o, v, -M);
  hx_v3_cross(v, mp->c, mp->cdd);
  hx_v3_addscl(mp->h_rel_dot, s->h_o_dot, v, -M);
}

/* composite mass properties and their rates from the kinematics */
void hx_arm_massprops_kin(const hx_arm_cfg *cfg, const hx_arm_kin *kin, hx_massprops *mp)
{
  mp_sums s;
  mp_begin(cfg, mp, &s);
  for (int i = 0, nb = arm_bodies(cfg); i < nb; i++) {
    body_motion bm;
    hx_v3_copy(bm.r, kin->r[i]);
    hx_v3_copy(bm.rd, kin->rd[i]);
    hx_v3_copy(bm.rdd, kin->rdd[i]);
    hx_v3_copy(bm.w, kin->w[i]);
    hx_v3_copy(bm.wd, kin->wd[i]);
    hx_m3_copy(bm.I, kin->I[i]);
    hx_m3_copy(bm.I_dot, kin->I_dot[i]);
    mp_add_body(cfg->body[i].mass, &bm, mp, &s);
  }
  mp_end(&s, mp);
}

/* composite mass properties at (q, qd, qdd): kinematics and sums body by body, the same
 * operations as hx_arm_kinematics followed by hx_arm_massprops_kin without keeping the rows */
void hx_arm_massprops(const hx_arm_cfg *cfg, const double *q, const double *qd,
                      const double *qdd, hx_massprops *mp)
{
  hx_frame frame[HX_MAX_JOINTS + 1];
  int nj = arm_frames(cfg, q, qd, qdd, frame), nb = arm_bodies(cfg);
  mp_sums s;
  mp_begin(cfg, mp, &s);
  for (int i = 0; i < nb; i++) {
    body_motion bm;
    body_kin(&cfg->body[i], body_frame(cfg, frame, nj, i), &bm);
    mp_add_body(cfg->body[i].mass, &bm, mp, &s);
  }
  mp_end(&s, mp);
}

//---------------------------------- motion over a step --------------------------------------------

/* y(s) = y0 + h v0 s + h^2 a0 s^2 / 2 + c3 s^3 + c4 s^4 + c5 s^5 on [0, 1]: the coefficients
 * follow from the misfits of the quadratic Taylor part at s = 1 (D value, V rate, A acceleration,
 * all in units of s), so that y, y' and y'' meet the far end exactly */
static void hermite5(double y0, double v0, double a0, double y1, double v1, double a1, double h,
                     double s, double *y, double *yd, double *ydd)
{
  double hv0 = h * v0, ha0 = h * h * a0;
  double D = y1 - y0 - hv0 - 0.5 * ha0, V = h * v1 - hv0 - ha0, A = h * h * a1 - ha0;
  double c3 = 10 * D - 4 * V + 0.5 * A, c4 = -15 * D + 7 * V - A, c5 = 6 * D - 3 * V + 0.5 * A;
  *y = y0 + s * (hv0 + s * (0.5 * ha0 + s * (c3 + s * (c4 + s * c5))));
  *yd = (hv0 + s * (ha0 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / h;
  *ydd = (ha0 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (h * h);
}

void hx_arm_motion_at(const hx_arm_motion *m, int n, double h, double s, double *q, double *qd,
                      double *qdd)
{
  int end = s >= 1.0;
  for (int j = 0; j < n && j < HX_MAX_JOINTS; j++) {
    if (s <= 0.0 || end || !(h > 0)) {
      q[j] = end ? m->q1[j] : m->q0[j];
      qd[j] = end ? m->qd1[j] : m->qd0[j];
      qdd[j] = end ? m->qdd1[j] : m->qdd0[j];
    } else {
      hermite5(m->q0[j], m->qd0[j], m->qdd0[j], m->q1[j], m->qd1[j], m->qdd1[j], h, s, &q[j],
               &qd[j], &qdd[j]);
    }
  }
}

//---------------------------------- disturbance wrench --------------------------------------------

/* force and moment about O that the arm exerts on the airframe, in B (Newton-Euler of the arm) */
void hx_arm_wrench(const hx_arm_cfg *cfg, const hx_arm_kin *kin, const double a_o_minus_g[3],
                   const double w[3], const double wd[3], double force[3], double moment[3])
{
  int nb = arm_bodies(cfg);
  double F[3] = {0}, Mo[3] = {0};

  for (int i = 0; i < nb; i++) {
    double m = cfg->body[i].mass;
    const double *r = kin->r[i], *rd = kin->rd[i];

    // inertial CG acceleration less O's: rdd + 2 w x rd + wd x r + w x (w x r)
    double acc[3], t[3];
    rigid_accel(acc, w, wd, r);
    hx_v3_add(acc, acc, kin->rdd[i]);
    hx_v3_cross(t, w, rd);
    hx_v3_addscl(acc, acc, t, 2.0);

    // g - a_k = -(a_o - g) - (a_k - a_o): what the body needs from its support, reversed
    double f[3];
    hx_v3_add(f, a_o_minus_g, acc);
    hx_v3_scale(f, f, -m);
    hx_v3_add(F, F, f);
    hx_v3_cross(t, r, f);
    hx_v3_add(Mo, Mo, t);

    // dH/dt of the body's spin about its CG (Euler): J (wd + wd_k + w x w_k) + W x J W, W = w + w_k
    double W[3], Wd[3], JW[3], dH[3];
    hx_v3_add(W, w, kin->w[i]);
    hx_v3_cross(t, w, kin->w[i]);
    hx_v3_add(Wd, wd, kin->wd[i]);
    hx_v3_add(Wd, Wd, t);
    hx_m3_mulv(dH, kin->I[i], Wd);
    hx_m3_mulv(JW, kin->I[i], W);
    hx_v3_cross(t, W, JW);
    hx_v3_add(dH, dH, t);
    hx_v3_sub(Mo, Mo, dH);
  }

  hx_v3_copy(force, F);
  hx_v3_copy(moment, Mo);
}

void hx_arm_grid_pose(const hx_arm_cfg *cfg, const int *idx, int steps, double *q)
{
  for (int j = 0; j < cfg->n_joints; j++) {
    const hx_joint_cfg *jc = &cfg->joint[j];
    q[j] = jc->q_min + (jc->q_max - jc->q_min) * (double)idx[j] / (double)(steps - 1);
  }
}

int hx_arm_grid_next(int *idx, int n, int steps)
{
  for (int j = n - 1; j >= 0; j--) {
    if (++idx[j] < steps)
      return 1;
    idx[j] = 0;
  }
  return 0;
}
