# bad: a motion for a joint the arm does not have
base: ../../scenarios/manipulator.yaml
motion:
  theta4: 0
