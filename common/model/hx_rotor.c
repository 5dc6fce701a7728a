/* hx_rotor: rotor geometry, thrust and drag torque, and the paper's mixer.
 *
 * docs/model.md §2. Everything is computed from the geometry data in
 * hx_rotor_cfg (angles, spins, arm length, rotor plane), never per rotor by
 * hand, so the same code serves the hexacopter and any other layout.
 */
#include <math.h>
#include <string.h>

#include "hx_rotor.h"

/* thrust per squared speed rho C_T A R^2 (N s^2/rad^2) */
double hx_rotor_kt(const hx_rotor_cfg *cfg)
{
  return cfg->rho * cfg->c_t * cfg->disc_area * cfg->radius * cfg->radius;
}

/* drag torque per squared speed rho C_Q A R^3 (N m s^2/rad^2) */
double hx_rotor_kq(const hx_rotor_cfg *cfg)
{
  return cfg->rho * cfg->c_q * cfg->disc_area * cfg->radius * cfg->radius * cfg->radius;
}

void hx_rotor_prepare(hx_rotor_cfg *cfg)
{
  int n = cfg->n > 0 && cfg->n <= HX_MAX_ROTORS ? cfg->n : 0;
  for (int i = 0; i < n; i++) {
    cfg->trig[i][0] = cos(cfg->angle[i]);
    cfg->trig[i][1] = sin(cfg->angle[i]);
    cfg->trig_angle[i] = cfg->angle[i];
  }
  cfg->trig_n = n;
}

/* 1 if the table was computed from the angles cfg has now (bit for bit) */
static int trig_current(const hx_rotor_cfg *cfg)
{
  return cfg->trig_n > 0 && cfg->trig_n == cfg->n &&
         memcmp(cfg->trig_angle, cfg->angle, sizeof(double) * (size_t)cfg->n) == 0;
}

/* cos and sin of rotor i's angle: from the table where it is current, else computed */
static void rotor_trig(const hx_rotor_cfg *cfg, int current, int i, double cs[2])
{
  if (current) {
    cs[0] = cfg->trig[i][0];
    cs[1] = cfg->trig[i][1];
  } else {
    cs[0] = cos(cfg->angle[i]);
    cs[1] = sin(cfg->angle[i]);
  }
}

/* hub position of rotor i in B (m) */
void hx_rotor_pos(const hx_rotor_cfg *cfg, int i, double pos[3])
{
  double cs[2];
  rotor_trig(cfg, trig_current(cfg), i, cs);
  pos[0] = cfg->arm_length * cs[0];
  pos[1] = cfg->arm_length * cs[1];
  pos[2] = cfg->z;
}

/* rotor speed commands from virtual inputs: the paper's table, row i = (1, cos a_i, sin a_i, s_i) */
void hx_mix(const hx_rotor_cfg *cfg, const double u[4], double *omega)
{
  int current = trig_current(cfg);
  for (int i = 0; i < cfg->n; i++) {
    double cs[2];
    rotor_trig(cfg, current, i, cs);
    omega[i] = u[0] + cs[0] * u[1] + cs[1] * u[2] + cfg->spin[i] * u[3];
  }
}

/* clamp speeds to [omega_min, omega_max] in place; returns how many were clamped */
int hx_rotor_clamp(const hx_rotor_cfg *cfg, double *omega)
{
  int clamped = 0;
  for (int i = 0; i < cfg->n; i++) {
    if (omega[i] < cfg->omega_min) {
      omega[i] = cfg->omega_min;
      clamped++;
    } else if (omega[i] > cfg->omega_max) {
      omega[i] = cfg->omega_max;
      clamped++;
    }
  }
  return clamped;
}

/* total rotor force and moment about c, in B.
 * Each thrust (0, 0, -T_i) acts at the hub, so its moment about c is
 * (r_i - c) x (0, 0, -T_i) = (-(y_i - c_y) T_i, (x_i - c_x) T_i, 0): the
 * lever arms are measured from the moving composite CG, and c_z drops out
 * because every thrust is parallel to z_B. Drag torques add s_i Q_i e_z. */
void hx_rotor_wrench(const hx_rotor_cfg *cfg, const double *omega, const double c[3],
                     double force[3], double moment[3])
{
  double kt = hx_rotor_kt(cfg), kq = hx_rotor_kq(cfg);
  double fz = 0, mx = 0, my = 0, mz = 0;
  int current = trig_current(cfg);
  for (int i = 0; i < cfg->n; i++) {
    double w2 = omega[i] * omega[i];
    double thrust = kt * w2, cs[2];
    rotor_trig(cfg, current, i, cs);
    double x = cfg->arm_length * cs[0] - c[0];
    double y = cfg->arm_length * cs[1] - c[1];
    fz -= thrust;
    mx -= y * thrust;
    my += x * thrust;
    mz += cfg->spin[i] * kq * w2;
  }
  force[0] = 0;
  force[1] = 0;
  force[2] = fz;
  moment[0] = mx;
  moment[1] = my;
  moment[2] = mz;
}
