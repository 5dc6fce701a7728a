# bad: the error lives in the base file (zero-mass.yaml), which the message must name
base: zero-mass.yaml
name: base-error
