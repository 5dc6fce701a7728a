# bad: no such trajectory kind
base: ../../scenarios/hover-arm.yaml
motion:
  theta1:
    kind: square
    points: [[0, 0], [20, 360]]
