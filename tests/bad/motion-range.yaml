# bad: theta2's sine (merged into hover-arm's) swings to -190..10 deg, outside -175..-5
base: ../../scenarios/hover-arm.yaml
motion:
  theta2:
    amplitude: 100
