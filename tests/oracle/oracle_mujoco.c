/* oracle_mujoco: the plant against an independent multibody engine (MuJoCo).
 *
 * usage: oracle_mujoco SCENARIO [KEY=VALUE]...   (scenario settings, e.g. plant.arm_hold=zoh)
 *
 * The multibody is built from the scenario's own data at run time (geometry is data): the
 * airframe a free body with O at its CG, each joint a hinge on a body of its own placed at the
 * joint's origin in its parent, each arm body welded to the frame it rides on with its CG and
 * principal axes. Full inertias are decomposed here (eigenvectors and values, diaginertia plus
 * a quaternion), since MuJoCo 2.2's fullinertia is only good to about 1.5e-6. The MJCF is
 * written to a temporary file and loaded.
 *
 * Both engines are driven open loop for 10 s from the scenario's start (its initial pose, the
 * hover trim when init.trim) by the same rotor speed commands: the hover trim plus small
 * sines, sampled at every step and held over it (ORACLE_HOLD=N: sampled every N steps and held
 * over them, as a controller's commands are; `control`: the scenario's controller period),
 * through the same first-order motor lag (solved exactly on MuJoCo's side). On MuJoCo's side every right-hand side of its RK4 (a quarter of the step):
 *   - the rotors: thrust k_T W^2 along -z_B at each hub, drag torque s_i k_Q W^2 about z_B;
 *   - drag as the project defines it: -k_t (v_c - wind) at the composite CG (v_c its
 *     velocity), -k_r w about it;
 *   - the hinges follow the scenario's trajectories by computed torque: with the generalized
 *     mass matrix M and bias b of MuJoCo, the hinge accelerations are set to the trajectory's
 *     at that time, the free body's solved from the coupled equations, and the hinge torques
 *     that produce exactly those accelerations applied (no servo: a stiff one sags and goes
 *     unstable).
 * The plant runs as the co-simulation runs it (hx_plantsim: the scenario's integrator, the
 * arm's motion from hx_armsim). Compared at every step where the plant puts a state out (every
 * step under the every-step drive; else each logged step and each command's start): the
 * position of O and the attitude.
 * The errors at 1, 5 and 10 s and the largest over the run are printed; the test fails if the
 * largest exceeds 1 mm or 0.05 deg, or if the two engines disagree on
 * the composite CG at the start (a check of the model's construction). ORACLE_TRACE=1 prints
 * both states every 0.5 s; ORACLE_KEEP_MJCF=1 keeps the generated model file.
 * ORACLE_SUBSTEPS=S sets MuJoCo's steps per base step (default 4); ORACLE_TIME=1 also times each
 * engine's share of every step (the plant's hx_armsim_motion and hx_plantsim_step; MuJoCo's
 * steps with the driver's callback) and prints both rates and their ratio (tests/bench/engine).
 * ORACLE_REF=1 also runs two references, hexsim's RK4 at dt/32 and MuJoCo's RK4 at dt/16, and
 * prints how far each engine at its setting is from each (and the references from each other),
 * so that the accuracy both rates are quoted at is measured against neither of them. What the
 * plant's integrator did per step (internal steps, right-hand sides, re-initialisations) is
 * printed in every case. The limits apply to the two engines at their settings alone.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <mujoco/mujoco.h>

#include "hx_armsim.h"
#include "hx_math.h"
#include "hx_plantsim.h"
#include "hx_wind.h"
#include "hx_rotor.h"

#define DURATION 10.0          /* s */
#define SUBSTEPS_DEFAULT 4     /* MuJoCo steps per base step, unless ORACLE_SUBSTEPS says */

/* MuJoCo steps per base step: ORACLE_SUBSTEPS (1..64), else SUBSTEPS_DEFAULT */
static int substeps(void)
{
  const char *s = getenv("ORACLE_SUBSTEPS");
  int n = s ? atoi(s) : SUBSTEPS_DEFAULT;
  return n >= 1 && n <= 64 ? n : SUBSTEPS_DEFAULT;
}

/* base steps each rotor command is held: ORACLE_HOLD, a number (1..1000000) or `control` (the
 * scenario's controller period, as the co-simulation holds its commands); else 1: a new
 * command at every step, the worst case for a multistep integrator, which restarts at each */
static int hold_steps(const hx_scenario *sc)
{
  const char *s = getenv("ORACLE_HOLD");
  long n = !s ? 1 : strcmp(s, "control") == 0 ? hx_scenario_hold(sc) : atol(s);
  return n >= 1 && n <= 1000000 ? (int)n : 1;
}

