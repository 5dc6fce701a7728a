# bad: a typo in a key of the cascade's section
base: ../../scenarios/hover-arm.yaml
cascade:
  use_massprops: true
  rate_kpp: 5
