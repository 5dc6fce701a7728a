# hexsim on Debian 12, in two stages: the first builds the project from
# Debian's packages (scripts/install-deps --build), the second holds only the
# installed programs, the shared libraries they load (their Debian packages,
# found by ldd and dpkg in the first stage), the scenarios and the shipped
# configurations. No compiler, header or build folder reaches the image.
#
# Build from the repository root (the build context is the whole tree):
#   docker build -f docker/Dockerfile -t hexsim:0.1 .
# or, with podman and no registry (a debootstrapped base, the checkout's
# tracked files as the context):
#   docker/build-images
# One image serves every service: the command picks hexsim-clock, -plant, -arm,
# -controller-pid or -logger (docker/compose.yaml), or `hexsim run ... --only`.
ARG BASE=debian:12

FROM ${BASE} AS build
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
# the build dependencies first, so that a change of the sources does not invalidate this layer
COPY scripts/install-deps /opt/hexsim/src/scripts/install-deps
RUN /opt/hexsim/src/scripts/install-deps --build && rm -rf /var/lib/apt/lists/*
COPY . /opt/hexsim/src
# the sources sit at /opt/hexsim/src in both stages (the scenarios); the installed programs find
# their default Cyclone configuration under the prefix (share/hexsim/config)
RUN rm -rf /opt/hexsim/src/build* \
 && meson setup /opt/hexsim/build /opt/hexsim/src --prefix=/usr/local \
 && meson compile -C /opt/hexsim/build -j 2 \
 && DESTDIR=/opt/hexsim/root meson install -C /opt/hexsim/build --quiet \
 && find /opt/hexsim/root -type f -perm -u+x -exec ldd {} + 2>/dev/null \
    | awk '$2 == "=>" && $3 ~ /^\// { n = split($3, p, "/"); print "*/" p[n - 1] "/" p[n] }' | sort -u \
    | xargs -r dpkg -S 2>/dev/null | cut -d: -f1 | sort -u \
    > /opt/hexsim/runtime-packages \
 && echo "runtime packages: $(tr '\n' ' ' < /opt/hexsim/runtime-packages)"
# marks the end of this stage: docker/build-images keeps it as its layer cache
LABEL org.hexsim.stage=build

FROM ${BASE}
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
COPY --from=build /opt/hexsim/runtime-packages /tmp/runtime-packages
# libddsc0debian: Cyclone and its DDS Security plugins (loaded by path, so ldd does not see them)
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libddsc0debian $(cat /tmp/runtime-packages) \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/runtime-packages
COPY --from=build /opt/hexsim/root/usr/local /usr/local
# the services install into libexec/hexsim (hexsim run finds them there); compose starts them by
# name, so they are on PATH too
ENV PATH=/usr/local/libexec/hexsim:$PATH
COPY --from=build /opt/hexsim/src/scenarios /opt/hexsim/src/scenarios
COPY --from=build /opt/hexsim/src/config /opt/hexsim/src/config

# the logger writes to /out (a volume in docker/compose.yaml); the services run
# as root inside the container
RUN mkdir -p /out
WORKDIR /opt/hexsim/src

# Cyclone DDS: the unicast discovery and data ports of participant indices
# 0..9 on domain 0 (7400 + 250 d + 10 + 2 i and + 11 + 2 i); docs/deployment.md
EXPOSE 7410-7429/udp

CMD ["hexsim", "--help"]