/* monotonic time, s */
static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#define NV_MAX (6 + HX_MAX_JOINTS)

/* the driver's state, read by MuJoCo's control callback */
typedef struct {
  const hx_scenario *sc;       /* the scenario */
  int air;                     /* MuJoCo id of the airframe body */
  int nj;                      /* hinges */
  int64_t k;                   /* base step being integrated */
  double omega_k[HX_MAX_ROTORS];   /* rad/s, rotor speeds at t_k */
  double cmd[HX_MAX_ROTORS];       /* rad/s, commands over step k */
  double fext[NV_MAX];         /* generalized applied forces (scratch) */
  double M[NV_MAX * NV_MAX];   /* generalized mass matrix (scratch) */
} oracle;

/* MuJoCo's control callback takes no user pointer, so the driver's state is reached from here */
static oracle *the_oracle;

//---------------------------------- the model ------------------------------------------------------

/* eigen-decomposition of a symmetric 3x3 a = V diag(d) V^T by Jacobi rotations; V's columns
 * are the eigenvectors, turned into a proper rotation (det +1) */
static void sym_eigen(const double a_in[9], double d[3], double V[9])
{
  double a[9];
  hx_m3_copy(a, a_in);
  hx_m3_eye(V);
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[1]) + fabs(a[2]) + fabs(a[5]);
    if (off < 1e-300)
      break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        double apq = a[3 * p + q];
        if (apq == 0)
          continue;
        double theta = (a[3 * q + q] - a[3 * p + p]) / (2 * apq);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; k++) {   /* a = J^T a J, columns then rows */
          double akp = a[3 * k + p], akq = a[3 * k + q];
          a[3 * k + p] = c * akp - s * akq;
          a[3 * k + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {
          double apk = a[3 * p + k], aqk = a[3 * q + k];
          a[3 * p + k] = c * apk - s * aqk;
          a[3 * q + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = V[3 * k + p], vkq = V[3 * k + q];
          V[3 * k + p] = c * vkp - s * vkq;
          V[3 * k + q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 3; i++)
    d[i] = a[4 * i];
  if (hx_m3_det(V) < 0)
    for (int k = 0; k < 3; k++)
      V[3 * k + 2] = -V[3 * k + 2];
}

/* unit quaternion (w, x, y, z) of a rotation matrix */
static void quat_of(const double R[9], double q[4])
{
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = 2 * sqrt(1 + tr);
    q[0] = s / 4, q[1] = (R[7] - R[5]) / s, q[2] = (R[2] - R[6]) / s, q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = 2 * sqrt(1 + R[0] - R[4] - R[8]);
    q[0] = (R[7] - R[5]) / s, q[1] = s / 4, q[2] = (R[1] + R[3]) / s, q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = 2 * sqrt(1 + R[4] - R[0] - R[8]);
    q[0] = (R[2] - R[6]) / s, q[1] = (R[1] + R[3]) / s, q[2] = s / 4, q[3] = (R[5] + R[7]) / s;
  } else {
    double s = 2 * sqrt(1 + R[8] - R[0] - R[4]);
    q[0] = (R[3] - R[1]) / s, q[1] = (R[2] + R[6]) / s, q[2] = (R[5] + R[7]) / s, q[3] = s / 4;
  }
  hx_q_normalize(q);
}

/* an <inertial> of mass m at pos whose inertia about its CG is I (axes of the enclosing body) */
static void put_inertial(FILE *f, double m, const double pos[3], const double I[9])
{
  double d[3], V[9], q[4];
  sym_eigen(I, d, V);
  quat_of(V, q);
  fprintf(f, "<inertial pos='%.17g %.17g %.17g' quat='%.17g %.17g %.17g %.17g' mass='%.17g' "
          "diaginertia='%.17g %.17g %.17g'/>\n", pos[0], pos[1], pos[2], q[0], q[1], q[2], q[3],
          m, d[0], d[1], d[2]);
}

/* inertia of arm body b about its CG in the axes of the frame it rides on */
static void body_inertia(const hx_body_cfg *b, double I[9])
{
  double local[9];
  if (b->shape == HX_SHAPE_INERTIA)
    hx_m3_copy(local, b->inertia);
  else
    hx_shape_inertia(local, b->shape, b->size, b->mass);
  hx_m3_rotate(I, b->rot, local);
}

/* the bodies riding on frame fr, as welded children, and the frame of the next joint inside */
static int put_frame(FILE *f, const hx_arm_cfg *a, int fr)
{
  int riders = 0;
  for (int i = 0; i < a->n_bodies; i++) {
    const hx_body_cfg *b = &a->body[i];
    double I[9], zero[3] = {0, 0, 0};
    if (b->frame != fr)
      continue;
    body_inertia(b, I);
    fprintf(f, "<body name='%s' pos='%.17g %.17g %.17g'>\n", b->name, b->pos[0], b->pos[1],
            b->pos[2]);
    put_inertial(f, b->mass, zero, I);
    fprintf(f, "</body>\n");
    riders++;
  }
  if (fr < a->n_joints) {
    const hx_joint_cfg *j = &a->joint[fr];
    fprintf(f, "<body name='frame%d' pos='%.17g %.17g %.17g'>\n", fr + 1, j->origin[0],
            j->origin[1], j->origin[2]);
    fprintf(f, "<joint name='%s' type='hinge' pos='0 0 0' axis='%.17g %.17g %.17g'/>\n", j->name,
            j->axis[0], j->axis[1], j->axis[2]);
    if (put_frame(f, a, fr + 1) < 0)
      return -1;
    fprintf(f, "</body>\n");
  }
  return riders > 0 || fr == 0 ? 0 : -1;
}

/* the MJCF of the scenario's vehicle, O at p0 with attitude q0, into path; 0 or -1 */
static int write_mjcf(const hx_scenario *sc, const double p0[3], const double q0[4],
                      const char *path)
{
  FILE *f = fopen(path, "w");
  double zero[3] = {0, 0, 0};
  if (!f)
    return -1;
  fprintf(f, "<mujoco model='%s'>\n<compiler angle='radian' inertiafromgeom='false'/>\n",
          sc->name);
  fprintf(f, "<option timestep='%.17g' integrator='RK4' gravity='0 0 %.17g'>\n"
          "<flag contact='disable'/>\n</option>\n<worldbody>\n", sc->dt / substeps(),
          sc->plant.gravity);
  fprintf(f, "<body name='airframe' pos='%.17g %.17g %.17g' quat='%.17g %.17g %.17g %.17g'>\n"
          "<freejoint/>\n", p0[0], p0[1], p0[2], q0[0], q0[1], q0[2], q0[3]);
  put_inertial(f, sc->arm.airframe_mass, zero, sc->arm.airframe_inertia);
  int r = put_frame(f, &sc->arm, 0);
  fprintf(f, "</body>\n</worldbody>\n</mujoco>\n");
  if (fclose(f) != 0 || r < 0) {
    fprintf(stderr, "oracle: every joint's frame needs a body riding on it\n");
    return -1;
  }
  return 0;
}

//---------------------------------- the drive ------------------------------------------------------

/* rotor speeds at t within step k: the first-order lag from omega_k toward the commands */
static void rotor_speeds(const oracle *o, double t, double *omega)
{
  const hx_rotor_cfg *rc = &o->sc->plant.rotor;
  double tau = t - (double)o->k * o->sc->dt;
  for (int i = 0; i < rc->n; i++)
    omega[i] = rc->tau_m > 0 ? o->cmd[i] + (o->omega_k[i] - o->cmd[i]) * exp(-tau / rc->tau_m)
                             : o->cmd[i];
}

/* the trajectory's joint accelerations at t within step k (its end: as the motion ran before) */
static void joint_accels(const oracle *o, double t, double *qdd)
{
  double t1 = (double)(o->k + 1) * o->sc->dt, q, qd;
  for (int j = 0; j < o->nj; j++) {
    if (t >= t1 - 1e-12 * o->sc->dt)
      hx_traj_eval_before(&o->sc->joint[j], t1, &q, &qd, &qdd[j]);
    else
      hx_traj_eval(&o->sc->joint[j], t, &q, &qd, &qdd[j]);
  }
}

/* generalized forces of the rotors and the drag on the airframe into o->fext */
static void applied_forces(const mjModel *m, mjData *d, oracle *o)
{
  const hx_scenario *sc = o->sc;
  const hx_rotor_cfg *rc = &sc->plant.rotor;
  double R[9], omega[HX_MAX_ROTORS], kt = hx_rotor_kt(rc), kq = hx_rotor_kq(rc);
  double *O = d->qpos, zero[3] = {0, 0, 0};
  hx_q_to_m3(R, d->qpos + 3);
  mju_zero(o->fext, m->nv);
  rotor_speeds(o, d->time, omega);
  for (int i = 0; i < rc->n; i++) {
    double hub[3], pw[3], fb[3] = {0, 0, -kt * omega[i] * omega[i]}, fw[3], mb[3], mw[3];
    hx_rotor_pos(rc, i, hub);
    hx_m3_mulv(pw, R, hub);
    hx_v3_add(pw, pw, O);
    hx_m3_mulv(fw, R, fb);
    mb[0] = mb[1] = 0;
    mb[2] = rc->spin[i] * kq * omega[i] * omega[i];
    hx_m3_mulv(mw, R, mb);
    mj_applyFT(m, d, fw, mw, pw, o->air, o->fext);
  }
  /* drag: on the composite CG's air-relative velocity, and on the body rates */
  mj_subtreeVel(m, d);
  double f[3], mb[3], mw[3], wind[3];
  hx_wind_at(&sc->plant.wind, d->time, wind);
  for (int k = 0; k < 3; k++)
    f[k] = -sc->plant.k_t * (d->subtree_linvel[3 * o->air + k] - wind[k]);
  mj_applyFT(m, d, f, zero, d->subtree_com + 3 * o->air, o->air, o->fext);
  hx_v3_scale(mb, d->qvel + 3, -sc->plant.k_r);   /* a free joint's angular velocity is in B */
  hx_m3_mulv(mw, R, mb);
  mj_applyFT(m, d, zero, mw, O, o->air, o->fext);
}

/* MuJoCo's control callback, at every stage of its RK4 (positions and velocities known):
 * computed torque. With a the accelerations, M a = f_ext - b + (0, tau): the hinges' part of a
 * is the trajectory's, the free body's follows from its six rows, and tau from the hinges' */
static void oracle_control(const mjModel *m, mjData *d)
{
  oracle *o = the_oracle;
  int nv = m->nv, nj = o->nj;
  double a[NV_MAX], rhs[6], Mff[36];
  applied_forces(m, d, o);
  mj_fullM(m, o->M, d->qM);
  joint_accels(o, d->time, a + 6);
  for (int i = 0; i < 6; i++) {
    rhs[i] = o->fext[i] - d->qfrc_bias[i];
    for (int j = 0; j < nj; j++)
      rhs[i] -= o->M[i * nv + 6 + j] * a[6 + j];
    for (int j = 0; j < 6; j++)
      Mff[6 * i + j] = o->M[i * nv + j];
  }
  if (hx_mn_solve_spd(Mff, 6, rhs, a) != 0) {
    mju_zero(d->qfrc_applied, nv);
    return;
  }
  for (int i = 0; i < nv; i++)
    d->qfrc_applied[i] = o->fext[i];
  for (int j = 0; j < nj; j++) {
    double tau = d->qfrc_bias[6 + j] - o->fext[6 + j];
    for (int i = 0; i < nv; i++)
      tau += o->M[(6 + j) * nv + i] * a[i];
    d->qfrc_applied[6 + j] += tau;
  }
}

/* where the trajectories' rates jump at t_k (a motion that starts at speed), the same jump of
 * MuJoCo's hinge rates and the impulse it gives the free body: with the hinge rates changed
 * by dq, the free body's change by -M_ff^-1 M_fh dq (the generalized momentum of the free
 * body's rows is kept: nothing outside acts impulsively); 0, or -1 */
static int hinge_jump(const mjModel *m, mjData *d, oracle *o)
{
  int nv = m->nv, nj = o->nj, jump = 0;
  double t = (double)o->k * o->sc->dt, dq[HX_MAX_JOINTS], rhs[6], dv[6], Mff[36];
  for (int j = 0; j < nj; j++) {
    double q, qd, qdd;
    hx_traj_eval(&o->sc->joint[j], t, &q, &qd, &qdd);
    dq[j] = qd - d->qvel[6 + j];
    jump |= fabs(dq[j]) > 1e-9;
  }
  if (!jump)
    return 0;
  mj_forward(m, d);
  mj_fullM(m, o->M, d->qM);
  for (int i = 0; i < 6; i++) {
    rhs[i] = 0;
    for (int j = 0; j < nj; j++)
      rhs[i] -= o->M[i * nv + 6 + j] * dq[j];
    for (int j = 0; j < 6; j++)
      Mff[6 * i + j] = o->M[i * nv + j];
  }
  if (hx_mn_solve_spd(Mff, 6, rhs, dv) != 0)
    return -1;
  for (int i = 0; i < 6; i++)
    d->qvel[i] += dv[i];
  for (int j = 0; j < nj; j++)
    d->qvel[6 + j] += dq[j];
  return 0;
}

/* the open-loop commands over step k: the trim plus small sines, one frequency per rotor,
 * sampled at the step that starts k's hold (every step, or every ORACLE_HOLD steps) */
static void commands(const hx_scenario *sc, const double *trim, int64_t k, double *cmd)
{
  double t = (double)(k - k % hold_steps(sc)) * sc->dt;
  for (int i = 0; i < sc->plant.rotor.n; i++)
    cmd[i] = trim[i] * (1 + 0.01 * sin(2 * HX_PI * (0.3 + 0.13 * i) * t + i));
  hx_rotor_clamp(&sc->plant.rotor, cmd);
}

/* angle (rad) between two attitudes, from the vector part of a^-1 b */
static double quat_angle(const double a[4], const double b[4])
{
  double ai[4] = {a[0], -a[1], -a[2], -a[3]}, r[4];
  hx_q_mul(r, ai, b);
  return 2 * atan2(sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]), fabs(r[0]));
}

