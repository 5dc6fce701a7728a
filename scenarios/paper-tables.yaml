# The paper's Tables 2 and 3: the extremes of the aerial manipulator's composite centre of
# gravity and of its inertia tensor over the arm's workspace (theta1 0..360, theta2 -175..-5,
# theta3 -155..155 deg), as printed; and the parameter vector `hexsim fit-geometry` fits to
# them. Not a scenario: `hexsim fit-geometry SCENARIO --tables scenarios/paper-tables.yaml`
# reads it (it is the default table file for scenarios in this folder).
#
# tables: FIGURE: {max, min, weight}. CG in m (body frame B: x forward, y right, z down, origin
# O at the airframe's own CG); inertia about the composite CG in kg m^2, products as tensor
# elements (J_xy = -sum m x y; the paper does not say which sign it uses, and its product
# ranges are nearly symmetric, so the sign hardly matters). A residual is
# weight * (ours - the paper's) / (the paper's max - min of that figure). weight 0 leaves a
# figure out of the fit (it is still reported).
#
# parameters: the unknown dimensions of Figure 3, each a name, a unit, a range [lo, hi] the fit
# stays in, and the scenario keys it sets (as `--set` takes them) with a factor each: key =
# factor * parameter. The start is the scenario's own value of the first key.
source: "the paper's Tables 2 and 3"

# What the inertia elements are taken about: cg (the composite CG, as hexsim massprops
# prints them) or o (O, the origin of B). The paper computes "the inertia moment of the
# overall aircraft model according to the basic coordinate system XB, YB, ZB" by parallel
# axes, which reads as about O; about O the fit is closer (RMS 2.5 % of the spans against
# 3.6 %; `--inertia-about o`). We keep cg, the project's reading of Table 3.
inertia_about: cg

tables:
  X_B: {max: 0.2602, min: -0.3173}        # Table 2, m
  # Y_B is left out of the fit. With theta1 a full turn about an axis parallel to z_B, the
  # composite CG circles that axis, so its x and y ranges have the same width (the reach of the
  # arm's mass moment, divided by the total mass) about the mount's offset times m_arm / M. The
  # paper's X_B is 0.5775 m wide but its Y_B only 0.2414 m, and Y_B's max is near zero: the
  # arm's CG never went to +y. No geometry of this family gives both columns. A sweep of
  # theta1 over half a turn (the arm on the -y side only, which contradicts the stated
  # 0..360 range) gives Y_B's max (0.007 against 0.0055) but not its min (-0.29 against
  # -0.236), and worsens the products: `--weight Y_B=1 --set 'arm.joints[0].limits=[-180,0]'`.
  Y_B: {max: 0.005475, min: -0.2359, weight: 0}
  # Z_B's range is symmetric about the shoulder, as wide as X_B's: the CG reaches as far above
  # the shoulder as below it and ahead of it, a sphere. With theta2 = -90 pointing down (our
  # scenarios), link 1 never rises above the horizontal, so only link 2 can lift the load and
  # the fit drives link 1 to its lower bound. The paper's theta2 may be measured from the
  # downward vertical (-5 nearly down, -175 nearly up; ours = the paper's - 90 deg): with
  # `--set 'arm.joints[1].limits=[-265,-95]' --set motion.theta2=-95 --inertia-about o` the
  # fit keeps both links (0.22 m and 1.08 m) and reaches RMS 2.2 %.
  Z_B: {max: 0.3093, min: -0.2683}
  Jxx: {max: 25.21, min: 10.67}           # Table 3, kg m^2
  Jyy: {max: 43.06, min: 28.42}
  Jzz: {max: 47.31, min: 34.65}
  Jxy: {max: 5.872, min: -6.24}
  Jxz: {max: 7.179, min: -7.45}
  Jyz: {max: 7.44, min: -7.02}

parameters:
  - name: box_x                           # airframe: a uniform box about O (its inertia only)
    unit: m
    range: [0.1, 8]
    keys: {"airframe.size[0]": 1}
  - name: box_y
    unit: m
    range: [0.1, 8]
    keys: {"airframe.size[1]": 1}
  - name: box_z
    unit: m
    range: [0.1, 8]
    keys: {"airframe.size[2]": 1}
  - name: link1                           # shoulder to elbow; link 1's CG at its middle
    unit: m
    range: [0.1, 3]
    keys: {"arm.joints[2].origin[0]": 1, "arm.bodies[1].pos[0]": 0.5, "arm.bodies[1].size[1]": 1}
  - name: link2                           # elbow to the load's CG; link 2's CG at its middle
    unit: m
    range: [0.1, 3]
    keys: {"arm.bodies[3].pos[0]": 1, "arm.bodies[2].pos[0]": 0.5, "arm.bodies[2].size[1]": 1}
  - name: mount_x                         # joint 1 (theta1) on the airframe, x in B
    unit: m
    range: [-2, 2]
    keys: {"arm.joints[0].origin[0]": 1}
  - name: mount_z                         # joint 1, z in B (FRD: negative is above O); the
    unit: m                               # shoulder stays 0.1 m below it
    range: [-2, 2]
    keys: {"arm.joints[0].origin[2]": 1}
