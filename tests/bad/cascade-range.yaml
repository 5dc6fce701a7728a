# bad: a cascade gain out of range
base: ../../scenarios/hover-arm.yaml
cascade:
  tilt_max: -10
