# bad: plant.gravity is missing (a self-contained copy of paper-table7.yaml without it)
name: missing-key
airframe: {mass: 4.0, shape: inertia, inertia: [3.8e-4, 3.8e-4, 7.1e-4]}
arm: {joints: [], bodies: []}
plant:
  k_t: 4.8e-3
  k_r: 6.4e-5
  wind: [0, 0, 0]
  rotors:
    geometry:
      - {angle: 0, spin: 1}
      - {angle: 180, spin: -1}
      - {angle: 300, spin: -1}
      - {angle: 120, spin: 1}
      - {angle: 60, spin: -1}
      - {angle: 240, spin: 1}
    arm_length: 0.5
    z: 0.0
    rho: 1.293
    c_t: 0.01458
    c_q: 1.037e-3
    disc_area: 0.071
    radius: 0.15
    omega_min: 0
    omega_max: 1000
    tau_m: 0
integrator: {kind: rk2}
run: {dt: 0.05, duration: 40, log_every: 1}
controller:
  period: 1
  attitude_in_degrees: true
  altitude: {kc: 24.19, ti: 0.08299, td: 0.01328}
  pitch: {kc: 0.001, ti: 6.1, td: 0.1}
  roll: {kc: -0.00103, ti: 6.3, td: 0.04073}
  yaw: {kc: 0.006, ti: 20, td: 0.4}
references: {altitude: 10, roll: 0, pitch: 0, yaw: 0}
initial: {position: [0, 0, -10], euler: [0, 0, 0]}
