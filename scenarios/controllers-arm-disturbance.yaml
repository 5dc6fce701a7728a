# The controller comparison of `hexsim compare` (docs/controllers-comparison.md): the
# manipulator of manipulator.yaml (34 kg, six rotors, CVODE at 1 ms, controllers at 20 Hz)
# flies three phases, the arm's sweep being the disturbance. Units: SI, angles in degrees.
# Schema: docs/scenario.md.
#
#   0 - 5 s    settle: hover at 10 m, the arm held at the sweep's starting pose (theta1 0,
#              theta2 -30, theta3 90 deg: its CG off O), so that the integrators of the
#              controllers without the arm's mass properties have learnt the offset;
#   5 - 25 s   hover at 10 m while the arm sweeps its payload: theta1 a full turn out (and
#              back over the next phase), theta2 and theta3 swinging over the ranges of
#              hover-arm.yaml's sines, each swing a quintic from rest to rest;
#   25 - 45 s  a waypoint track while the arm keeps sweeping: 4 m north and 2 m up, 3 m east,
#              back west and down, back south, 5 s a leg (each leg a quintic, at rest at its
#              ends; the cascade takes its rate and acceleration as feed-forward);
#   45 - 50 s  hover at the start point, the arm at rest again.
#
# "During arm motion" is 5 s to 45 s: every joint starts and ends its motion at rest, at
# 5 s and 45 s, and `hexsim compare` takes its window from the first to the last step at
# which a joint moves (5.001 s to 44.999 s). The paper's four PID loops (controller: pid)
# have no horizontal position loop and ignore the north and east references.
base: manipulator.yaml

name: controllers-arm-disturbance
description: "hover at 10 m while the arm sweeps its payload, then a waypoint track with the arm still sweeping, for comparing controllers"

run:
  duration: 50                    # s

motion:                           # deg; every motion starts at 5 s and ends at 45 s, at rest
  theta1:                         # base: one full turn out in 20 s, back in 20 s
    kind: waypoints
    t0: 5                         # s; the point times count from here
    points: [[0, 0], [20, 360], [40, 0]]   # [s, deg]
  theta2:                         # shoulder: -30 to -150 deg and back, 5 s a swing, 8 swings
    kind: waypoints
    t0: 5
    points: [[0, -30], [5, -150], [10, -30], [15, -150], [20, -30], [25, -150], [30, -30], [35, -150], [40, -30]]
  theta3:                         # elbow: 90 to -90 deg and back, 3.333 s a swing, 12 swings
    kind: waypoints
    t0: 5
    points: [[0, 90], [3.333, -90], [6.667, 90], [10, -90], [13.333, 90], [16.667, -90], [20, 90], [23.333, -90], [26.667, 90], [30, -90], [33.333, 90], [36.667, -90], [40, 90]]

references:
  north:                          # m, O's north position (W, NED)
    kind: waypoints
    points: [[0, 0], [25, 0], [30, 4], [35, 4], [40, 4], [45, 0]]
  east:                           # m
    kind: waypoints
    points: [[0, 0], [25, 0], [30, 0], [35, 3], [40, 0], [45, 0]]
  altitude:                       # m
    kind: waypoints
    points: [[0, 10], [25, 10], [30, 12], [35, 12], [40, 10], [45, 10]]
