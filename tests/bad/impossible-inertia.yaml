# bad: the airframe inertia is positive definite but no rigid body has it: its principal
# moments 1, 1, 3 kg m^2 break the triangle inequality (1 + 1 < 3)
base: ../../scenarios/paper-table7.yaml
airframe:
  inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 3]]
