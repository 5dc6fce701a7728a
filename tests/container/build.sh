#!/usr/bin/env bash
# docker/build-images from scratch: the project's image built again without
# podman's layer cache, on the debootstrapped base from podman's store (made
# first when it is not there). Prints the build times and the image's size,
# and checks that the image is multi-stage (no compiler, headers or build tools
# in it), labelled with the current sources' tree, and runs every service.
source "$(dirname "$0")/lib.sh"
[ "$(id -u)" -eq 0 ] || mh_skip "the container tests need root (uid $(id -u)): podman's system store and networks"
command -v podman > /dev/null || mh_skip "podman is not installed (scripts/install-deps installs podman, runc, debootstrap)"
image=hexsim:0.1

cat /proc/loadavg | sed 's/^/load average: /'
"$ROOT/docker/build-images" --no-cache > "$TMP/build.log" 2>&1 || fail "docker/build-images --no-cache failed"
sed 's/^/  /' "$TMP/build.log"
[ "$FAILED" -eq 0 ] || finish
"$ROOT/docker/build-images" --if-stale | grep -q reused || fail "the image just built is not labelled with the current sources"

# what the image holds: the programs, not the tools that built them
run() { podman run --rm --network none "$image" "$@"; }
tools=$(run sh -c 'for t in cc gcc meson ninja cmake idlc pkg-config; do command -v $t; done; ls /usr/include 2>/dev/null | head -3')
[ -z "$tools" ] || fail "build tools in the image: $tools"
for s in hexsim hexsim-clock hexsim-plant hexsim-arm hexsim-controller-pid hexsim-logger; do
  run "$s" --help > /dev/null 2>&1 || fail "$s --help does not run in the image"
done
run test -f /opt/hexsim/src/scenarios/hover-arm.yaml || fail "no scenarios/hover-arm.yaml in the image"
run sh -c 'ls /usr/lib/x86_64-linux-gnu/libddsc0debian/libdds_security_auth.so' > /dev/null ||
  fail "no DDS Security plugins in the image"
echo "image $image: $(podman image inspect --format '{{.Size}}' "$image") bytes; layers:"
podman history --format '{{.Size}}\t{{.CreatedBy}}' "$image" | cut -c1-110 | sed 's/^/  /'
finish
