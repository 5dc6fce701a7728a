/* hx_traj: scalar time functions with analytic first and second derivatives,
 * for the arm's joint motions and the controllers' references.
 *
 * Kinds: constant; sine (offset + A sin(2 pi f (t - t0) + phase)); steps
 * (piecewise constant, each change blended by a quintic over `rise` s from its
 * own time on, 0 = an ideal step taking the new value at that time);
 * waypoints (a quintic with zero rate and acceleration at each point, holding
 * the first value before and the last after); bounded random (a deterministic
 * sum of sinusoids drawn from a seed, scaled so that it never leaves [lo, hi]).
 */
#ifndef HX_TRAJ_H
#define HX_TRAJ_H

#define HX_TRAJ_MAX_POINTS 32
#define HX_TRAJ_RANDOM_TERMS 8

typedef enum { HX_TRAJ_CONST = 0, HX_TRAJ_SINE, HX_TRAJ_STEPS, HX_TRAJ_WAYPOINTS, HX_TRAJ_RANDOM } hx_traj_kind;

typedef struct {
  hx_traj_kind kind;          /* which function */
  double t0;                  /* s, motion starts here; the value before is the value at t0;
                               * steps / waypoints: the point times t[] count from t0 */
  double offset;              /* const value; sine mean */
  double amplitude;           /* sine amplitude */
  double freq;                /* Hz, sine frequency; random: highest frequency */
  double phase;               /* rad, sine phase */
  int n;                      /* steps / waypoints: number of points, 1..HX_TRAJ_MAX_POINTS */
  double t[HX_TRAJ_MAX_POINTS]; /* s, times of the points, increasing */
  double v[HX_TRAJ_MAX_POINTS]; /* values at (steps: from) those times */
  double rise;                /* s, steps: blend time of each change; 0 = ideal step */
  double lo;                  /* random: lower bound */
  double hi;                  /* random: upper bound */
  unsigned seed;              /* random: seed of the draw */
  double r_amp[HX_TRAJ_RANDOM_TERMS];   /* random: derived term amplitudes */
  double r_freq[HX_TRAJ_RANDOM_TERMS];  /* random: derived term frequencies, Hz */
  double r_phase[HX_TRAJ_RANDOM_TERMS]; /* random: derived term phases, rad */
} hx_traj;

/* derive the random terms from seed, lo, hi and freq (call once after filling a random trajectory) */
void hx_traj_prepare(hx_traj *tr);

/* value, rate and acceleration at time t, the rates as the motion runs after t (at the start
 * time t0: those of the motion, not of the rest before it); any of the outputs may be NULL */
void hx_traj_eval(const hx_traj *tr, double t, double *v, double *vd, double *vdd);

/* the same with the rates as the motion ran before t (at t0: zero, the rest before it) */
void hx_traj_eval_before(const hx_traj *tr, double t, double *v, double *vd, double *vdd);

/* 1 if hx_traj_eval and hx_traj_eval_before give the same bits at t (everywhere but at t0) */
int hx_traj_sides_agree(const hx_traj *tr, double t);

/* bounds of the value over [t_begin, t_end]: exact for const, sine, waypoints and steps whose
 * blends do not overlap (overlapping blends: the hull of the levels involved, which encloses it);
 * random: the guaranteed bounds mid +- sum |r_amp|, within [lo, hi] */
void hx_traj_bounds(const hx_traj *tr, double t_begin, double t_end, double *lo, double *hi);

/* the same motion run `speed` times as fast (speed > 0): afterwards it gives at t what it gave
 * at speed * t, its rate times speed and its acceleration times speed^2; every kind, the random
 * kind after hx_traj_prepare */
void hx_traj_time_scale(hx_traj *tr, double speed);

/* name of a kind ("const", "sine", "steps", "waypoints", "random") */
const char *hx_traj_kind_name(hx_traj_kind kind);

#endif
