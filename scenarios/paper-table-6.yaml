# Reproduces the paper's Table 6 ("Stability Response of PID Controllers"), altitude row:
# the unit step of the altitude loop, a 1 m reference step from the hover at 10 m, on the
# paper's Table 7 vehicle with its Table 5 gains, fixed-step RK2 at 0.05 s with the
# controller at every step, as the paper did (paper-table7.yaml is the base).
# The pitch, roll and yaw rows (1 deg steps) are paper-table-6-pitch.yaml, -roll.yaml and
# -yaw.yaml. The paper's Table 6 reads: altitude response time 22.5 s, steady-state error
# -0.0911 m. docs/model.md §6 expects it not to reproduce: Table 5's altitude gains do not
# hold this vehicle (the ideal-form closed loop fails Routh-Hurwitz), and the run shows it.
# The paper gives neither its step time nor its run length: the step comes at t = 1 s (a
# second of hover first) and the run lasts 300 s, long enough for Ziegler-Nichols gains of
# this model (T_u near 29 s for altitude) to settle. Response time is 2 % settling, measured
# from the step, in a band of 2 % of the unit step (0.02 m, 0.02 deg; settling_band below);
# steady-state error is the reference minus the mean of the last 10 % of the
# run (docs/model.md §6). CVODE at 1 kHz: --set integrator.kind=cvode --set run.dt=0.001.
# Units: SI, angles in degrees. Schema: docs/scenario.md.
base: paper-table7.yaml

name: paper-table-6
description: "Table 6, altitude row: a 1 m step from the hover at 10 m, Table 7 vehicle, Table 5 gains, RK2 at 0.05 s"

run:
  duration: 300                   # s

references:
  altitude:                       # m: hover at 10 m, then a unit step to 11 m at t = 1 s
    kind: steps
    points: [[0, 10], [1, 11]]    # [s, m]

settling_band:                    # absolute half-bands: 2 % of the unit steps
  altitude: 0.02                  # m, 2 % of 1 m
  roll: 0.02                      # deg, 2 % of 1 deg
  pitch: 0.02                     # deg
  yaw: 0.02                       # deg
