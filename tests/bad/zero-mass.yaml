# bad: the airframe has no mass
base: ../../scenarios/paper-table7.yaml
airframe:
  mass: 0
