/* hx_integ: one interface over the plant's integrators.
 *
 * The ODE is hx_dyn_deriv, x' = f(t, x; u), with the rotor commands held over
 * each macro step [t0, t0 + dt] (docs/model.md §5) and, under the exact arm
 * hold, the arm's mass properties evaluated at each right-hand side's own time
 * (through a cache of a few evaluations: RK4's two mid-point stages share
 * one, a step's end is mostly the next step's start, and hx_integ_prefetch
 * evaluates a step's stages ahead, which the plant does while it waits for the
 * step's command, so that the step on the critical path reads them).
 *
 * CVODE runs the variable-order Adams-Moulton method with fixed-point
 * (functional) iteration, not BDF with Newton, because the plant is not
 * stiff: its fastest modes (the motor lag 1/tau_m, tens per second, the
 * rotational drag k_r / J, the attitude dynamics) are slow against a 1 ms
 * macro step, so stability never limits the step and accuracy does.
 * Fixed-point iteration needs no Jacobian (a dense difference-quotient one
 * costs nx more right-hand sides after every re-initialisation) and no linear
 * solver, so no matrix is built or factored. Measured on a tumbling vehicle
 * in 1 ms macro steps, BDF with dense Newton cost 2.4 to 3.2 times as much
 * per macro step (rtol 1e-6 to 1e-10) for no better accuracy.
 *
 * CVODE is re-initialised where the input jumps (a new rotor command; under
 * the zoh and foh arm holds every step, since the held mass properties change
 * there; a jump of the arm's rates), because a multistep method's history
 * would be wrong across the jump; a stop time makes it land on t0 + dt
 * exactly instead of stepping past and interpolating. A restart costs the
 * order (it begins at 1) and a local error of about the tolerance. Where the
 * input goes on smoothly (the same command; under the exact hold a motion
 * whose start is the last step's end) it carries on with its history, which
 * is what lets the tolerance mean something over a run: at rtol 1e-10 on
 * hover-arm, restarting every 1 ms step ends 1.3e-7 m off a fine reference
 * after 10 s, carrying on 2.9e-9 m (tests/common/sim/test_coupling.c). Where
 * it carries on, the commands held for a controller period, it takes about
 * 1.2 internal steps and 1.3 right-hand sides per 1 ms step, against 8 and 16
 * where it restarts at every step (tests/oracle, ORACLE_HOLD).
 *
 * RK2 is Heun's method (the paper's "Runge-Kutta 2, fixed step"), RK4 the
 * classic one; both take `substeps` equal steps per macro step.
 *
 * A failure (a non-finite derivative or state, a CVODE error) is counted and
 * returned and leaves the caller's state untouched.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "hx_integ.h"
#include "hx_math.h"

#define HX_MSG_MAX 256

struct hx_integ {
  hx_integ_cfg cfg;               /* integrator settings (a copy) */
  hx_plant_cfg pcfg;              /* plant configuration (a copy) */
  int nx;                         /* state length */
  hx_integ_stats stats;           /* counters */
  char msg[HX_MSG_MAX];           /* last error, "" if none */

  const hx_plant_input *in;       /* input of the step in progress, read by the CVODE rhs */
  hx_dyn_cache mp_cache;          /* the last mass properties evaluated from the arm's motion */

  SUNContext ctx;                 /* CVODE only: SUNDIALS context */
  N_Vector y;                     /* CVODE only: state vector (nx) */
  void *cvode_mem;                /* CVODE only: integrator memory */
  SUNNonlinearSolver nls;         /* CVODE only: fixed-point solver */
  double h_first;                 /* CVODE only: s, first step to try after a re-init; 0 = CVODE estimates */
  int cv_live;                    /* CVODE only: 1 while its history may carry on into the next step */
  double cv_t;                    /* CVODE only: s, where the last step ended */
  double cv_x[HX_NX_MAX];         /* CVODE only: the state the last step returned */
  hx_plant_input cv_in;           /* CVODE only: the last step's input */

  double xs[HX_NX_MAX];           /* the step's result (RK: the state being advanced) */
  double xt[HX_NX_MAX];           /* RK: stage state */
  double k[4][HX_NX_MAX];         /* RK: stage derivatives */
};

