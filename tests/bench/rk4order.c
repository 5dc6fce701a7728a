/* bench/rk4order: the order of MuJoCo's RK4, measured (not a test; meson builds it where
 * MuJoCo is found, does not run it). The oracle (tests/oracle) and the engine bench
 * (tests/bench/engine) compare hexsim with MuJoCo's RK4 at a given accuracy, and MuJoCo's error
 * there falls only as h^2; this says where that comes from, on two models with no hexsim in them:
 *   spin   one free rigid body, inertia diag(0.1, 0.2, 0.3) kg m^2, no gravity, no torque,
 *          turning at (1, 2, 0.5) rad/s (a tumbling, not a steady, rotation): the error is the
 *          angle between its orientation and the reference's
 *   spring a slide joint on a linear spring (1 kg, 40 N/m): the error is the position's
 * Each runs 2 s at steps h = 4, 2, 1, 0.5, 0.25 ms against MuJoCo's own RK4 at 0.01 ms, and
 * prints the error and the observed order, log2 of the error's fall when h halves (4 for a
 * fourth-order method, 2 for a second-order one).
 * usage: bench-rk4order
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <mujoco/mujoco.h>

#define T_END 2.0          /* s, each run's length */
#define H_REF 1e-5         /* s, the reference's step */

static const char *const spin_body =
  "<body><freejoint/><inertial pos='0 0 0' mass='1' diaginertia='0.1 0.2 0.3'/></body>";
static const char *const spring_body =
  "<body><joint type='slide' axis='1 0 0' stiffness='40'/>"
  "<inertial pos='0 0 0' mass='1' diaginertia='0.1 0.1 0.1'/></body>";

/* the model of `body` with MuJoCo's RK4 at step h, from an in-memory MJCF; NULL after a message */
static mjModel *load(const char *body, double h)
{
  char xml[1024], err[256];
  snprintf(xml, sizeof(xml), "<mujoco><option timestep='%.17g' integrator='RK4' gravity='0 0 0'>"
           "<flag contact='disable'/></option><worldbody>%s</worldbody></mujoco>", h, body);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, "model.xml", (int)strlen(xml)) != 0) {
    fprintf(stderr, "bench-rk4order: no room for the model in MuJoCo's VFS\n");
    return NULL;
  }
  memcpy(vfs.filedata[mj_findFileVFS(&vfs, "model.xml")], xml, strlen(xml));
  mjModel *m = mj_loadXML("model.xml", &vfs, err, sizeof(err));
  mj_deleteVFS(&vfs);
  if (!m)
    fprintf(stderr, "bench-rk4order: MuJoCo refused the model: %s\n", err);
  return m;
}

/* run `body` for T_END s at step h from its initial velocity; qpos at the end into q (nq values) */
static int run(const char *body, double h, double *q, int *nq)
{
  mjModel *m = load(body, h);
  if (!m)
    return -1;
  mjData *d = mj_makeData(m);
  if (m->nv == 6) {           /* the free body: turning about all three axes */
    d->qvel[3] = 1.0;
    d->qvel[4] = 2.0;
    d->qvel[5] = 0.5;
  } else {
    d->qvel[0] = 1.0;         /* the spring: out of its rest position */
  }
  for (long k = 0, n = lround(T_END / h); k < n; k++)
    mj_step(m, d);
  *nq = m->nq;
  memcpy(q, d->qpos, sizeof(double) * (size_t)m->nq);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}

/* the error of q against the reference r: the free body's orientation, the angle of the
 * rotation from r to q (rad, from the relative quaternion conj(r) q, by atan2: exact at small
 * angles, where acos of a dot product is not), or the slide joint's position (m) */
static double error(const double *q, const double *r, int nq)
{
  if (nq == 1)
    return fabs(q[0] - r[0]);
  const double *a = r + 3, *b = q + 3;   /* (w, x, y, z) */
  double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  double x = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
  double y = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
  double z = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
  return 2.0 * atan2(sqrt(x * x + y * y + z * z), fabs(w));
}

/* the convergence table of one model */
static int table(const char *name, const char *body, const char *unit)
{
  double ref[7], q[7], prev = 0.0;
  int nq;
  if (run(body, H_REF, ref, &nq) < 0)
    return -1;
  printf("%s: MuJoCo RK4 over %.0f s against its own RK4 at %g ms\n", name, T_END, 1e3 * H_REF);
  for (double h = 4e-3; h > 2e-4; h /= 2) {
    if (run(body, h, q, &nq) < 0)
      return -1;
    double e = error(q, ref, nq);
    if (prev > 0.0 && e > 0.0)
      printf("  h %5.2f ms  error %.3e %s  order %.2f\n", 1e3 * h, e, unit, log2(prev / e));
    else
      printf("  h %5.2f ms  error %.3e %s\n", 1e3 * h, e, unit);
    prev = e;
  }
  return 0;
}

int main(int argc, char **argv)
{
  if (argc > 1) {
    fprintf(strcmp(argv[1], "--help") ? stderr : stdout,
            "usage: bench-rk4order\nThe observed order of MuJoCo's RK4 on a tumbling free body "
            "and on a slide joint on a spring.\n");
    return strcmp(argv[1], "--help") ? 1 : 0;
  }
  if (table("spin (free body, orientation)", spin_body, "rad") < 0 ||
      table("spring (slide joint, position)", spring_body, "m") < 0)
    return 1;
  return 0;
}
