# paper-tables-2-3: manipulator with the unknown dimensions of its vehicle fitted to
# the paper's Tables 2 and 3.
# It reproduces those tables (the extremes of the composite CG and of the inertia
# about the composite CG over the arm's workspace) as closely as this model allows; check with
#   hexsim massprops scenarios/paper-tables-2-3.yaml --sweep
# Written by
#   hexsim fit-geometry scenarios/manipulator.yaml --out scenarios/paper-tables-2-3.yaml --name paper-tables-2-3 --quiet
# (least squares, each residual weighted and divided by the table's span of that
# figure; RMS 3.62 % of the spans) over the tables file's parameter vector:
#
#   parameter       start     fitted  unit  scenario keys (key = factor x parameter)
#   box_x          3.5000     3.5455     m  airframe.size[0]
#   box_y          2.0000     2.0124     m  airframe.size[1]
#   box_z          1.0000     1.0265     m  airframe.size[2]
#   link1          0.8000     0.1000     m  arm.joints[2].origin[0] arm.bodies[1].pos[0] (x 0.5) arm.bodies[1].size[1] (at its lower bound)
#   link2          0.6500     1.3612     m  arm.bodies[3].pos[0] arm.bodies[2].pos[0] (x 0.5) arm.bodies[2].size[1]
#   mount_x        0.0000    -0.0378     m  arm.joints[0].origin[0]
#   mount_z        0.1000     0.0450     m  arm.joints[0].origin[2]
#
# Every table entry on the 37^3 grid of hexsim massprops --sweep (m, kg m^2):
#
#   entry           ours      table       diff diff/span weight  our pose (deg)
#   X_B max       0.3092     0.2602    +0.0490     +8.5%      1  (0,-10,9)
#   X_B min      -0.3293    -0.3173    -0.0120     -2.1%      1  (0,-170,-9)
#   Y_B max       0.3192     0.0055    +0.3138   +130.0%      0  (90,-10,9)
#   Y_B min      -0.3192    -0.2359    -0.0833    -34.5%      0  (90,-170,-9)
#   Z_B max       0.3582     0.3093    +0.0489     +8.5%      1  (0,-90,0)
#   Z_B min      -0.2546    -0.2683    +0.0137     +2.4%      1  (0,-175,-95)
#   Jxx max      25.1815    25.2100    -0.0285     -0.2%      1  (0,-90,0)
#   Jxx min      10.6985    10.6700    +0.0285     +0.2%      1  (0,-170,-17)
#   Jyy max      43.0201    43.0600    -0.0399     -0.3%      1  (0,-104,0)
#   Jyy min      28.4598    28.4200    +0.0398     +0.3%      1  (90,-170,-17)
#   Jzz max      47.3031    47.3100    -0.0069     -0.1%      1  (0,-170,-9)
#   Jzz min      34.6568    34.6500    +0.0068     +0.1%      1  (0,-81,-9)
#   Jxy max       6.1571     5.8720    +0.2851     +2.4%      1  (310,-170,-9)
#   Jxy min      -6.1571    -6.2400    +0.0829     +0.7%      1  (230,-10,9)
#   Jxz max       7.1052     7.1790    -0.0738     -0.5%      1  (0,-137,0)
#   Jxz min      -6.6223    -7.4500    +0.8277     +5.7%      1  (180,-137,0)
#   Jyz max       6.8638     7.4400    -0.5762     -4.0%      1  (90,-137,0)
#   Jyz min      -6.8638    -7.0200    +0.1562     +1.1%      1  (90,-43,0)
#
# Note: joint theta1 turns fully about an axis parallel to z_B, so the composite CG circles
# that axis and our X_B and Y_B ranges have the same width (here 0.6385 m and 0.6385 m).
# The table's X_B is 0.5775 m wide but its Y_B 0.2414 m: no dimensions match both. Y_B has
# weight 0, X_B weight 1. A Y_B range that stops near zero suggests a sweep of theta1 over
# about half a turn: --weight Y_B=1 --set 'arm.joints[0].limits=[-180,0]' tries that.
#
# What the tables imply, and other readings of them: the comments of scenarios/paper-tables.yaml.
#
# Sequences replace their base's whole, so the lists holding a fitted key are given
# whole below (every other value in them is the base's).
base: manipulator.yaml

name: paper-tables-2-3
description: "manipulator with its dimensions fitted to the paper's Tables 2 and 3"

airframe:
  size: [3.54553, 2.01244, 1.02648]
arm:
  joints:
    - name: theta1
      origin: [-0.0377722, 0, 0.0449843]
      axis: [0, 0, 1]
      limits: [0, 360]
    - name: theta2
      origin: [0, 0, 0.1]
      axis: [0, 1, 0]
      limits: [-175, -5]
    - name: theta3
      origin: [0.1, 0, 0]
      axis: [0, 1, 0]
      limits: [-155, 155]
  bodies:
    - name: joint
      frame: 1
      mass: 0.253
      pos: [0, 0, 0.1]
      shape: sphere
      size: [0.06]
    - name: link1
      frame: 2
      mass: 1.03
      pos: [0.05, 0, 0]
      rot: [0, 90, 0]
      shape: cylinder
      size: [0.03, 0.1]
    - name: link2
      frame: 3
      mass: 0.78
      pos: [0.680575, 0, 0]
      rot: [0, 90, 0]
      shape: cylinder
      size: [0.025, 1.36115]
    - name: load
      frame: 3
      mass: 7.0
      pos: [1.36115, 0, 0]
      shape: sphere
      size: [0.1]
