# bad: no such coupling mode
base: ../../scenarios/manipulator.yaml
plant: {coupling: quasistatic}
