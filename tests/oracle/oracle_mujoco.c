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
 * sines, held over each 1 ms step, through the same first-order motor lag (solved exactly on
 * MuJoCo's side). On MuJoCo's side every right-hand side of its RK4 (a quarter of the step):
 *   - the rotors: thrust k_T W^2 along -z_B at each hub, drag torque s_i k_Q W^2 about z_B;
 *   - drag as the project defines it: -k_t (v_c - wind) at the composite CG (v_c its
 *     velocity), -k_r w about it;
 *   - the hinges follow the scenario's trajectories by computed torque: with the generalized
 *     mass matrix M and bias b of MuJoCo, the hinge accelerations are set to the trajectory's
 *     at that time, the free body's solved from the coupled equations, and the hinge torques
 *     that produce exactly those accelerations applied (no servo: a stiff one sags and goes
 *     unstable).
 * The plant runs as the co-simulation runs it (hx_plantsim: the scenario's integrator, the
 * arm's motion from hx_armsim). Compared at every step: the position of O and the attitude.
 * The errors at 1, 5 and 10 s and the largest over the run are printed; the test fails if the
 * largest exceeds 1 mm or 0.05 deg, or if the two engines disagree on
 * the composite CG at the start (a check of the model's construction). ORACLE_TRACE=1 prints
 * both states every 0.5 s; ORACLE_KEEP_MJCF=1 keeps the generated model file.
 * ORACLE_SUBSTEPS=S sets MuJoCo's steps per base step (default 4); ORACLE_TIME=1 also times each
 * engine's share of every step (the plant's hx_armsim_motion and hx_plantsim_step; MuJoCo's
 * steps with the driver's callback) and prints both rates and their ratio (tests/bench/engine).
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

/* the open-loop commands over step k: the trim plus small sines, one frequency per rotor */
static void commands(const hx_scenario *sc, const double *trim, int64_t k, double *cmd)
{
  double t = (double)k * sc->dt;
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

int main(int argc, char **argv)
{
  static hx_scenario sc;
  static oracle o;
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
      hx_plantsim_init(&sc, &p, err, sizeof(err)) < 0) {
    fprintf(stderr, "oracle: %s\n", err);
    return 1;
  }

  /* the plant's start: the initial state, and the trim the commands are laid over */
  hx_armsim_motion(&sc, 0, &mo);
  if (hx_plantsim_start(&sc, &p, &mo, &out, err, sizeof(err)) < 0) {
    fprintf(stderr, "oracle: %s\n", err);
    return 1;
  }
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

  double worst_pos = 0, worst_att = 0, t_hx = 0, t_mj = 0;   /* s, each engine's share */
  int nsub = substeps();
  int fail = cg_err > 1e-9 || fabs(m->body_subtreemass[o.air] - mp0.mass) > 1e-9 * mp0.mass;
  for (int64_t k = 0; k < sc.steps; k++) {
    hx_cmd_msg cmd;
    memset(&cmd, 0, sizeof(cmd));
    cmd.step = k;
    cmd.hold_steps = 1;
    cmd.n_rotors = sc.plant.rotor.n;
    commands(&sc, trim, k, cmd.omega);
    double t0 = now_s();
    hx_armsim_motion(&sc, k, &mo);
    int failed = hx_plantsim_step(&sc, &p, &cmd, &mo, &out, err, sizeof(err)) < 0;
    t_hx += now_s() - t0;
    if (failed) {
      fprintf(stderr, "oracle: %s\n", err);
      return 1;
    }
    /* the state at t_k+1: sent for the next command, or after the last step the final record */
    const hx_vehicle_msg *st = &out.state;
    for (int i = 0; i < out.n_records; i++)
      if (out.record[i].step == k + 1)
        st = &out.record[i].state;
    if (!out.send_state && st == &out.state) {
      fprintf(stderr, "oracle: no state of step %lld\n", (long long)(k + 1));
      return 1;
    }
    o.k = k;
    memcpy(o.cmd, cmd.omega, sizeof(o.cmd));
    double t1 = now_s();
    if (hinge_jump(m, d, &o) < 0) {
      fprintf(stderr, "oracle: singular mass matrix at step %lld\n", (long long)k);
      return 1;
    }
    for (int s = 0; s < nsub; s++)
      mj_step(m, d);
    d->time = (double)(k + 1) * sc.dt;   /* no drift of MuJoCo's clock over the substeps */
    rotor_speeds(&o, d->time, o.omega_k);
    t_mj += now_s() - t1;

    double dp[3], att;
    hx_v3_sub(dp, d->qpos, st->pos_o);
    att = hx_rad2deg(quat_angle(d->qpos + 3, st->quat));
    worst_pos = fmax(worst_pos, hx_v3_norm(dp));
    worst_att = fmax(worst_att, att);
    if (getenv("ORACLE_TRACE") && (k + 1) % 500 == 0)
      printf("  t %.1f: mujoco O %+.3f %+.3f %+.3f w %+.2f %+.2f %+.2f | hexsim O %+.3f %+.3f %+.3f w %+.2f %+.2f %+.2f; warnings %d %d %d\n",
             (double)(k + 1) * sc.dt, d->qpos[0], d->qpos[1], d->qpos[2], d->qvel[3], d->qvel[4], d->qvel[5],
             st->pos_o[0], st->pos_o[1], st->pos_o[2], st->rates[0], st->rates[1], st->rates[2],
             d->warning[mjWARN_BADQPOS].number, d->warning[mjWARN_BADQVEL].number, d->warning[mjWARN_BADQACC].number);
    if ((k + 1) % 1000 == 0 && ((k + 1) / 1000 == 1 || (k + 1) / 1000 == 5 || k + 1 == sc.steps))
      printf("%s: t = %4.1f s: |O_mujoco - O_hexsim| %.3e mm, attitude %.3e deg "
             "(largest so far %.3e mm, %.3e deg); O %+.2f %+.2f %+.2f m\n", sc.name,
             (double)(k + 1) * sc.dt, 1e3 * hx_v3_norm(dp), att, 1e3 * worst_pos, worst_att,
             d->qpos[0], d->qpos[1], d->qpos[2]);
  }
  fail |= !(worst_pos <= max_pos_m) || !(worst_att <= max_att_deg);
  printf("%s: largest over %.0f s: %.3e mm (limit %.3g), %.3e deg (limit %.3g): %s\n", sc.name,
         DURATION, 1e3 * worst_pos, 1e3 * max_pos_m, worst_att, max_att_deg, fail ? "FAIL" : "ok");
  if (getenv("ORACLE_TIME"))
    printf("%s: timing: hexsim plant %.0f steps/s, MuJoCo RK4 x%d substeps (with the driver's "
           "callback) %.0f steps/s, ratio hexsim/MuJoCo %.2f\n", sc.name, (double)sc.steps / t_hx,
           nsub, (double)sc.steps / t_mj, t_mj / t_hx);
  mjcb_control = NULL;
  mj_deleteData(d);
  mj_deleteModel(m);
  hx_plantsim_free(&p);
  return fail;
}
