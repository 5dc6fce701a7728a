# The paper's aerial manipulator (section 4, Table 1): a 25 kg airframe with a
# three-joint arm carrying a 7 kg load, 34.063 kg in all. Hovers at 10 m with
# the arm held at the paper's initial pose (theta1 = 0, theta2 = -5,
# theta3 = -155 deg). It is the base of hover-arm.yaml, which moves the arm.
# Units: SI, angles in degrees. Schema: docs/scenario.md.
#
# OUR OWN ESTIMATE, not the paper's: Figure 3's dimensions are not in the
# paper's text, so the geometry below is chosen to give magnitudes like the
# paper's Tables 2 and 3 over the joint workspace (a later issue fits them):
#   airframe: a uniform 3.5 x 2 x 1 m box of 25 kg about O (an inertia-equivalent
#     solid, not the outline; no collision model);
#   arm: joint 1 (theta1, about z_B) on a turret 0.1 m below O, the shoulder
#     (theta2, about y) 0.1 m below that, link 1 0.8 m, link 2 0.65 m, the load
#     at the tip: reach 1.45 m from the shoulder.
# Over the workspace this gives (hexsim massprops --sweep) composite CG
# x, y in about +-0.34 m, z in -0.07..0.39 m, and about the composite CG
# J_xx 10.5..26.2, J_yy 27.7..43.4, J_zz 33.9..45.9, |J_xy| <= 6.0,
# |J_xz|, |J_yz| <= 7.3 kg m^2 (the paper: Tables 2 and 3).
#
# Rotors, also our estimate: six 0.4 m propellers (A = pi R^2) with the
# paper's C_T and C_Q on 1.2 m arms. Hover of the 34.063 kg vehicle needs
# 191.6 rad/s per rotor, 54.7 % of omega_max = 350 rad/s (30 % of the
# maximum thrust): margin for the arm's CG shift, whose lever arm (up to
# 0.34 m) the rotors must balance.
name: manipulator
description: "the paper's Table 1 aerial manipulator (34 kg) hovering at 10 m, arm held at the paper's initial pose"

airframe:
  mass: 25.0                      # kg, Table 1 M_b
  shape: box
  size: [3.5, 2.0, 1.0]           # m, x y z edges (our estimate)

arm:
  joints:
    - name: theta1                # base turn about the body z axis
      origin: [0, 0, 0.1]         # m, in B (FRD: 0.1 m below O)
      axis: [0, 0, 1]
      limits: [0, 360]            # deg, the paper's range
    - name: theta2                # shoulder; -90 deg points the arm straight down
      origin: [0, 0, 0.1]         # m, in frame 1
      axis: [0, 1, 0]
      limits: [-175, -5]          # deg, the paper's range
    - name: theta3                # elbow
      origin: [0.8, 0, 0]         # m, in frame 2: the end of link 1
      axis: [0, 1, 0]
      limits: [-155, 155]         # deg, the paper's range
  bodies:
    - name: joint                 # the shoulder joint housing
      frame: 1
      mass: 0.253                 # kg, Table 1 M_J
      pos: [0, 0, 0.1]            # m, at the shoulder
      shape: sphere
      size: [0.06]                # m, radius
    - name: link1
      frame: 2
      mass: 1.03                  # kg, Table 1 M_l1
      pos: [0.4, 0, 0]            # m, mid-link
      rot: [0, 90, 0]             # deg, the cylinder's axis along the link (x of frame 2)
      shape: cylinder
      size: [0.03, 0.8]           # m, radius, length
    - name: link2
      frame: 3
      mass: 0.78                  # kg, Table 1 M_l2
      pos: [0.325, 0, 0]          # m, mid-link
      rot: [0, 90, 0]             # deg
      shape: cylinder
      size: [0.025, 0.65]         # m, radius, length
    - name: load
      frame: 3
      mass: 7.0                   # kg, Table 1 M_l
      pos: [0.65, 0, 0]           # m, at the tip of link 2
      shape: sphere
      size: [0.1]                 # m, radius