/* one MuJoCo instance of the model: its data and how many steps of it make a base step */
typedef struct {
  mjModel *m;                  /* the model (owned) */
  mjData *d;                   /* its state (owned) */
  int nsub;                    /* MuJoCo steps per base step */
} mj_engine;

/* the largest distance between two engines' O (m) and attitudes (deg) so far */
typedef struct {
  double pos;                  /* m */
  double att;                  /* deg */
} gap;

/* take the distance between (O_a, q_a) and (O_b, q_b) into g; the position difference into dp */
static void gap_take(gap *g, const double *pos_a, const double *q_a, const double *pos_b,
                     const double *q_b, double dp[3], double *att)
{
  hx_v3_sub(dp, pos_a, pos_b);
  *att = hx_rad2deg(quat_angle(q_a, q_b));
  g->pos = fmax(g->pos, hx_v3_norm(dp));
  g->att = fmax(g->att, *att);
}

/* the engine's copy of model m at nsub steps per base step dt, at the state of d; 0 or -1 */
static int mj_engine_make(const mjModel *m, const mjData *d, double dt, int nsub, mj_engine *e)
{
  e->m = mj_copyModel(NULL, m);
  e->d = e->m ? mj_makeData(e->m) : NULL;
  if (!e->d)
    return -1;
  e->m->opt.timestep = dt / nsub;
  e->nsub = nsub;
  mj_copyData(e->d, e->m, d);
  return 0;
}

