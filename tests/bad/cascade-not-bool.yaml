# bad: use_massprops takes true or false
base: ../../scenarios/hover-arm.yaml
cascade:
  use_massprops: yes