/* printf into a bounded message buffer */
static void set_msg(char *err, size_t errlen, const char *fmt, ...)
{
  if (!err || errlen == 0)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

/* the one check of every SUNDIALS call: opt 0 checks a returned pointer
 * (NULL is a failure), opt 1 a returned flag (< 0 is a failure); 0 if fine */
static int check_retval(const void *returnvalue, const char *funcname, int opt, char *err,
                        size_t errlen)
{
  if (opt == 0 && returnvalue == NULL) {
    set_msg(err, errlen, "%s() failed: returned NULL", funcname);
    return -1;
  }
  if (opt == 1 && *(const int *)returnvalue < 0) {
    set_msg(err, errlen, "%s() failed with flag %d", funcname, *(const int *)returnvalue);
    return -1;
  }
  return 0;
}

/* CVODE's error messages go into the integrator's message, not to stderr */
static void cvode_err_handler(int error_code, const char *module, const char *function, char *msg,
                              void *eh_data)
{
  hx_integ *ig = eh_data;
  set_msg(ig->msg, sizeof(ig->msg), "%s %s (%d): %s", module, function, error_code, msg);
}

/* CVODE right-hand side; a non-finite derivative is a recoverable failure, so CVODE retries smaller */
static int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data)
{
  hx_integ *ig = user_data;
  const hx_massprops *mp = hx_integ_massprops(ig, ig->in, t);
  return hx_dyn_deriv_mp(&ig->pcfg, ig->in, mp, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot))
             == 0 ? 0 : 1;
}

/* create the CVODE objects: context, vector, fixed-point solver, memory (options, solver attached) */
static int cvode_create(hx_integ *ig, char *err, size_t errlen)
{
  int retval;

  retval = SUNContext_Create(NULL, &ig->ctx);
  if (check_retval(&retval, "SUNContext_Create", 1, err, errlen))
    return -1;
  ig->y = N_VNew_Serial(ig->nx, ig->ctx);
  if (check_retval(ig->y, "N_VNew_Serial", 0, err, errlen))
    return -1;
  N_VConst(0.0, ig->y);
  ig->nls = SUNNonlinSol_FixedPoint(ig->y, 0, ig->ctx);
  if (check_retval(ig->nls, "SUNNonlinSol_FixedPoint", 0, err, errlen))
    return -1;
  ig->cvode_mem = CVodeCreate(CV_ADAMS, ig->ctx);
  if (check_retval(ig->cvode_mem, "CVodeCreate", 0, err, errlen))
    return -1;
  retval = CVodeSetErrHandlerFn(ig->cvode_mem, cvode_err_handler, ig);
  if (check_retval(&retval, "CVodeSetErrHandlerFn", 1, err, errlen))
    return -1;
  retval = CVodeInit(ig->cvode_mem, cvode_rhs, 0.0, ig->y);
  if (check_retval(&retval, "CVodeInit", 1, err, errlen))
    return -1;
  retval = CVodeSetUserData(ig->cvode_mem, ig);
  if (check_retval(&retval, "CVodeSetUserData", 1, err, errlen))
    return -1;
  retval = CVodeSStolerances(ig->cvode_mem, ig->cfg.rtol, ig->cfg.atol);
  if (check_retval(&retval, "CVodeSStolerances", 1, err, errlen))
    return -1;
  retval = CVodeSetMaxNumSteps(ig->cvode_mem, ig->cfg.max_steps > 0 ? ig->cfg.max_steps : 500);
  if (check_retval(&retval, "CVodeSetMaxNumSteps", 1, err, errlen))
    return -1;
  retval = CVodeSetNonlinearSolver(ig->cvode_mem, ig->nls);
  if (check_retval(&retval, "CVodeSetNonlinearSolver", 1, err, errlen))
    return -1;
  return 0;
}

