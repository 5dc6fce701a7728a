# bad: theta3's limits are reversed (the joints list replaces the base's whole)
base: ../../scenarios/manipulator.yaml
arm:
  joints:
    - {name: theta1, origin: [0, 0, 0.1], axis: [0, 0, 1], limits: [0, 360]}
    - {name: theta2, origin: [0, 0, 0.1], axis: [0, 1, 0], limits: [-175, -5]}
    - {name: theta3, origin: [0.8, 0, 0], axis: [0, 1, 0], limits: [155, -155]}
