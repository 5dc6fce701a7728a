/* hx_rotor: rotor geometry, thrust and drag torque, and the paper's mixer.
 *
 * docs/model.md §2. Rotor i sits at angle alpha_i from +x_B toward +y_B,
 * at distance `arm_length` from O, in the plane z_B = `z`. Spin s_i = +1
 * means the rotor's drag torque on the body is along +z_B. Thrust acts
 * along -z_B:
 *   T_i = rho C_T A R^2 w_i^2,   Q_i = rho C_Q A R^3 w_i^2.
 * Mixer: w_i = u_T + cos(alpha_i) u_p + sin(alpha_i) u_r + s_i u_y.
 */
#ifndef HX_ROTOR_H
#define HX_ROTOR_H

#define HX_MAX_ROTORS 8

typedef struct {
  int n;                        /* number of rotors, 3..HX_MAX_ROTORS */
  double angle[HX_MAX_ROTORS];  /* rad, position angle from +x_B toward +y_B */
  int spin[HX_MAX_ROTORS];      /* +1 or -1: sign of the drag torque along z_B */
  double arm_length;            /* m, l: hub distance from O in the x-y plane of B */
  double z;                     /* m, rotor plane height z_B (FRD: negative is above O) */
  double rho;                   /* kg/m^3, air density */
  double c_t;                   /* thrust coefficient C_T, dimensionless */
  double c_q;                   /* torque coefficient C_Q, dimensionless */
  double disc_area;             /* m^2, A, propeller disc area */
  double radius;                /* m, R, propeller radius */
  double omega_min;             /* rad/s, lowest rotor speed */
  double omega_max;             /* rad/s, highest rotor speed */
  double tau_m;                 /* s, first-order motor lag; 0 = speeds follow commands at once */
  /* derived by hx_rotor_prepare, read only while n and angle are still what it was computed
   * from (so a config changed or built by hand afterwards is never misread) */
  int trig_n;                          /* n the table is for; 0: no table */
  double trig_angle[HX_MAX_ROTORS];    /* rad, the angles it is for */
  double trig[HX_MAX_ROTORS][2];       /* cos and sin of each angle */
} hx_rotor_cfg;

/* thrust per squared speed rho C_T A R^2 (N s^2/rad^2) */
double hx_rotor_kt(const hx_rotor_cfg *cfg);
/* drag torque per squared speed rho C_Q A R^3 (N m s^2/rad^2) */
double hx_rotor_kq(const hx_rotor_cfg *cfg);
/* fill the table of cfg's cos and sin of the rotor angles (once, not at every evaluation of
 * the equations or the mixer; results are the same bits either way) */
void hx_rotor_prepare(hx_rotor_cfg *cfg);
/* hub position of rotor i in B (m) */
void hx_rotor_pos(const hx_rotor_cfg *cfg, int i, double pos[3]);
/* rotor speed commands (rad/s, n) from virtual inputs u = (u_T, u_p, u_r, u_y) (rad/s), before clamping */
void hx_mix(const hx_rotor_cfg *cfg, const double u[4], double *omega);
/* clamp speeds to [omega_min, omega_max] in place; returns how many were clamped */
int hx_rotor_clamp(const hx_rotor_cfg *cfg, double *omega);
/* total rotor force (N, B) and moment about point c (N m, B) at rotor speeds omega (rad/s, n) */
void hx_rotor_wrench(const hx_rotor_cfg *cfg, const double *omega, const double c[3],
                     double force[3], double moment[3]);

#endif
