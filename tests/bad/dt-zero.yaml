# bad: a zero time step
base: ../../scenarios/paper-table7.yaml
run: {dt: 0}
