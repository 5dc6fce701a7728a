# Shared helpers of the container tests: the deployment of docker/compose.yaml,
# one container per service on its internal network 198.18.10.0/24 (inside
# 198.18.0.0/15), run by podman through docker/compose-podman (Debian 12's
# podman-compose drops the file's subnet and fixed addresses), on the image
# docker/build-images makes (rebuilt only when the checkout's tracked files
# changed; its debootstrapped base reused from podman's store when there).
#
# Each test's project is hxct<pid>: containers hxct<pid>_SERVICE_1, network
# hxct<pid>_hexsim, volume hxct<pid>_out (the logger's output), all labelled
# with the project and removed on exit, whatever happens (trap); those of
# earlier tests whose process is gone are removed first. The tests need root
# and skip (77) only where podman is not installed and cannot be.
#
# Builds on tests/multihost/lib.sh (and so tests/integration/lib.sh): TMP, fail,
# finish, run_id, check_*, now, mh_skip, mh_loopback_run.
source "$(dirname "${BASH_SOURCE[0]}")/../multihost/lib.sh"

CT_PROJECT="hxct$$"
CT_SERVICES=(clock plant arm controller logger)
CT_COMPOSE=("$ROOT/docker/compose-podman" -p "$CT_PROJECT" -f "$ROOT/docker/compose.yaml")
export CONTAINERS_CONF=${CONTAINERS_CONF:-$ROOT/docker/containers.conf}

# remove this test's project (containers, network, volume), then what multihost/lib.sh removes
ct_cleanup() {
  ct_remove_project "$CT_PROJECT"
  mh_cleanup
}
trap ct_cleanup EXIT

# remove every container, network and volume labelled with project $1
ct_remove_project() {
  local label="label=io.podman.compose.project=$1" names
  command -v podman > /dev/null || return 0
  names=$(podman ps -aq --filter "$label" 2>/dev/null)
  [ -z "$names" ] || podman rm -f $names > /dev/null 2>&1
  names=$(podman network ls -q --filter "$label" 2>/dev/null)
  [ -z "$names" ] || podman network rm -f $names > /dev/null 2>&1
  names=$(podman volume ls -q --filter "$label" 2>/dev/null)
  [ -z "$names" ] || podman volume rm -f $names > /dev/null 2>&1
  # the CNI host-local IPAM's state of the project's network, which podman 4.3 leaves
  rm -rf "/var/lib/cni/networks/$1_"*
}

