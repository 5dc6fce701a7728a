# Reproduces the paper's Table 6 ("Stability Response of PID Controllers"), yaw row: a unit
# step of the yaw reference (1 deg at t = 1 s) while hovering at 10 m, on the paper's Table 7
# vehicle with its Table 5 gains, fixed-step RK2 at 0.05 s (paper-table-6.yaml, altitude
# row, describes the setting and the metrics; this file only replaces the references).
# Units: SI, angles in degrees. Schema: docs/scenario.md.
base: paper-table-6.yaml

name: paper-table-6-yaw
description: "Table 6, yaw row: a 1 deg yaw step while hovering at 10 m, Table 7 vehicle, Table 5 gains, RK2 at 0.05 s"

references:
  altitude: 10                    # m, hover held
  yaw:                           # deg: a unit step at t = 1 s
    kind: steps
    points: [[0, 0], [1, 1]]      # [s, deg]