/* create an integrator for states of length nx; on failure returns NULL with a message in err */
hx_integ *hx_integ_create(const hx_integ_cfg *icfg, const hx_plant_cfg *pcfg, int nx, char *err,
                          size_t errlen)
{
  if (nx != hx_dyn_nx(pcfg) || nx > HX_NX_MAX) {
    set_msg(err, errlen, "state length %d does not match the plant (%d)", nx, hx_dyn_nx(pcfg));
    return NULL;
  }
  if (icfg->kind == HX_INTEG_CVODE && !(icfg->rtol > 0 && icfg->atol > 0)) {
    set_msg(err, errlen, "cvode needs rtol > 0 and atol > 0 (got %g, %g)", icfg->rtol, icfg->atol);
    return NULL;
  }
  if (icfg->kind != HX_INTEG_CVODE && icfg->kind != HX_INTEG_RK2 && icfg->kind != HX_INTEG_RK4) {
    set_msg(err, errlen, "unknown integrator kind %d", (int)icfg->kind);
    return NULL;
  }
  if (icfg->kind != HX_INTEG_CVODE && icfg->substeps < 1) {
    set_msg(err, errlen, "%s needs substeps >= 1 (got %d)", hx_integ_name(icfg->kind),
            icfg->substeps);
    return NULL;
  }

  hx_integ *ig = calloc(1, sizeof(*ig));
  if (!ig) {
    set_msg(err, errlen, "out of memory");
    return NULL;
  }
  ig->cfg = *icfg;
  ig->pcfg = *pcfg;
  ig->nx = nx;
  if (icfg->kind == HX_INTEG_CVODE && cvode_create(ig, err, errlen) != 0) {
    hx_integ_destroy(ig);
    return NULL;
  }
  return ig;
}

/* add CVODE's steps and right-hand sides since its counters read nst0 and nfe0 to the stats
 * (a re-initialisation sets them to 0) */
static void cvode_count(hx_integ *ig, long nst0, long nfe0)
{
  long nst = 0, nfe = 0;
  CVodeGetNumSteps(ig->cvode_mem, &nst);
  CVodeGetNumRhsEvals(ig->cvode_mem, &nfe);
  ig->stats.internal_steps += nst - nst0;
  ig->stats.rhs_evals += nfe - nfe0;
}

/* CVODE over [t0, t0 + dt] from x into xs, first trying the step h0 (0: CVODE estimates it) */
static int cvode_try(hx_integ *ig, double t0, double dt, const double *x, double h0)
{
  double *y = N_VGetArrayPointer(ig->y), tout = t0 + dt;
  sunrealtype tret = t0;
  int retval;

  memcpy(y, x, sizeof(double) * ig->nx);
  retval = CVodeReInit(ig->cvode_mem, t0, ig->y);
  if (check_retval(&retval, "CVodeReInit", 1, ig->msg, sizeof(ig->msg)))
    return -1;
  ig->stats.reinits++;
  retval = CVodeSetStopTime(ig->cvode_mem, tout);
  if (check_retval(&retval, "CVodeSetStopTime", 1, ig->msg, sizeof(ig->msg)))
    return -1;
  retval = CVodeSetInitStep(ig->cvode_mem, fmin(h0, dt));
  if (check_retval(&retval, "CVodeSetInitStep", 1, ig->msg, sizeof(ig->msg)))
    return -1;

  retval = CVode(ig->cvode_mem, tout, ig->y, &tret, CV_ONE_STEP);
  if (retval >= 0) {
    sunrealtype h_last = 0, h_next = 0;
    CVodeGetLastStep(ig->cvode_mem, &h_last);
    CVodeGetCurrentStep(ig->cvode_mem, &h_next);
    /* h_next may have been cut to land on tout; the step just taken is a floor then */
    ig->h_first = fmax(h_last, h_next);
    if (tret < tout)
      retval = CVode(ig->cvode_mem, tout, ig->y, &tret, CV_NORMAL);
  }
  cvode_count(ig, 0, 0);
  if (retval < 0) {
    ig->h_first = 0;
    /* the error handler has already written CVODE's own message */
    if (!ig->msg[0])
      set_msg(ig->msg, sizeof(ig->msg), "CVode() failed with flag %d", retval);
    return -1;
  }
  memcpy(ig->xs, y, sizeof(double) * ig->nx);
  return 0;
}

