# bad: the rotor speed limits are reversed
base: ../../scenarios/paper-table7.yaml
plant:
  rotors:
    omega_min: 500
    omega_max: 400
