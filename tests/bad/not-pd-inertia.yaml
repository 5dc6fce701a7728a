# bad: the airframe inertia is symmetric but not positive definite
base: ../../scenarios/paper-table7.yaml
airframe:
  inertia: [[3.8e-4, 5.0e-4, 0], [5.0e-4, 3.8e-4, 0], [0, 0, 7.1e-4]]
