# Reproduces the paper's Figures 13 to 20: the hexacopter hovering at 10 m while the robotic
# arm moves (Figure 13, the force and moment disturbances the arm exerts on the airframe;
# Figure 14, the coupling of the attitude variables; Figures 16 to 19, the altitude, pitch,
# roll and yaw responses and their control signals; Figure 20, the X and Y drift). The base is
# hover-arm.yaml (the manipulator, our geometry and gains, CVODE at 1 ms, the controller at
# 20 Hz, the arm sweeping its workspace); the paper's Table 5 gains are for its 4 kg Table 7
# vehicle and do not fit this 34 kg one. The paper gives neither its arm trajectories nor its
# run length, so the figures are compared in kind, not number by number. Run it three times,
# with --set plant.coupling=full, quasi-static and none (docs/model.md §4), to show what the
# arm's coupling terms do. Units: SI, angles in degrees. Schema: docs/scenario.md.
base: hover-arm.yaml

name: paper-fig-13-20
description: "Figures 13-20: the manipulator hovering at 10 m while the arm moves; run with plant.coupling full, quasi-static, none"

plant:
  coupling: full                  # the default run; the others by --set plant.coupling=...