/* CVODE over one macro step: re-initialise, stop exactly at the end.
 * After a re-initialisation CVODE restarts at order 1 and by default guesses
 * its first step anew, conservatively (its estimate is often 1e-3 of what
 * works) and at the price of extra right-hand sides. So the first step is
 * taken alone, and the step CVODE's controller then proposes (still order 1)
 * becomes the next macro step's first try: the state moves little in 1 ms, so
 * the guess carries over, and a wrong one costs an error-test retry. Should a
 * step still fail from that guess, it is retried once with CVODE's own. */
static int cvode_restart(hx_integ *ig, double t0, double dt, const double *x)
{
  double h0 = ig->h_first;
  if (cvode_try(ig, t0, dt, x, h0) == 0)
    return 0;
  if (h0 > 0) {
    ig->msg[0] = '\0';
    return cvode_try(ig, t0, dt, x, 0.0);
  }
  return -1;
}

/* 1 if the right-hand side of step `in` from t0 continues the last step's smoothly, so that
 * CVODE's history stays valid: it starts where the last one ended, from the state it returned,
 * with the same rotor commands and held mass properties and, under the exact hold, a motion
 * whose start is the last one's end (angle, rate and acceleration) */
static int cvode_continues(const hx_integ *ig, const hx_plant_input *in, double t0, double dt,
                           const double *x)
{
  const hx_plant_input *p = &ig->cv_in;
  const hx_arm_motion *a = &p->motion, *b = &in->motion;
  size_t nj = sizeof(a->q0);
  /* the caller's t0 = k dt and the last step's t0 + dt differ by round-off */
  if (!ig->cv_live || !(fabs(t0 - ig->cv_t) <= 1e-6 * dt) ||
      memcmp(x, ig->cv_x, sizeof(double) * ig->nx) != 0 ||
      memcmp(in->omega_cmd, p->omega_cmd, sizeof(in->omega_cmd)) != 0 ||
      memcmp(in->f_ext, p->f_ext, sizeof(in->f_ext)) != 0 ||
      memcmp(in->m_ext, p->m_ext, sizeof(in->m_ext)) != 0 || in->arm != p->arm)
    return 0;
  /* a first-order hold restarts its extrapolation at every step: a jump */
  if (ig->pcfg.arm_hold == HX_HOLD_FOH)
    return 0;
  if (ig->pcfg.arm_hold != HX_HOLD_EXACT || !in->arm)
    return memcmp(&in->mp, &p->mp, sizeof(in->mp)) == 0;
  return memcmp(b->q0, a->q1, nj) == 0 && memcmp(b->qd0, a->qd1, nj) == 0 &&
         memcmp(b->qdd0, a->qdd1, nj) == 0;
}

/* CVODE on from where the last step ended, its history kept, to t0 + dt exactly */
static int cvode_carry_on(hx_integ *ig, double t0, double dt)
{
  double tout = t0 + dt;
  sunrealtype tret = t0;
  long nst0 = 0, nfe0 = 0;
  int retval = CVodeSetStopTime(ig->cvode_mem, tout);
  if (check_retval(&retval, "CVodeSetStopTime", 1, ig->msg, sizeof(ig->msg)))
    return -1;
  CVodeGetNumSteps(ig->cvode_mem, &nst0);
  CVodeGetNumRhsEvals(ig->cvode_mem, &nfe0);
  retval = CVode(ig->cvode_mem, tout, ig->y, &tret, CV_NORMAL);
  cvode_count(ig, nst0, nfe0);
  if (retval < 0)
    return -1;
  memcpy(ig->xs, N_VGetArrayPointer(ig->y), sizeof(double) * ig->nx);
  return 0;
}

