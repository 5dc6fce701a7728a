# bad: the logger must write a row every >= 1 steps
base: ../../scenarios/manipulator.yaml
run: {log_every: 0}
