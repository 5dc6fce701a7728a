/* hx_alloc: control allocation, from a wanted wrench to rotor thrusts and speeds.
 *
 * The wrench is w = (T, M_x, M_y, M_z): T the collective thrust (N, along -z_B,
 * so positive holds the vehicle up) and M the moment (N m, B) about a chosen
 * point p of B: O for a controller that knows nothing of the arm, the composite
 * CG c for one that does. With rotor i at r_i (hx_rotor_pos), thrust T_i and
 * drag torque Q_i = (k_Q / k_T) T_i, the effectiveness matrix E (4 x n) is
 *   row 0:  1                      (collective)
 *   row 1: -(y_i - p_y)            (M_x of (0, 0, -T_i) at r_i about p)
 *   row 2:  (x_i - p_x)            (M_y)
 *   row 3:  s_i k_Q / k_T          (M_z)
 * built from the geometry data of hx_rotor_cfg, and the allocation is its
 * least-norm right inverse P = E^T (E E^T)^-1 (n x 4): T = P w reproduces w
 * exactly while the thrusts stay within [k_T w_min^2, k_T w_max^2].
 *
 * When they do not, the wrench is given up in priority order (as PX4's
 * allocator desaturates): roll/pitch moments are kept by shifting the
 * collective first (along P e_0, which adds no moment); only if no shift fits
 * are they scaled down together; the yaw moment is then scaled to fit; a last
 * clamp catches what cannot fit at all (a collective beyond the rotors). Every
 * axis given up is reported as saturated in the direction it was short of, so
 * that integrators can be frozen in that direction.
 */
#ifndef HX_ALLOC_H
#define HX_ALLOC_H

#include "hx_rotor.h"

enum { HX_AX_THRUST = 0, HX_AX_MX, HX_AX_MY, HX_AX_MZ, HX_NAX };

typedef struct {
  int n;                               /* number of rotors */
  double point[3];                     /* m, point of B the moments are about */
  double eff[HX_NAX][HX_MAX_ROTORS];   /* effectiveness E: wrench (N, N m) per rotor thrust (N) */
  double pinv[HX_MAX_ROTORS][HX_NAX];  /* least-norm inverse P: rotor thrust (N) per wrench unit */
  double kt;                           /* N s^2/rad^2, thrust per squared speed */
  double t_min;                        /* N, lowest thrust of one rotor, k_T w_min^2 */
  double t_max;                        /* N, highest thrust of one rotor, k_T w_max^2 */
  double w_min;                        /* rad/s, lowest rotor speed */
  double w_max;                        /* rad/s, highest rotor speed */
} hx_alloc;

/* What one allocation gave. */
typedef struct {
  double thrust[HX_MAX_ROTORS];  /* N, rotor thrusts, within [t_min, t_max] */
  double omega[HX_MAX_ROTORS];   /* rad/s, rotor speed commands sqrt(T_i / k_T), within the limits */
  double achieved[HX_NAX];       /* wrench the thrusts produce (N, N m about point) */
  int sat_pos[HX_NAX];           /* 1: the axis got less than it asked for in its + direction */
  int sat_neg[HX_NAX];           /* 1: the same in its - direction */
  double scale_rp;               /* fraction of the roll/pitch moment kept, 0..1 */
  double scale_yaw;              /* fraction of the yaw moment kept, 0..1 */
  double shift;                  /* N, collective added to make room for the roll/pitch moment */
  int clamped;                   /* rotors clamped by the last resort */
} hx_alloc_result;

/* build the effectiveness and its inverse for moments about `point` (m, B; NULL = O);
 * returns 0, or -1 if the geometry cannot produce every axis (rank < 4) or k_T <= 0 */
int hx_alloc_build(hx_alloc *al, const hx_rotor_cfg *rc, const double point[3]);

/* allocate the wrench w = (T N, M_x, M_y, M_z N m about al->point); non-finite entries count as 0 */
void hx_alloc_solve(const hx_alloc *al, const double w[HX_NAX], hx_alloc_result *res);

/* wrench (N, N m about al->point) that rotor thrusts thrust (N, n) produce */
void hx_alloc_wrench(const hx_alloc *al, const double *thrust, double w[HX_NAX]);

/* largest moment (N m, > 0) about `axis` (HX_AX_MX..MZ), in direction sign (+1, -1), that fits
 * on top of a collective T (N) with no desaturation; 0 if T alone does not fit */
double hx_alloc_max_moment(const hx_alloc *al, double collective, int axis, int sign);

/* least-squares virtual inputs u = (u_T, u_p, u_r, u_y) (rad/s) of the paper's mixer (hx_mix)
 * for rotor speeds omega (rad/s, n): exact when omega is in the mixer's range */
void hx_alloc_virtual(const hx_rotor_cfg *rc, const double *omega, double u[4]);


#endif
