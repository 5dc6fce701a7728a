# The deployment of docker/compose.yaml with DDS Security: give this file as a
# second -f. HEXSIM_SECURITY is the absolute path of a set made for the
# containers' addresses:
#
#   hexsim security init "$PWD/sec" --hosts 198.18.10.10,198.18.10.11,198.18.10.12,198.18.10.13,198.18.10.14
#   HEXSIM_SECURITY=$PWD/sec HEXSIM_RUN_ID=demo \
#     docker compose -p hexsim -f docker/compose.yaml -f docker/compose.secure.yaml up
#
# The set is mounted read-only at the same path in every container, since each
# SERVICE.xml names its certificates and keys by absolute paths into the set.
# Each service runs with --secure instead of --dds-config: DIR/SERVICE.xml is its
# Cyclone configuration (docs/security.md). A real deployment gives each host
# only the files its service needs (docs/security.md, "Several hosts").

x-secure: &secure
  volumes: ["${HEXSIM_SECURITY:?set HEXSIM_SECURITY to the set's absolute path}:${HEXSIM_SECURITY}:ro"]

services:
  clock:
    <<: *secure
    command: ["hexsim-clock", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--secure", "${HEXSIM_SECURITY}",
              "--scenario", "${HEXSIM_SCENARIO:-scenarios/hover-arm.yaml}",
              "--set", "run.duration=${HEXSIM_DURATION:-20}"]
  plant:
    <<: *secure
    command: ["hexsim-plant", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--secure", "${HEXSIM_SECURITY}"]
  arm:
    <<: *secure
    command: ["hexsim-arm", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--secure", "${HEXSIM_SECURITY}"]
  controller:
    <<: *secure
    command: ["hexsim-controller-pid", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--secure", "${HEXSIM_SECURITY}"]
  logger:
    <<: *secure
    command: ["hexsim-logger", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--secure", "${HEXSIM_SECURITY}", "--out", "/out/${HEXSIM_RUN_ID:-compose}"]
