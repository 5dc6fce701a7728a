# bad: a cylinder's size is [radius, length]
base: ../../scenarios/paper-table7.yaml
airframe:
  shape: cylinder
  mass: 4.0
  size: [0.2, 0.1, 0.3]
