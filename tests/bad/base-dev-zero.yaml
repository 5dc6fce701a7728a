# bad: a base that is not a regular file (it would be read until memory runs out)
base: /dev/zero
