# Shared helpers of the multi-host tests: three "hosts" as network namespaces
# joined by veth pairs to a bridge in a fourth namespace, addressed only in
# 198.18.0.0/15, each host with its own Cyclone DDS configuration.
#
#        h1 198.18.0.1 (clock, arm, logger)
#        h2 198.18.0.2 (plant)             -- eth0 <veth> pN -- br0 in sw
#        h3 198.18.0.3 (controller)
#
# For link impairment without the kernel's netem, mh_impair_start turns the
# switch from a bridge into a router through a userspace impairer (below).
#
# Every link is made inside the namespaces (`ip -n NS ... netns NS`): the
# host's own network namespace, interfaces, routes and firewall are never
# touched. The namespaces are named hxmh<pid>-* and removed on exit, whatever
# happens (trap). A test that cannot make them skips (exit 77).
#
# Each test sources this file after setting nothing; it gets everything of
# tests/integration/lib.sh (TMP, fail, finish, run_id, check_*) as well.

source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"

MH_PREFIX="hxmh$$"
MH_SW="$MH_PREFIX-sw"
MH_HOSTS=("$MH_PREFIX-h1" "$MH_PREFIX-h2" "$MH_PREFIX-h3")
MH_ADDR=(198.18.0.1 198.18.0.2 198.18.0.3)
MH_NETS=()          # namespaces this test made (removed on exit)
MH_SCENARIO=scenarios/hover-arm.yaml

# remove every namespace this test made (their veths go with them)
mh_cleanup() {
  cleanup
  local ns
  for ns in "${MH_NETS[@]}"; do
    ip netns del "$ns" 2>/dev/null
  done
}
trap mh_cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# skip the test (exit 77) with a message
mh_skip() {
  echo "SKIP: $*"
  exit 77
}

# remove the namespaces of earlier runs of these tests whose process is gone
# (a test killed by SIGKILL cannot run its trap); those of live tests stay
mh_remove_stale() {
  local ns pid
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E '^hxmh[0-9]+-(sw|h[0-9])$'); do
    pid=${ns#hxmh}
    pid=${pid%%-*}
    kill -0 "$pid" 2>/dev/null || ip netns del "$ns" 2>/dev/null
  done
}

# make a namespace (recorded for removal); 0 or 1
mh_netns() {
  ip netns add "$1" 2>"$TMP/netns.err" || return 1
  MH_NETS+=("$1")
  ip -n "$1" link set lo up
}

# the three hosts and the switch; skips when namespaces cannot be made
mh_setup() {
  [ "$(id -u)" -eq 0 ] || mh_skip "network namespaces need root (uid $(id -u))"
  command -v ip > /dev/null || mh_skip "no 'ip' command (Debian: iproute2)"
  mh_remove_stale
  mh_netns "$MH_SW" || mh_skip "cannot create a network namespace: $(cat "$TMP/netns.err")"
  ip -n "$MH_SW" link add br0 type bridge 2> "$TMP/link.err" ||
    mh_skip "cannot create a bridge in a namespace: $(cat "$TMP/link.err")"
  ip -n "$MH_SW" link set br0 up
  local i
  for i in 0 1 2; do
    mh_netns "${MH_HOSTS[$i]}" || mh_skip "cannot create a network namespace: $(cat "$TMP/netns.err")"
    ip -n "$MH_SW" link add "p$((i + 1))" type veth peer name eth0 netns "${MH_HOSTS[$i]}" \
      2> "$TMP/link.err" || mh_skip "cannot create a veth pair between namespaces: $(cat "$TMP/link.err")"
    ip -n "$MH_SW" link set "p$((i + 1))" master br0 up
    ip -n "${MH_HOSTS[$i]}" addr add "${MH_ADDR[$i]}/24" dev eth0
    ip -n "${MH_HOSTS[$i]}" link set eth0 up
    mh_dds_config "$TMP/host$((i + 1)).xml" "$i"
  done
}

