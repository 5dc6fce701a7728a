# bad: a typo in a key
base: ../../scenarios/paper-table7.yaml
plant:
  rotors:
    omega_maxx: 900
