# bad: the base file does not exist
base: no-such-file.yaml