/* CVODE over one macro step: on from the last step where its right-hand side goes on smoothly
 * (the same commands; under the exact hold the arm's motion is continuous across the step
 * boundary), so that a multistep method keeps its order and step size instead of restarting at
 * order 1 with a local error of about the tolerance at every step; re-initialised where the
 * input jumps. A step carried on that fails is retried from a re-initialisation. */
static int cvode_step(hx_integ *ig, const hx_plant_input *in, double t0, double dt,
                      const double *x)
{
  int rc = -1;
  if (cvode_continues(ig, in, t0, dt, x)) {
    rc = cvode_carry_on(ig, t0, dt);
    if (rc != 0)
      ig->msg[0] = '\0';
  }
  if (rc != 0)
    rc = cvode_restart(ig, t0, dt, x);
  ig->cv_live = rc == 0;
  ig->cv_in = *in;
  ig->cv_t = t0 + dt;
  return rc;
}

/* res = a + s * b over n entries */
static void axpy(double *res, const double *a, const double *b, double s, int n)
{
  for (int i = 0; i < n; i++)
    res[i] = a[i] + s * b[i];
}

/* one right-hand side for the fixed-step methods, counted; -1 if not finite */
static int rk_rhs(hx_integ *ig, const hx_plant_input *in, double t, const double *x, double *xdot)
{
  ig->stats.rhs_evals++;
  const hx_massprops *mp = hx_integ_massprops(ig, in, t);
  if (hx_dyn_deriv_mp(&ig->pcfg, in, mp, t, x, xdot) != 0) {
    set_msg(ig->msg, sizeof(ig->msg), "non-finite derivative at t = %.9g s", t);
    return -1;
  }
  return 0;
}

/* the times of sub-step s of h (s) from t0: its start, mid-point and end. From the step index,
 * so that round-off does not accumulate over sub-steps, and the one expression of them both
 * the step and hx_integ_prefetch use, so that the times (and the cache's keys) agree */
static void rk_times(double t0, double h, int s, double times[3])
{
  double t = t0 + s * h;
  times[0] = t;
  times[1] = t + 0.5 * h;
  times[2] = t + h;
}

