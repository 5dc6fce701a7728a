# bad: the other half of the cycle
name: cycle-b
base: cycle-a.yaml