/* MuJoCo over base step o->k (o's commands and rotor speeds at t_k); 0, or -1 */
static int mj_engine_step(mj_engine *e, oracle *o)
{
  if (hinge_jump(e->m, e->d, o) < 0) {
    fprintf(stderr, "oracle: singular mass matrix at step %lld\n", (long long)o->k);
    return -1;
  }
  for (int s = 0; s < e->nsub; s++)
    mj_step(e->m, e->d);
  e->d->time = (double)(o->k + 1) * o->sc->dt;   /* no drift of MuJoCo's clock over the substeps */
  return 0;
}

/* the plant over base step k under cmd (taken where a new command starts); st: its state at
 * t_k+1 where the plant puts one out (for the next command or a logged step), else NULL; 0, or
 * -1 with a message in err */
static int plant_advance(const hx_scenario *sc, hx_plantsim *p, const hx_cmd_msg *cmd, int64_t k,
                         hx_plantsim_out *out, const hx_vehicle_msg **st, char *err, size_t errlen)
{
  hx_arm_motion mo;
  hx_armsim_motion(sc, k, &mo);
  if (hx_plantsim_step(sc, p, cmd, &mo, out, err, errlen) < 0)
    return -1;
  /* the state at t_k+1: sent for the next command, or after the last step the final record */
  *st = out->send_state ? &out->state : NULL;
  for (int i = 0; i < out->n_records; i++)
    if (out->record[i].step == k + 1)
      *st = &out->record[i].state;
  return 0;
}