plant:
  gravity: 9.806                  # m/s^2, Table 7
  k_t: 0.3                        # N s/m, linear drag (our estimate for the larger airframe)
  k_r: 0.05                       # N m s/rad (our estimate)
  wind: [0, 0, 0]                 # m/s, NED
  coupling: full                  # the exact equations of docs/model.md §4
  arm_hold: exact                 # mass properties from the joints at every instant the integrator asks for
  rotors:
    geometry:                     # the paper's hexacopter, as in paper-table7.yaml
      - {angle: 0, spin: 1}
      - {angle: 180, spin: -1}
      - {angle: 300, spin: -1}
      - {angle: 120, spin: 1}
      - {angle: 60, spin: -1}
      - {angle: 240, spin: 1}
    arm_length: 1.2               # m (our estimate: 0.4 m between adjacent discs)
    z: -0.5                       # m, rotor plane on the airframe's top face (FRD: above O)
    rho: 1.293                    # kg/m^3, Table 7
    c_t: 0.01458                  # Table 7 C_T
    c_q: 1.037e-3                 # Table 7 C_Q
    disc_area: 0.502655           # m^2, pi R^2
    radius: 0.4                   # m (our estimate)
    omega_min: 0                  # rad/s
    omega_max: 350                # rad/s: hover at 54.7 % (see the header)
    tau_m: 0.05                   # s, motor lag (our estimate for motors of this size)

integrator:
  kind: cvode
  rtol: 1.0e-10                   # tight; CVODE carries on between commands (docs/model.md §5.2)
  atol: 1.0e-12
  max_steps: 10000

run:
  dt: 0.001                       # s
  duration: 10                    # s
  log_every: 10                   # a row every 10 ms
  seed: 1

motion:                           # deg; held at the paper's initial pose
  theta1: 0
  theta2: -5
  theta3: -155

# The paper's four PID loops, ideal form, attitude errors in degrees. Table 5's
# gains are for the 4 kg Table 7 vehicle and do not hold this one; these are our
# own, from pole placement at hover: each loop is a double integrator b/s^2, and
# k_c = 3a^2/b, T_i = 3/a, T_d = 1/a puts the closed loop's three poles at -a.
#   altitude: b = 12 k_T w_hover / M = 0.1023 m/s^2 per rad/s, a = 1 rad/s
#   pitch:    b = 6 k_T w_hover l / J_yy (35 kg m^2) = 3.42 deg/s^2 per rad/s, a = 2.5
#   roll:     b = 9.22 deg/s^2 per rad/s at J_xx = 13 kg m^2 (near the workspace's
#             low end, where the loop gain is highest), a = 2.5; negative: u_r > 0 rolls left
#   yaw:      b = 12 k_Q w_hover / J_zz (40 kg m^2) = 0.142 deg/s^2 per rad/s, a = 1
# A discrete simulation of each loop with the 50 ms motor lag and the 20 Hz
# sample-and-hold gives 20-45 % step overshoot over the workspace's inertia
# range; a = 3 would go unstable at its ends.
controller:
  name: pid
  period: 50                      # base steps: the controller runs at 20 Hz
  attitude_in_degrees: true
  altitude: {kc: 29.3, ti: 3.0, td: 1.0, n_filter: 8, u_min: 0, u_max: 350}    # u_T, rad/s per m
  pitch: {kc: 5.5, ti: 1.2, td: 0.4, n_filter: 8, u_min: -100, u_max: 100}     # u_p, rad/s per deg
  roll: {kc: -2.0, ti: 1.2, td: 0.4, n_filter: 8, u_min: -100, u_max: 100}     # u_r, rad/s per deg
  yaw: {kc: 21.0, ti: 3.0, td: 1.0, n_filter: 8, u_min: -100, u_max: 100}      # u_y, rad/s per deg

references:
  altitude: 10                    # m
  roll: 0                         # deg
  pitch: 0                        # deg
  yaw: 0                          # deg

settling_band:
  altitude: 0.01                  # m
  roll: 0.05                      # deg
  pitch: 0.05                     # deg
  yaw: 0.05                       # deg

initial:
  position: [0, 0, -10]           # m, NED: O 10 m up
  euler: [0, 0, 0]                # deg
  trim: true
