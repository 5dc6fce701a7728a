# Benchmark scenario of tests/bench/lockstep: the default scenario (20 s at
# dt = 1 ms = 20,000 steps) with the controller at every base step (1 kHz), so
# that every step has the full plant -> controller -> plant exchange on its
# critical path. Units: SI, angles in degrees (docs/scenario.md).
base: ../../scenarios/hover-arm.yaml

name: bench-lockstep
description: "hover-arm with the controller at every base step: 20,000 lock-step steps"

run:
  duration: 20                    # s: 20,000 steps of 1 ms

controller:
  period: 1                       # base steps: the controller answers every state
