# bad: the load rides on frame 4, but the arm has 3 joints
base: ../../scenarios/manipulator.yaml
arm:
  bodies:
    - {name: joint, frame: 1, mass: 0.253, pos: [0, 0, 0.1], shape: sphere, size: [0.06]}
    - {name: load, frame: 4, mass: 7.0, pos: [0.65, 0, 0], shape: sphere, size: [0.1]}
