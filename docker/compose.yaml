# hexsim as five containers, one per service, on a user-defined internal network
# whose subnet lies inside the benchmarking range 198.18.0.0/15 (nothing routes
# out of it). Each container has a fixed address and its own Cyclone DDS
# configuration (docker/cyclonedds/), bound to that address, multicast off, the
# other four as unicast peers.
#
#   docker build -f docker/Dockerfile -t hexsim:0.1 .      # from the repository root
#   HEXSIM_RUN_ID=demo docker compose -p hexsim -f docker/compose.yaml up
#   docker compose -p hexsim -f docker/compose.yaml ps -a   # every container's exit status
#   docker compose -p hexsim -f docker/compose.yaml cp logger:/out/demo ./demo
#   docker compose -p hexsim -f docker/compose.yaml down -v
#
# `up` returns once every container has exited (none restarts). Not
# --abort-on-container-exit: the first service to finish would stop the others
# while the logger may still be writing.
#
# With podman (Debian 12's podman-compose ignores ipam and ipv4_address):
#   docker/build-images && HEXSIM_RUN_ID=demo docker/compose-podman -p hexsim up
#
# The clock publishes the scenario (the others need no files), waits for the
# four participants, runs, and every container exits: 0 when the run completed,
# 2 when it was aborted. Settings: HEXSIM_RUN_ID (default compose),
# HEXSIM_SCENARIO (a path inside the image, default the shipped hover-arm),
# HEXSIM_DURATION (simulated s, default 20), HEXSIM_DOMAIN (default 0).
# The logger writes to /out/RUN_ID on the named volume `out` (PROJECT_out).
# docker/compose.secure.yaml, given as a second -f, runs it with DDS Security.
# Give the project a name with `-p hexsim` (the file has no top-level `name:`,
# which docker-compose 1.x refuses).

x-hexsim: &hexsim
  image: hexsim:0.1
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: "no"
  init: true

services:
  clock:
    <<: *hexsim
    command: ["hexsim-clock", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--dds-config", "/etc/hexsim/cyclonedds.xml",
              "--scenario", "${HEXSIM_SCENARIO:-scenarios/hover-arm.yaml}",
              "--set", "run.duration=${HEXSIM_DURATION:-20}"]
    volumes: ["./cyclonedds/clock.xml:/etc/hexsim/cyclonedds.xml:ro"]
    networks: {hexsim: {ipv4_address: 198.18.10.10}}

  plant:
    <<: *hexsim
    command: ["hexsim-plant", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--dds-config", "/etc/hexsim/cyclonedds.xml"]
    volumes: ["./cyclonedds/plant.xml:/etc/hexsim/cyclonedds.xml:ro"]
    networks: {hexsim: {ipv4_address: 198.18.10.11}}

  arm:
    <<: *hexsim
    command: ["hexsim-arm", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--dds-config", "/etc/hexsim/cyclonedds.xml"]
    volumes: ["./cyclonedds/arm.xml:/etc/hexsim/cyclonedds.xml:ro"]
    networks: {hexsim: {ipv4_address: 198.18.10.12}}

  controller:
    <<: *hexsim
    command: ["hexsim-controller-pid", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--dds-config", "/etc/hexsim/cyclonedds.xml"]
    volumes: ["./cyclonedds/controller.xml:/etc/hexsim/cyclonedds.xml:ro"]
    networks: {hexsim: {ipv4_address: 198.18.10.13}}

  logger:
    <<: *hexsim
    command: ["hexsim-logger", "--run-id", "${HEXSIM_RUN_ID:-compose}", "--domain", "${HEXSIM_DOMAIN:-0}",
              "--dds-config", "/etc/hexsim/cyclonedds.xml", "--out", "/out/${HEXSIM_RUN_ID:-compose}"]
    volumes:
      - "./cyclonedds/logger.xml:/etc/hexsim/cyclonedds.xml:ro"
      - "out:/out"
    networks: {hexsim: {ipv4_address: 198.18.10.14}}

networks:
  hexsim:
    driver: bridge
    internal: true
    ipam:
      config:
        - subnet: 198.18.10.0/24
          gateway: 198.18.10.1

volumes:
  out:
