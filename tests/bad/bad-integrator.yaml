# bad: no such integrator
base: ../../scenarios/paper-table7.yaml
integrator:
  kind: rk3
