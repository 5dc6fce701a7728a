# bad: a.yaml -> b.yaml -> a.yaml
base: cycle-b.yaml
name: cycle-a