/* a plant on scenario sc started as the co-simulation starts it; 0, or -1 with err */
static int plant_begin(const hx_scenario *sc, hx_plantsim *p, hx_plantsim_out *out, char *err,
                       size_t errlen)
{
  hx_arm_motion mo;
  hx_armsim_motion(sc, 0, &mo);
  if (hx_plantsim_init(sc, p, err, errlen) < 0)
    return -1;
  return hx_plantsim_start(sc, p, &mo, out, err, errlen);
}

/* what the plant's integrator did per base step, for the bench */
static void print_integ_stats(const hx_scenario *sc, const hx_plantsim *p)
{
  const hx_integ_stats *is = hx_integ_get_stats(p->ig);
  double n = is->macro_steps > 0 ? (double)is->macro_steps : 1;
  printf("%s: integrator %s (rtol %g, atol %g): per 1 ms step %.3f internal steps, %.3f "
         "right-hand sides, %.4f re-initialisations (%ld in %ld steps)\n", sc->name,
         hx_integ_name(sc->integ.kind), sc->integ.rtol, sc->integ.atol,
         (double)is->internal_steps / n, (double)is->rhs_evals / n, (double)is->reinits / n,
         is->reinits, is->macro_steps);
}

/* the references of ORACLE_REF=1: hexsim RK4 at dt/REF_RK4_SUBSTEPS, MuJoCo RK4 at
 * REF_MJ_SUBSTEPS steps per base step */
