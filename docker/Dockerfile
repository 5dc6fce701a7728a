# hexsim on Debian 12, built from Debian's own packages (scripts/install-deps).
#
# Build from the repository root (the build context is the whole tree):
#   docker build -f docker/Dockerfile -t hexsim:0.1 .
#   podman build -f docker/Dockerfile -t hexsim:0.1 .
# One image serves every service: the command picks hexsim-clock, -plant, -arm,
# -controller-pid or -logger (docker/compose.yaml), or `hexsim run ... --only`.
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8

# the build and run dependencies first, so that a change of the sources
# does not invalidate this layer
COPY scripts/install-deps /opt/hexsim/src/scripts/install-deps
RUN /opt/hexsim/src/scripts/install-deps \
 && rm -rf /var/lib/apt/lists/*

COPY . /opt/hexsim/src
RUN rm -rf /opt/hexsim/src/build* \
 && meson setup /opt/hexsim/build /opt/hexsim/src --buildtype=release --prefix=/usr/local \
 && meson compile -C /opt/hexsim/build \
 && meson install -C /opt/hexsim/build \
 && rm -rf /opt/hexsim/build

# the scenarios and the shipped configurations stay in /opt/hexsim/src;
# the logger writes to /out (a bind mount in docker/compose.yaml, so the
# services run as root inside the container, as the mount's owner on the host)
RUN mkdir -p /out
WORKDIR /opt/hexsim/src

# Cyclone DDS: the unicast discovery and data ports of participant indices
# 0..9 on domain 0 (7400 + 250 d + 10 + 2 i and + 11 + 2 i); docs/deployment.md
EXPOSE 7410-7429/udp

CMD ["hexsim", "--help"]
