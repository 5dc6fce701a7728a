# A harder test of the arm's coupling than hover-arm.yaml: the manipulator with a
# heavier load (12 kg) swung fast on tilted joint axes, and full (non-diagonal)
# inertia matrices for the airframe and two arm bodies, so that every term of the
# coupling (J_c', h_rel, h_rel', the moving CG) is large and none of them lines up
# with the body axes. The elbow and the turret start moving at 0.2 s (the rates of
# their motions jump there: a motion's start seen from the side where it runs).
# Used by the coupling's convergence test and the independent-engine oracle
# (tests/common/sim/test_coupling.c, tests/oracle); hexsim run works too, though
# the paper's PID loops tuned for hover-arm hold this vehicle only loosely.
# Units: SI, angles in degrees. Schema: docs/scenario.md.
base: manipulator.yaml

name: arm-hard
description: "the manipulator with a 12 kg load swung fast on tilted joint axes, full inertia matrices"

airframe:
  mass: 25.0                      # kg
  shape: inertia
  inertia:                        # kg m^2, about O, axes of B: the hover-arm box with products
    - [10.4, 0.6, -0.9]
    - [0.6, 27.6, 0.4]
    - [-0.9, 0.4, 33.6]

arm:
  joints:
    - name: theta1                # turret, its axis tilted 8 deg off z_B
      origin: [0.05, -0.02, 0.1]  # m, in B
      axis: [0.1, 0.08, 1]
      limits: [-180, 180]         # deg
    - name: theta2                # shoulder, axis tilted out of the x-z plane
      origin: [0, 0, 0.1]         # m, in frame 1
      axis: [0.15, 1, -0.1]
      limits: [-175, -5]          # deg
    - name: theta3                # elbow
      origin: [0.8, 0, 0]         # m, in frame 2
      axis: [-0.1, 1, 0.2]
      limits: [-155, 155]         # deg
  bodies:
    - name: joint                 # the shoulder joint housing
      frame: 1
      mass: 0.253                 # kg
      pos: [0, 0, 0.1]            # m
      shape: sphere
      size: [0.06]                # m
    - name: link1
      frame: 2
      mass: 1.6                   # kg
      pos: [0.4, 0.01, -0.02]     # m
      rot: [10, 80, 5]            # deg
      shape: inertia
      inertia:                    # kg m^2, about its CG, in the axes `rot` turns
        - [0.0870, 0.0015, -0.0010]
        - [0.0015, 0.0860, 0.0008]
        - [-0.0010, 0.0008, 0.0060]
    - name: link2
      frame: 3
      mass: 1.1                   # kg
      pos: [0.325, 0, 0.01]       # m
      rot: [0, 90, 0]             # deg
      shape: cylinder
      size: [0.025, 0.65]         # m
    - name: load                  # heavy, off the link's axis, with its own full inertia
      frame: 3
      mass: 12.0                  # kg
      pos: [0.65, 0.03, 0.02]     # m
      rot: [20, -30, 40]          # deg
      shape: inertia
      inertia:                    # kg m^2
        - [0.090, 0.012, -0.008]
        - [0.012, 0.060, 0.005]
        - [-0.008, 0.005, 0.045]

run:
  duration: 10                    # s

motion:                           # deg
  theta1:                         # the turret swings +-60 deg at 0.4 Hz from 0.2 s on
    kind: sine
    t0: 0.2
    offset: 0
    amplitude: 60
    freq: 0.4
  theta2:                         # the shoulder: -150..-30 deg at 0.5 Hz, from rest
    kind: sine
    offset: -90
    amplitude: 60
    freq: 0.5
    phase: 90
  theta3:                         # the elbow: +-100 deg at 0.7 Hz, starting at speed at 0.2 s
    kind: sine
    t0: 0.2
    offset: 20
    amplitude: 100
    freq: 0.7