#define REF_RK4_SUBSTEPS 32
#define REF_MJ_SUBSTEPS 16
typedef struct {
  int on;                      /* 1: the references run */
  hx_scenario sc;              /* the scenario with the reference integrator */
  hx_plantsim p;               /* hexsim's reference */
  mj_engine mj;                /* MuJoCo's reference */
  gap hx_to_hx, mj_to_hx;      /* the engines at their settings against hexsim's reference */
  gap hx_to_mj, mj_to_mj;      /* ... against MuJoCo's */
  gap refs;                    /* the two references apart */
} refs;

/* set up both references for scenario file path with its settings; 0, or -1 */
static int refs_begin(const char *path, const char **sets, int nsets, const mjModel *m,
                      const mjData *d, refs *r)
{
  char err[512], kind[] = "integrator.kind=rk4", subs[64];
  const char *rsets[20];
  hx_plantsim_out out;
  snprintf(subs, sizeof(subs), "integrator.substeps=%d", REF_RK4_SUBSTEPS);
  memcpy(rsets, sets, sizeof(*sets) * (size_t)nsets);
  rsets[nsets] = kind;
  rsets[nsets + 1] = subs;
  if (hx_scenario_load(path, rsets, nsets + 2, &r->sc, err, sizeof(err)) < 0 ||
      plant_begin(&r->sc, &r->p, &out, err, sizeof(err)) < 0) {
    fprintf(stderr, "oracle: reference: %s\n", err);
    return -1;
  }
  if (mj_engine_make(m, d, r->sc.dt, REF_MJ_SUBSTEPS, &r->mj) < 0) {
    fprintf(stderr, "oracle: reference: cannot copy the MuJoCo model\n");
    return -1;
  }
  r->on = 1;
  return 0;
}

/* both references over base step k (o: its commands), and every distance at t_k+1 from the
 * engines' states (hexsim's st, MuJoCo's d); 0, or -1 */
static int refs_step(refs *r, oracle *o, const hx_cmd_msg *cmd, const hx_vehicle_msg *st,
                     const mjData *d)
{
  char err[512];
  hx_plantsim_out out;
  const hx_vehicle_msg *ref;
  double dp[3], att, *mq = d->qpos, *rq = r->mj.d->qpos;
  if (plant_advance(&r->sc, &r->p, cmd, o->k, &out, &ref, err, sizeof(err)) < 0) {
    fprintf(stderr, "oracle: reference: %s\n", err);
    return -1;
  }
  if (mj_engine_step(&r->mj, o) < 0)
    return -1;
  if (!st)
    return 0;
  if (!ref) {
    fprintf(stderr, "oracle: reference: no state at step %lld\n", (long long)(o->k + 1));
    return -1;
  }
  gap_take(&r->hx_to_hx, st->pos_o, st->quat, ref->pos_o, ref->quat, dp, &att);
  gap_take(&r->mj_to_hx, mq, mq + 3, ref->pos_o, ref->quat, dp, &att);
  gap_take(&r->hx_to_mj, st->pos_o, st->quat, rq, rq + 3, dp, &att);
  gap_take(&r->mj_to_mj, mq, mq + 3, rq, rq + 3, dp, &att);
  gap_take(&r->refs, ref->pos_o, ref->quat, rq, rq + 3, dp, &att);
  return 0;
}