# write the Cyclone configuration of host index $2 (0..2) to $1: bound to that
# host's address, multicast off, unicast discovery of its own address (the
# other participants on that host) and of the other hosts' addresses. The
# text of MH_DDS_INTERNAL (XML elements) goes into <Internal> as well: by
# default the repair timing of repair.xml (docs/deployment.md); empty, Cyclone's
MH_DDS_INTERNAL=${MH_DDS_INTERNAL-$(sed '/<!--/,/-->/d' "$ROOT/tests/multihost/repair.xml")}
mh_dds_config() {
  local file=$1 self=$2 j
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- host h$((self + 1)) of a hexsim multi-host test (generated) -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="${MH_ADDR[$self]}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>
      <Peers>
XML
    echo "        <Peer address=\"${MH_ADDR[$self]}\"/>"
    for j in 0 1 2; do
      [ "$j" -eq "$self" ] || echo "        <Peer address=\"${MH_ADDR[$j]}\"/>"
    done
    cat <<XML
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <Internal>
      <Watermarks>
        <WhcHigh>2 MB</WhcHigh>
        <WhcHighInit>2 MB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>${MH_DDS_INTERNAL:+
      $MH_DDS_INTERNAL}
    </Internal>
  </Domain>
</CycloneDDS>
XML
  } > "$file"
}

# Route the hosts' traffic through a userspace impairer (tests/multihost/impair.c,
# $IMPAIR) in the switch namespace, for kernels without sch_netem. The switch
# stops bridging and routes instead: each host keeps its address and /24, the
# switch answers its ARP for the others (proxy ARP) and has a /32 route to each
# host on its veth. A policy rule sends every packet that arrives from a host's
# veth to table 100, whose only route is tun0, where the impairer reads it; what
# the impairer writes back into tun0 arrives from tun0, matches no rule, and the
# main table routes it to the destination host. So each packet between two hosts
# passes the impairer exactly once (as netem on each host's link would), and
# traffic inside a host (its loopback) not at all. Arguments go to the impairer;
# its pid goes to MH_IMPAIR_PID, its output to $TMP/impair.out. 0, or 1 (a
# message on stderr) if the TUN device cannot be made.
MH_IMPAIR_PID=""
mh_impair_start() {
  local i sw=$MH_SW
  [ -x "${IMPAIR:-}" ] || { echo "no impairer (IMPAIR=${IMPAIR:-})" >&2; return 1; }
  ip -n "$sw" tuntap add dev tun0 mode tun 2> "$TMP/tun.err" ||
    { echo "cannot create a TUN device in a namespace: $(cat "$TMP/tun.err")" >&2; return 1; }
  ip netns exec "$sw" sysctl -qw net.ipv4.ip_forward=1 net.ipv4.conf.all.rp_filter=0 \
    net.ipv4.conf.default.rp_filter=0 net.ipv4.conf.all.send_redirects=0 net.ipv4.conf.tun0.rp_filter=0
  for i in 1 2 3; do
    ip -n "$sw" link set "p$i" nomaster
    ip netns exec "$sw" sysctl -qw "net.ipv4.conf.p$i.proxy_arp=1" "net.ipv4.conf.p$i.rp_filter=0"
    ip -n "$sw" addr add 198.18.0.254/32 dev "p$i"     # the source of the switch's own ARP requests
    ip -n "$sw" route add "${MH_ADDR[$((i - 1))]}/32" dev "p$i"
    ip -n "$sw" rule add iif "p$i" lookup 100
  done
  ip -n "$sw" link set tun0 up
  ip -n "$sw" route add default dev tun0 table 100
  ip netns exec "$sw" "$IMPAIR" --dev tun0 "$@" > "$TMP/impair.out" 2>&1 &
  MH_IMPAIR_PID=$!
  STARTED_PIDS+=("$MH_IMPAIR_PID")
  # the device has carrier once the impairer has attached to it (bounded wait)
  for _ in $(seq 1 250); do
    ip -n "$sw" link show tun0 | grep -q NO-CARRIER || return 0
    kill -0 "$MH_IMPAIR_PID" 2>/dev/null || break
    sleep 0.02
  done
  echo "the impairer did not attach to tun0: $(cat "$TMP/impair.out")" >&2
  return 1
}

