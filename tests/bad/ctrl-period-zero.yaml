# bad: the controller must run every >= 1 base steps
base: ../../scenarios/manipulator.yaml
controller:
  period: 0
