# bad: a key given twice in one mapping
base: ../../scenarios/paper-table7.yaml
run:
  dt: 0.05
  dt: 0.1