/* the accuracy of each engine at its setting against each reference */
static void refs_print(const refs *r, const hx_scenario *sc, int nsub)
{
  const char *kind = hx_integ_name(sc->integ.kind);
  printf("%s: accuracy against hexsim RK4 x%d: hexsim %s %.3e mm %.3e deg, MuJoCo RK4 x%d %.3e mm "
         "%.3e deg\n", sc->name, REF_RK4_SUBSTEPS, kind, 1e3 * r->hx_to_hx.pos, r->hx_to_hx.att,
         nsub, 1e3 * r->mj_to_hx.pos, r->mj_to_hx.att);
  printf("%s: accuracy against MuJoCo RK4 x%d: hexsim %s %.3e mm %.3e deg, MuJoCo RK4 x%d %.3e mm "
         "%.3e deg (the references %.3e mm %.3e deg apart)\n", sc->name, REF_MJ_SUBSTEPS, kind,
         1e3 * r->hx_to_mj.pos, r->hx_to_mj.att, nsub, 1e3 * r->mj_to_mj.pos, r->mj_to_mj.att,
         1e3 * r->refs.pos, r->refs.att);
}

/* free what the references hold */
static void refs_free(refs *r)
{
  if (!r->on)
    return;
  hx_plantsim_free(&r->p);
  mj_deleteData(r->mj.d);
  mj_deleteModel(r->mj.m);
}