# remove the projects of earlier container tests whose process is gone
ct_remove_stale() {
  local p pid
  for p in $( { podman ps -a --format '{{index .Labels "io.podman.compose.project"}}'
                podman network ls --format '{{index .Labels "io.podman.compose.project"}}'
                podman volume ls --format '{{index .Labels "io.podman.compose.project"}}'
                ls /var/lib/cni/networks | sed -n 's/_hexsim$//p'; } 2>/dev/null |
              grep -E '^hxct[0-9]+$' | sort -u); do
    pid=${p#hxct}
    kill -0 "$pid" 2>/dev/null || ct_remove_project "$p"
  done
}

# what a test needs: root, podman (skip without), no stale projects, and the image
# of the current sources (docker/build-images --if-stale; its output to $TMP/build.log)
ct_setup() {
  [ "$(id -u)" -eq 0 ] || mh_skip "the container tests need root (uid $(id -u)): podman's system store and networks"
  command -v podman > /dev/null || mh_skip "podman is not installed (scripts/install-deps installs podman, runc, debootstrap)"
  ct_remove_stale
  "$ROOT/docker/build-images" --if-stale > "$TMP/build.log" 2>&1 ||
    { cat "$TMP/build.log" >&2; fail "docker/build-images failed"; finish; }
  sed 's/^/  /' "$TMP/build.log"
}

# the addresses of the services, in CT_SERVICES' order, as docker/compose.yaml gives them
ct_addresses() {
  "${CT_COMPOSE[@]}" config | python3 -c '
import json, sys
m = json.load(sys.stdin)
print(",".join(next(iter(m["services"][s]["networks"].values()))["ipv4_address"] for s in sys.argv[1:]))' \
    "${CT_SERVICES[@]}"
}

# the container of service $1
ct_name() {
  echo "${CT_PROJECT}_$1_1"
}

# start the deployment (further arguments: more -f FILE) with run id $1 and
# simulated duration $2 s; fails the test if it cannot be started
ct_up() {
  local id=$1 duration=$2
  shift 2
  HEXSIM_RUN_ID=$id HEXSIM_DURATION=$duration "${CT_COMPOSE[@]}" "$@" up -d > "$TMP/up.log" 2>&1 ||
    { cat "$TMP/up.log" >&2; fail "compose-podman up failed"; finish; }
}

# the logger's output folder of run $1 on the project's volume (as the host sees it)
ct_out() {
  echo "$(podman volume inspect --format '{{.Mountpoint}}' "${CT_PROJECT}_out")/$1"
}

# state ("running", "exited", ...) and exit status of service $1's container
ct_state() {
  podman inspect --format '{{.State.Status}} {{.State.ExitCode}}' "$(ct_name "$1")" 2>/dev/null
}

# wait until every service's container has exited, at most $1 s after $2 (a
# time from `now`); sets CT_END[SERVICE] (s after $2, or "-" if still running)
# and CT_RC[SERVICE]
declare -A CT_END CT_RC
ct_wait_all() {
  local limit=$1 t0=$2 s t st rc left
  for s in "${CT_SERVICES[@]}"; do CT_END[$s]=-; CT_RC[$s]=-; done
  while :; do
    t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }')
    left=0
    for s in "${CT_SERVICES[@]}"; do
      [ "${CT_END[$s]}" = - ] || continue
      read -r st rc < <(ct_state "$s")
      if [ "$st" = exited ] || [ "$st" = stopped ]; then
        CT_END[$s]=$t
        CT_RC[$s]=$rc
      else
        left=1
      fi
    done
    [ "$left" -eq 0 ] && return 0
    awk -v t="$t" -v l="$limit" 'BEGIN { exit !(t > l) }' && return 1
    sleep 0.05
  done
}

# print each container's exit: status and time
ct_show_ends() {
  local s
  for s in "${CT_SERVICES[@]}"; do
    echo "  $s: exit status ${CT_RC[$s]}, ${CT_END[$s]} s"
  done
}

# print the last lines of every container's output (after a failure)
ct_show_logs() {
  local s
  for s in "${CT_SERVICES[@]}"; do
    podman logs "$(ct_name "$s")" 2>&1 | grep -v "t = " | tail -n 8 | sed "s/^/  $s: /" >&2
  done
}

# wait (bounded) until the logger of run $1 has written rows: the run is under way
ct_wait_under_way() {
  local out
  out=$(ct_out "$1")
  for _ in $(seq 1 600); do
    [ -f "$out/state.csv" ] && [ "$(wc -l < "$out/state.csv")" -gt 50 ] && return 0
    [ "$(ct_state clock | cut -d' ' -f1)" = running ] || break
    sleep 0.05
  done
  fail "the containers' run did not get under way"
  ct_show_logs
  return 1
}

# take the deployment down (volumes too) and fail if any container, network or
# volume of the project is left
ct_down_and_check() {
  "${CT_COMPOSE[@]}" down -v -t 10 > "$TMP/down.log" 2>&1 ||
    { cat "$TMP/down.log" >&2; fail "compose-podman down failed"; }
  local label="label=io.podman.compose.project=$CT_PROJECT" left
  left="$(podman ps -aq --filter "$label") $(podman network ls -q --filter "$label") $(podman volume ls -q --filter "$label")"
  [ -z "${left// /}" ] || fail "left behind after down: $left"
  [ -z "${left// /}" ] && echo "down: no container, network or volume of $CT_PROJECT left"
}

# check_contiguous of the crash tests (sourcing their lib.sh would make a second scratch folder)
eval "$(sed -n '/^check_contiguous() {/,/^}/p' "$ROOT/tests/crash/lib.sh")"
