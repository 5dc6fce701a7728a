# Reproduces the paper's Figure 14: the coupling of the hexacopter's variables when the pitch
# input u_p changes while the arm moves. The hover of paper-fig-13-20.yaml (full coupling, the
# arm sweeping its workspace) with a 2 deg pitch reference step at t = 10 s, so the pitch loop
# changes u_p mid-motion; scripts/reproduce-paper compares roll, yaw and altitude after the step
# with the same run without it. Units: SI, angles in degrees. Schema: docs/scenario.md.
base: paper-fig-13-20.yaml

name: paper-fig-14
description: "Figure 14: a 2 deg pitch step (a change of u_p) at t = 10 s while the arm moves"

references:
  pitch:                          # deg
    kind: steps
    points: [[0, 0], [10, 2]]     # [s, deg]
