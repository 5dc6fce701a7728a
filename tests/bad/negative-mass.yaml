# bad: link 2 has a negative mass (the bodies list replaces the base's whole)
base: ../../scenarios/manipulator.yaml
arm:
  bodies:
    - {name: joint, frame: 1, mass: 0.253, pos: [0, 0, 0.1], shape: sphere, size: [0.06]}
    - {name: link1, frame: 2, mass: 1.03, pos: [0.4, 0, 0], rot: [0, 90, 0], shape: cylinder, size: [0.03, 0.8]}
    - {name: link2, frame: 3, mass: -0.78, pos: [0.325, 0, 0], rot: [0, 90, 0], shape: cylinder, size: [0.025, 0.65]}
    - {name: load, frame: 3, mass: 7.0, pos: [0.65, 0, 0], shape: sphere, size: [0.1]}
