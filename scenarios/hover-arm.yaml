# The project's default scenario: the manipulator of manipulator.yaml hovers at
# 10 m while the arm sweeps its workspace, under the paper's four PID loops
# (our gains for this 34 kg vehicle, stated in manipulator.yaml; the paper's
# Table 5 gains are for its 4 kg Table 7 vehicle). CVODE at 1 ms, the
# controller at 20 Hz, a log row every 10 ms. Units: SI, angles in degrees.
# Schema: docs/scenario.md.
#
# What to expect (an in-process run of common/ with full coupling): altitude
# within 0.17 m of 10 m and yaw within 1 deg, while roll and pitch lean up to
# about 13 and 8 deg against the moving CG (its lever arm reaches 0.34 m, a
# moment of over 100 N m for the rotors to balance); rotor speeds stay within
# 113..275 rad/s of the 350 rad/s limit. There is no position loop in the
# paper's controller, so the vehicle drifts horizontally (some 30 m in 20 s).
base: manipulator.yaml

name: hover-arm
description: "the manipulator hovering at 10 m while its arm sweeps the workspace (theta1 one full turn, theta2 and theta3 sines)"

run:
  duration: 20                    # s
  log_every: 10                   # base steps per logged row (as in the base)

motion:                           # deg; replaces the base's held pose joint by joint
  theta1:                         # one slow full turn, starting and ending at rest
    kind: waypoints
    points: [[0, 0], [20, 360]]   # [s, deg]
  theta2:                         # the shoulder swings between -150 and -30 deg, 10 s period
    kind: sine
    offset: -90
    amplitude: 60
    freq: 0.1                     # Hz
    phase: 90                     # deg: starts at -30 deg, at rest
  theta3:                         # the elbow swings between -90 and 90 deg, 6.7 s period
    kind: sine
    offset: 0
    amplitude: 90
    freq: 0.15                    # Hz
    phase: 90                     # deg: starts at 90 deg, at rest

controller:
  period: 50                      # base steps: 20 Hz at dt = 1 ms (as in the base)
