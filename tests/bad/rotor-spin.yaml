# bad: a spin must be +1 or -1
base: ../../scenarios/paper-table7.yaml
plant:
  rotors:
    geometry:
      - {angle: 0, spin: 1}
      - {angle: 180, spin: -1}
      - {angle: 300, spin: -1}
      - {angle: 120, spin: 2}
      - {angle: 60, spin: -1}
      - {angle: 240, spin: 1}