/* Heun RK2 or classic RK4 over [t0, t0 + dt] in `substeps` equal steps, from x into xs */
static int rk_step(hx_integ *ig, const hx_plant_input *in, double t0, double dt, const double *x)
{
  int n = ig->nx, ns = ig->cfg.substeps;
  double h = dt / ns, *xs = ig->xs, *xt = ig->xt;
  double *k1 = ig->k[0], *k2 = ig->k[1], *k3 = ig->k[2], *k4 = ig->k[3];

  memcpy(xs, x, sizeof(double) * n);
  ig->stats.internal_steps += ns;
  for (int s = 0; s < ns; s++) {
    double t[3];
    rk_times(t0, h, s, t);
    if (ig->cfg.kind == HX_INTEG_RK2) {
      if (rk_rhs(ig, in, t[0], xs, k1))
        return -1;
      axpy(xt, xs, k1, h, n);
      if (rk_rhs(ig, in, t[2], xt, k2))
        return -1;
      for (int i = 0; i < n; i++)
        xs[i] += 0.5 * h * (k1[i] + k2[i]);
    } else {
      if (rk_rhs(ig, in, t[0], xs, k1))
        return -1;
      axpy(xt, xs, k1, 0.5 * h, n);
      if (rk_rhs(ig, in, t[1], xt, k2))
        return -1;
      axpy(xt, xs, k2, 0.5 * h, n);
      if (rk_rhs(ig, in, t[1], xt, k3))
        return -1;
      axpy(xt, xs, k3, h, n);
      if (rk_rhs(ig, in, t[2], xt, k4))
        return -1;
      for (int i = 0; i < n; i++)
        xs[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
  }
  return 0;
}

const hx_massprops *hx_integ_massprops(hx_integ *ig, const hx_plant_input *in, double t)
{
  const hx_massprops *mp = hx_dyn_massprops_cached(&ig->pcfg, in, t, &ig->mp_cache);
  ig->stats.arm_evals = (long)ig->mp_cache.evals;
  return mp;
}

void hx_integ_prefetch(hx_integ *ig, const hx_plant_input *in, double t0, double dt)
{
  double t[3];
  /* one sub-step: its start (mostly the last step's end, in the cache already; not always to
   * the bit), mid-point and end fit the cache's slots beside the last step's; more sub-steps
   * would push out what they are evaluated for */
  if (ig->cfg.kind == HX_INTEG_CVODE || ig->cfg.substeps != 1 || !(dt > 0))
    return;
  rk_times(t0, dt, 0, t);
  hx_integ_massprops(ig, in, t[0]);
  if (ig->cfg.kind == HX_INTEG_RK4)
    hx_integ_massprops(ig, in, t[1]);
  hx_integ_massprops(ig, in, t[2]);
}

/* advance x (nx) from t0 to t0 + dt under the held input; returns 0, or < 0 on failure (x untouched) */
int hx_integ_step(hx_integ *ig, const hx_plant_input *in, double t0, double dt, double *x)
{
  int rc;

  ig->stats.macro_steps++;
  ig->msg[0] = '\0';
  ig->in = in;
  if (!(dt > 0) || !isfinite(t0)) {
    set_msg(ig->msg, sizeof(ig->msg), "bad macro step t0 = %g s, dt = %g s", t0, dt);
    rc = -1;
  } else if (ig->cfg.kind == HX_INTEG_CVODE) {
    rc = cvode_step(ig, in, t0, dt, x);
  } else {
    rc = rk_step(ig, in, t0, dt, x);
  }
  ig->in = NULL;

  if (rc == 0) {
    for (int i = 0; i < ig->nx; i++) {
      if (!isfinite(ig->xs[i])) {
        set_msg(ig->msg, sizeof(ig->msg), "non-finite state x[%d] at t = %.9g s", i, t0 + dt);
        rc = -2;
        break;
      }
    }
  }
  if (rc == 0) {
    double qn = hx_q_normalize(ig->xs + 6);
    if (!(qn > 0)) {
      set_msg(ig->msg, sizeof(ig->msg), "degenerate quaternion at t = %.9g s", t0 + dt);
      rc = -2;
    } else if (fabs(1.0 - qn) > ig->stats.max_qnorm_err) {
      ig->stats.max_qnorm_err = fabs(1.0 - qn);
    }
  }
  if (rc != 0) {
    ig->stats.failures++;
    ig->cv_live = 0;
    return rc;
  }
  memcpy(x, ig->xs, sizeof(double) * ig->nx);
  memcpy(ig->cv_x, ig->xs, sizeof(double) * ig->nx);
  ig->msg[0] = '\0';
  return 0;
}

/* the counters so far */
const hx_integ_stats *hx_integ_get_stats(const hx_integ *ig)
{
  return &ig->stats;
}

/* what the last failed step reported ("" after a successful one) */
const char *hx_integ_last_error(const hx_integ *ig)
{
  return ig->msg;
}

/* name of an integrator kind ("cvode", "rk2", "rk4") */
const char *hx_integ_name(hx_integ_kind kind)
{
  switch (kind) {
  case HX_INTEG_CVODE: return "cvode";
  case HX_INTEG_RK2: return "rk2";
  case HX_INTEG_RK4: return "rk4";
  }
  return "unknown";
}

/* free everything the integrator holds, in reverse order of creation */
void hx_integ_destroy(hx_integ *ig)
{
  if (!ig)
    return;
  if (ig->cvode_mem)
    CVodeFree(&ig->cvode_mem);
  if (ig->nls)
    SUNNonlinSolFree(ig->nls);
  if (ig->y)
    N_VDestroy(ig->y);
  if (ig->ctx)
    SUNContext_Free(&ig->ctx);
  free(ig);
}
