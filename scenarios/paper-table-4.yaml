# paper-table-4: reproduces the paper's Table 4 (errors, %, between the inertia that
# SolidWorks computed and the theoretical, parallel-axis one) at its three poses
#   No.1  (theta1, theta2, theta3) = (0, -5, -31) deg
#   No.2  (theta1, theta2, theta3) = (72, -158, 46.5) deg
#   No.3  (theta1, theta2, theta3) = (216, -107, -62) deg
# on the fitted geometry of paper-tables-2-3.yaml (its base, unchanged). Check with
#   hexsim massprops scenarios/paper-table-4.yaml --q 0,-5,-31 --numeric
#   hexsim massprops scenarios/paper-table-4.yaml --q 72,-158,46.5 --numeric
#   hexsim massprops scenarios/paper-table-4.yaml --q 216,-107,-62 --numeric
# Our stand-in for SolidWorks is a numerical integration (Gauss-Legendre point masses)
# of the same exact solids, so our errors check the analytic composition and are ~0 by
# construction; the paper's come from real CAD solids against a hand calculation.
base: paper-tables-2-3.yaml

name: paper-table-4
description: "the paper's Table 4 poses on the geometry fitted to Tables 2 and 3"
