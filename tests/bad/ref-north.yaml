# bad: a north reference whose waypoint times go back
base: ../../scenarios/hover-arm.yaml
references:
  north:
    kind: waypoints
    points: [[0, 0], [10, 5], [5, 0]]
