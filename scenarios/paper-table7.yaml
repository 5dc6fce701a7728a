# The paper's own vehicle: Table 7 parameters, Table 5 PID gains, no arm.
# Reproduces the paper's setting (fixed-step Runge-Kutta 2 at 0.05 s, the
# controller at every step) for a hover at 10 m. Units: SI, angles in degrees.
# Schema: docs/scenario.md.
name: paper-table7
description: "the paper's Table 7 hexacopter (4 kg, no arm) with its Table 5 PID gains, hovering at 10 m"

airframe:
  mass: 4.0                       # kg, Table 7 m
  shape: inertia
  inertia: [3.8e-4, 3.8e-4, 7.1e-4] # kg m^2, Table 7 J_x, J_y, J_z (principal, about the CG)

arm:                              # no manipulator on this vehicle
  joints: []
  bodies: []

plant:
  gravity: 9.806                  # m/s^2, Table 7 g
  k_t: 4.8e-3                     # N s/m, Table 7 translational drag
  k_r: 6.4e-5                     # N m s/rad, Table 7 rotational drag
  wind: [0, 0, 0]                 # m/s, NED; the paper flies in still air
  coupling: full                  # no arm, so every coupling mode is the same
  rotors:
    # hexacopter geometry of the paper's mixer (docs/model.md §2): angle from
    # +x_B toward +y_B, spin +1 = drag torque along +z_B
    geometry:
      - {angle: 0, spin: 1}
      - {angle: 180, spin: -1}
      - {angle: 300, spin: -1}
      - {angle: 120, spin: 1}
      - {angle: 60, spin: -1}
      - {angle: 240, spin: 1}
    arm_length: 0.5               # m, Table 7 l
    z: 0.0                        # m, rotor plane at the CG (the paper gives no offset)
    rho: 1.293                    # kg/m^3, Table 7
    c_t: 0.01458                  # Table 7 C_T
    c_q: 1.037e-3                 # Table 7 C_Q
    disc_area: 0.071              # m^2, Table 7 A
    radius: 0.15                  # m, Table 7 R
    # The paper gives no speed limits. Our estimate: 0..1000 rad/s, so the hover
    # speed (466 rad/s with these coefficients) sits at 47 % of the maximum.
    omega_min: 0                  # rad/s
    omega_max: 1000               # rad/s
    tau_m: 0                      # s, no motor lag in the paper

integrator:
  kind: rk2                       # the paper: "Runge-Kutta 2 method with a fixed step of 0.05 sec"
  substeps: 1

run:
  dt: 0.05                        # s
  duration: 40                    # s, long enough for Table 6's 22.5 s altitude response time
  log_every: 1

# no joints, so no joint motion

controller:
  name: pid
  period: 1                       # the PIDs run at every 0.05 s step, as in the paper
  attitude_in_degrees: true       # Table 5's attitude gains act on errors in degrees (docs/model.md §6)
  # Table 5: k_c, T_i (s), T_d (s). The paper gives no derivative filter and no
  # output limits: unfiltered derivative, unlimited outputs (the rotor clamp is the only limit).
  altitude: {kc: 24.19, ti: 0.08299, td: 0.01328}     # u_T, rad/s per m
  pitch: {kc: 0.001, ti: 6.1, td: 0.1}                # u_p, rad/s per deg
  roll: {kc: -0.00103, ti: 6.3, td: 0.04073}          # u_r, rad/s per deg
  yaw: {kc: 0.006, ti: 20, td: 0.4}                   # u_y, rad/s per deg

references:
  altitude: 10                    # m, hover at 10 m
  roll: 0                         # deg
  pitch: 0                        # deg
  yaw: 0                          # deg

settling_band:                    # absolute 2 %-settling half-bands for zero steps
  altitude: 0.01                  # m
  roll: 0.05                      # deg
  pitch: 0.05                     # deg
  yaw: 0.05                       # deg

initial:
  position: [0, 0, -10]           # m, NED: 10 m up
  euler: [0, 0, 0]                # deg, roll, pitch, yaw
  trim: true                      # start at the hover trim, integrators preloaded
