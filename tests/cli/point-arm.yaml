# A check of `hexsim massprops` by hand: the manipulator's airframe and joints,
# with the whole arm reduced to its 7 kg load as a point mass at the tip.
# At q = (0, -90, 0) deg the load hangs straight down at z = 0.1 + 0.1 + 0.8 + 0.65
# = 1.65 m, so M = 32 kg, c = (0, 0, 7 * 1.65 / 32) m, and about O
# J = box(25 kg; 3.5 x 2 x 1 m) + 7 * 1.65^2 on the x and y axes.
base: ../../scenarios/manipulator.yaml
name: point-arm
arm:
  bodies:
    - name: load
      frame: 3
      mass: 7.0                 # kg
      pos: [0.65, 0, 0]         # m, at the tip of link 2
      shape: point
