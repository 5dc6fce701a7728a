# bad: not valid YAML (an unclosed flow sequence)
name: syntax
run:
  dt: [0.05, 0.1
  duration: 40
