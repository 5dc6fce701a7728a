# bad: the airframe inertia is not symmetric (J_xy != J_yx)
base: ../../scenarios/paper-table7.yaml
airframe:
  inertia:
    - [3.8e-4, 1.0e-4, 0]
    - [0, 3.8e-4, 0]
    - [0, 0, 7.1e-4]
