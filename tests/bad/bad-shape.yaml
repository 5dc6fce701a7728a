# bad: no such shape
base: ../../scenarios/manipulator.yaml
airframe:
  mass: 25.0
  shape: cuboid
  size: [3.5, 2.0, 1.0]
