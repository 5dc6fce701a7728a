/* hx_pid: the paper's PID in ideal form, and its four-loop controller.
 *
 *   u = k_c [ e + (1/T_i) int e dt + T_d de/dt ]       (the paper's Table 5 form)
 *
 * The derivative acts on the measurement (no kick on a reference step) through
 * a first-order filter of time constant T_d / N. The integrator is frozen in
 * the direction the output is saturated (anti-windup, as PX4's rate
 * controller does), and it can be preloaded so that the first output equals a
 * trim value (bumpless start).
 */
#ifndef HX_PID_H
#define HX_PID_H

typedef struct {
  double kc;         /* proportional gain, output units per error unit */
  double ti;         /* s, integral time; 0 disables the integral */
  double td;         /* s, derivative time; 0 disables the derivative */
  double n_filter;   /* derivative filter ratio N (time constant T_d / N); 0 = unfiltered */
  double u_min;      /* lower output limit, output units */
  double u_max;      /* upper output limit, output units; u_min >= u_max (both 0) = no limits */
} hx_pid_cfg;

typedef struct {
  double integ;      /* integral of the error, error units x s */
  double d_filt;     /* filtered derivative of the measurement, error units / s */
  double prev_meas;  /* measurement at the previous update */
  int started;       /* 0 until the first update */
  int saturated;     /* -1, 0, +1: the last output was clamped low / not / high */
  double bias;       /* output units, constant offset: the trim when no integral can carry it */
} hx_pid_state;

/* zero the state */
void hx_pid_reset(hx_pid_state *st);

/* preload the integral so that the output is u0 at error e0 with no derivative (bumpless start);
 * with T_i = 0 or k_c = 0 the trim goes to st->bias instead */
void hx_pid_preload(const hx_pid_cfg *cfg, hx_pid_state *st, double u0, double e0, double meas);

/* one update with sample period dt (s); returns the clamped output. A non-finite ref or meas
 * leaves the state untouched and returns the held integral + bias output; dt <= 0 or non-finite
 * neither integrates nor differentiates; the output is always finite */
double hx_pid_update(const hx_pid_cfg *cfg, hx_pid_state *st, double ref, double meas, double dt);

/* The four loops: altitude -> u_T, roll -> u_r, pitch -> u_p, yaw -> u_y. */
enum { HX_LOOP_ALT = 0, HX_LOOP_ROLL, HX_LOOP_PITCH, HX_LOOP_YAW, HX_NLOOPS };

typedef struct {
  hx_pid_cfg loop[HX_NLOOPS];  /* gains per loop; altitude error in m, attitude errors in deg or rad */
  int attitude_in_degrees;     /* 1: attitude errors enter the PIDs in degrees (the paper's gains) */
} hx_paperctl_cfg;

typedef struct {
  hx_pid_state loop[HX_NLOOPS]; /* one state per loop */
} hx_paperctl_state;

/* name of a loop ("altitude", "roll", "pitch", "yaw") */
const char *hx_loop_name(int loop);

/* trimmed start: preload every loop so the first command equals u_trim = (u_T, u_p, u_r, u_y), rad/s;
 * ref and meas = (altitude m, roll rad, pitch rad, yaw rad) */
void hx_paperctl_start(const hx_paperctl_cfg *cfg, hx_paperctl_state *st, const double u_trim[4],
                       const double ref[4], const double meas[4]);

/* one update: virtual inputs u = (u_T, u_p, u_r, u_y), rad/s, from references and measurements as above */
void hx_paperctl_update(const hx_paperctl_cfg *cfg, hx_paperctl_state *st, const double ref[4],
                        const double meas[4], double dt, double u[4]);

#endif
