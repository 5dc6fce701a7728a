# bad: run.dt is not a number
base: ../../scenarios/paper-table7.yaml
run:
  dt: fast
