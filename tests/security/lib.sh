# Helpers of the security tests, on top of tests/integration/lib.sh (whose cleanup ends what a
# test started, by pid). Skips (77) without openssl, which `hexsim security init` needs.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
: "${SEC_PEER:?SEC_PEER must name the sec_peer binary}"
command -v openssl > /dev/null || { echo "SKIP: no openssl (scripts/install-deps installs it)"; exit 77; }
SET="$TMP/set"
"$HEXSIM" security init "$SET" > /dev/null || { echo "FAIL: hexsim security init" >&2; exit 1; }

# the default scenario, shortened to $SECURE_DURATION s of simulated time if set
SCEN=(scenarios/hover-arm.yaml --no-report)
[ -n "${SECURE_DURATION:-}" ] && SCEN+=(--set "run.duration=$SECURE_DURATION")

# run NAME [hexsim run options...]: a run into $TMP/NAME that must complete
run_ok() {
  local name=$1 id
  shift
  id=$(run_id "$name")
  "$HEXSIM" run "${SCEN[@]}" --run-id "$id" --out "$TMP/$name" "$@" > "$TMP/$name.stdout" 2> "$TMP/$name.stderr"
  local rc=$?
  [ "$rc" -eq 0 ] || { fail "$name: hexsim run exited $rc"; cat "$TMP/$name.stderr" >&2; }
  grep -q '"status": "completed"' "$TMP/$name/summary.json" 2>/dev/null || fail "$name: summary.json does not say completed"
  check_no_leftovers "$id"
}

# start a sec_peer in the background: start_peer NAME CONFIG MODE RUN_ID; sets PEER_PID, waits
# (bounded) for its "ready" line
start_peer() {
  local name=$1 cfg=$2 mode=$3 id=$4 i
  CYCLONEDDS_URI="file://$cfg" "$SEC_PEER" "$mode" "$id" > "$TMP/$name.peer" 2> "$TMP/$name.peer.err" &
  PEER_PID=$!
  STARTED_PIDS+=("$PEER_PID")
  for i in $(seq 1 200); do
    grep -q '^ready 1' "$TMP/$name.peer" 2>/dev/null && return 0
    kill -0 "$PEER_PID" 2>/dev/null || break
    sleep 0.05
  done
  fail "$name: sec_peer $mode did not get ready"; cat "$TMP/$name.peer.err" >&2
  return 1
}

# stop a sec_peer by pid and wait for its report
stop_peer() {
  kill -TERM "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

# the value of key $2 in sec_peer output $1
peer_value() {
  awk -v k="$2" '$1 == k { print $2 }' "$TMP/$1.peer"
}
