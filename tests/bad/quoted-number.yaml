# bad: a quoted number is a string
base: ../../scenarios/paper-table7.yaml
plant:
  gravity: "9.806"