# stop the impairer (SIGTERM: it prints its counts) and set MH_IMPAIR_COUNTS to them
MH_IMPAIR_COUNTS=""
mh_impair_stop() {
  [ -n "$MH_IMPAIR_PID" ] || return
  kill "$MH_IMPAIR_PID" 2>/dev/null
  wait "$MH_IMPAIR_PID"
  MH_IMPAIR_PID=""
  MH_IMPAIR_COUNTS=$(grep '^impair: seen' "$TMP/impair.out")
}

# count $1 (seen, dropped, held, reordered, delivered, overflow, failed) of MH_IMPAIR_COUNTS
mh_impair_count() {
  echo "$MH_IMPAIR_COUNTS" | awk -v k="$1" '{ for (i = 2; i < NF; i++) if ($i == k) print $(i + 1) }'
}

# the services each host runs
MH_ONLY=(clock,arm,logger plant controller)

# start `hexsim run` on host index $1 (0..2) in the background with run id $2,
# output folder $3 and further arguments; its pid goes to MH_PID[$1]. With
# MH_SECURE=DIR (a `hexsim security init --hosts` set) it runs with --secure DIR
# instead of the host's plain configuration.
MH_PID=()
mh_start_host() {
  local i=$1 id=$2 out=$3
  shift 3
  local dds=(--dds-config "$TMP/host$((i + 1)).xml")
  [ -n "${MH_SECURE:-}" ] && dds=(--secure "$MH_SECURE")
  ip netns exec "${MH_HOSTS[$i]}" "$HEXSIM" run "$MH_SCENARIO" --only "${MH_ONLY[$i]}" \
    --run-id "$id" "${dds[@]}" --out "$out" "$@" \
    > "$out.stdout" 2> "$out.stderr" &
  MH_PID[$i]=$!
  STARTED_PIDS+=("$!")
}

# start the three hosts of run $1 with outputs $2-h1.. and further arguments
mh_start_all() {
  local id=$1 out=$2 i
  shift 2
  for i in 1 2 0; do   # the clock last, as a user would; the order does not matter
    mh_start_host "$i" "$id" "$out-h$((i + 1))" "$@"
  done
}

# wait for pid $1 at most $2 s; sets MH_RC (its exit status, or 124 if still running)
mh_wait() {
  local pid=$1 limit=$2 t_end
  t_end=$(awk -v n="$(now)" -v l="$limit" 'BEGIN { printf "%.3f", n + l }')
  while kill -0 "$pid" 2>/dev/null; do
    awk -v n="$(now)" -v e="$t_end" 'BEGIN { exit !(n > e) }' && { MH_RC=124; return; }
    sleep 0.05
  done
  wait "$pid"
  MH_RC=$?
}

# wait for the three hosts of a run ($1 s each at most); fail unless each
# exits with status $2 ("nonzero" for any failure); print their ends
mh_wait_all() {
  local limit=$1 want=$2 i
  for i in 0 1 2; do
    mh_wait "${MH_PID[$i]}" "$limit"
    echo "host h$((i + 1)) (${MH_ONLY[$i]}): hexsim run exit status $MH_RC"
    if [ "$MH_RC" -eq 124 ]; then
      fail "hexsim run on h$((i + 1)) still running after $limit s"
    elif [ "$want" = nonzero ]; then
      [ "$MH_RC" -ne 0 ] || fail "hexsim run on h$((i + 1)) exited 0"
    elif [ "$MH_RC" -ne "$want" ]; then
      fail "hexsim run on h$((i + 1)) exited $MH_RC, expected $want"
    fi
  done
}

# show the stderr of the three hosts of output prefix $1
mh_show() {
  local i
  for i in 1 2 3; do
    sed "s/^/  h$i: /" "$1-h$i.stderr" >&2
  done
}

# the reference: the same scenario and settings on loopback, one host, all services
mh_loopback_run() {
  local id=$1 out=$2
  shift 2
  "$HEXSIM" run "$MH_SCENARIO" --run-id "$id" --out "$out" --quiet "$@" > "$out.stdout" 2> "$out.stderr" \
    || { fail "the loopback reference run failed"; cat "$out.stderr" >&2; }
}
