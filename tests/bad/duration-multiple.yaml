# bad: the duration is not a whole number of 0.05 s steps
base: ../../scenarios/paper-table7.yaml
run:
  duration: 40.01