int main(int argc, char **argv)
{
  static hx_scenario sc;
  static oracle o;
  static refs ref;
  hx_plantsim p;
  hx_plantsim_out out;
  hx_arm_motion mo;
  hx_massprops mp0;
  char err[512], path[512];
  const char *sets[16] = {"run.duration=10"};
  int nsets = 1;
  double trim_u[4], trim[HX_MAX_ROTORS], max_pos_m = 1e-3, max_att_deg = 0.05;
  if (argc < 2 || argc > 16) {
    fprintf(stderr, "usage: oracle_mujoco SCENARIO [KEY=VALUE]...\n");
    return 2;
  }
  for (int i = 2; i < argc; i++)
    sets[nsets++] = argv[i];
  if (hx_scenario_load(argv[1], sets, nsets, &sc, err, sizeof(err)) < 0 ||
      plant_begin(&sc, &p, &out, err, sizeof(err)) < 0) {
    fprintf(stderr, "oracle: %s\n", err);
    return 1;
  }

  /* the trim the commands are laid over */
  hx_armsim_motion(&sc, 0, &mo);
  hx_armsim_massprops(&sc, 0, &mp0);
  if (hx_dyn_trim(&sc.plant, &mp0, trim_u, trim) < 0) {
    fprintf(stderr, "oracle: no hover trim\n");
    return 1;
  }

  /* MuJoCo's model from the scenario's data, at the same start */
  snprintf(path, sizeof(path), "%s/hexsim-oracle-XXXXXX.xml",
           getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  int fd = mkstemps(path, 4);
  if (fd < 0 || close(fd) != 0 || write_mjcf(&sc, out.state.pos_o, out.state.quat, path) < 0) {
    fprintf(stderr, "oracle: cannot write %s\n", path);
    return 1;
  }
  mjModel *m = mj_loadXML(path, NULL, err, sizeof(err));
  if (getenv("ORACLE_KEEP_MJCF"))
    fprintf(stderr, "oracle: MJCF kept in %s\n", path);
  else
    unlink(path);
  if (!m) {
    fprintf(stderr, "oracle: MuJoCo: %s\n", err);
    return 1;
  }
  mjData *d = mj_makeData(m);
  mj_engine mj = {m, d, substeps()};
  o.sc = &sc;
  o.air = mj_name2id(m, mjOBJ_BODY, "airframe");
  o.nj = sc.arm.n_joints;
  if (m->nv != 6 + o.nj || o.air < 0) {
    fprintf(stderr, "oracle: unexpected model (nv %d)\n", m->nv);
    return 1;
  }
  for (int j = 0; j < o.nj; j++) {
    d->qpos[7 + j] = mo.q0[j];
    d->qvel[6 + j] = mo.qd0[j];
  }
  memcpy(o.omega_k, out.state.rotor_speed, sizeof(o.omega_k));
  the_oracle = &o;
  mjcb_control = oracle_control;

  /* the same composite CG at the start, or the model is not the same */
  mj_forward(m, d);
  double c_w[3], cg_err;
  hx_v3_sub(c_w, d->subtree_com + 3 * o.air, out.state.pos_c);
  cg_err = hx_v3_norm(c_w);
  printf("%s: composite CG at the start, MuJoCo - hexsim: %.2e m; mass %.6f kg (hexsim %.6f)\n",
         sc.name, cg_err, m->body_subtreemass[o.air], mp0.mass);
  const char *want_ref = getenv("ORACLE_REF");
  if (want_ref && atoi(want_ref) == 1 && refs_begin(argv[1], sets, nsets, m, d, &ref) < 0)
    return 1;

  gap worst = {0, 0};
  double t_hx = 0, t_mj = 0;   /* s, each engine's share */
  int hold = hold_steps(&sc);
  int fail = cg_err > 1e-9 || fabs(m->body_subtreemass[o.air] - mp0.mass) > 1e-9 * mp0.mass;
  for (int64_t k = 0; k < sc.steps; k++) {
    hx_cmd_msg cmd;
    const hx_vehicle_msg *st;
    memset(&cmd, 0, sizeof(cmd));
    cmd.step = k;
    cmd.hold_steps = hold;
    cmd.n_rotors = sc.plant.rotor.n;
    commands(&sc, trim, k, cmd.omega);
    double t0 = now_s();
    int failed = plant_advance(&sc, &p, &cmd, k, &out, &st, err, sizeof(err)) < 0;
    t_hx += now_s() - t0;
    if (failed) {
      fprintf(stderr, "oracle: %s\n", err);
      return 1;
    }
    o.k = k;
    memcpy(o.cmd, cmd.omega, sizeof(o.cmd));
    double t1 = now_s();
    if (mj_engine_step(&mj, &o) < 0)
      return 1;
    t_mj += now_s() - t1;
    if (ref.on && refs_step(&ref, &o, &cmd, st, d) < 0)
      return 1;
    rotor_speeds(&o, d->time, o.omega_k);
    if (!st)
      continue;

    double dp[3], att;
    gap_take(&worst, d->qpos, d->qpos + 3, st->pos_o, st->quat, dp, &att);
    if (getenv("ORACLE_TRACE") && (k + 1) % 500 == 0)
      printf("  t %.1f: mujoco O %+.3f %+.3f %+.3f w %+.2f %+.2f %+.2f | hexsim O %+.3f %+.3f %+.3f w %+.2f %+.2f %+.2f; warnings %d %d %d\n",
             (double)(k + 1) * sc.dt, d->qpos[0], d->qpos[1], d->qpos[2], d->qvel[3], d->qvel[4], d->qvel[5],
             st->pos_o[0], st->pos_o[1], st->pos_o[2], st->rates[0], st->rates[1], st->rates[2],
             d->warning[mjWARN_BADQPOS].number, d->warning[mjWARN_BADQVEL].number, d->warning[mjWARN_BADQACC].number);
    if ((k + 1) % 1000 == 0 && ((k + 1) / 1000 == 1 || (k + 1) / 1000 == 5 || k + 1 == sc.steps))
      printf("%s: t = %4.1f s: |O_mujoco - O_hexsim| %.3e mm, attitude %.3e deg "
             "(largest so far %.3e mm, %.3e deg); O %+.2f %+.2f %+.2f m\n", sc.name,
             (double)(k + 1) * sc.dt, 1e3 * hx_v3_norm(dp), att, 1e3 * worst.pos, worst.att,
             d->qpos[0], d->qpos[1], d->qpos[2]);
  }
  fail |= !(worst.pos <= max_pos_m) || !(worst.att <= max_att_deg);
  printf("%s: largest over %.0f s: %.3e mm (limit %.3g), %.3e deg (limit %.3g): %s\n", sc.name,
         DURATION, 1e3 * worst.pos, 1e3 * max_pos_m, worst.att, max_att_deg, fail ? "FAIL" : "ok");
  print_integ_stats(&sc, &p);
  if (ref.on)
    refs_print(&ref, &sc, mj.nsub);
  if (getenv("ORACLE_TIME"))
    printf("%s: timing: hexsim plant %.0f steps/s, MuJoCo RK4 x%d substeps (with the driver's "
           "callback) %.0f steps/s, ratio hexsim/MuJoCo %.2f (commands held %d steps)\n", sc.name,
           (double)sc.steps / t_hx, mj.nsub, (double)sc.steps / t_mj, t_mj / t_hx, hold);
  mjcb_control = NULL;
  refs_free(&ref);
  mj_deleteData(d);
  mj_deleteModel(m);
  hx_plantsim_free(&p);
  return fail;
}
