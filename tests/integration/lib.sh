# Shared helpers of the integration tests: real processes over real Cyclone DDS,
# on the shipped loopback-only configuration.
#
# Each test sources this file. $HEXSIM is the hexsim binary (set by meson).
# Every process a test starts is tracked by pid and ended by pid, never by name.

set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-test.XXXXXX")
FAILED=0
STARTED_PIDS=()

# end whatever this test started and is still running, then remove the scratch folder
cleanup() {
  for pid in "${STARTED_PIDS[@]}"; do
    kill -KILL "$pid" 2>/dev/null
  done
  for pid in $(service_pids_of_any_run); do
    kill -KILL "$pid" 2>/dev/null
  done
  [ -n "${KEEP_TMP:-}" ] && echo "kept $TMP" || rm -rf "$TMP"
}
trap cleanup EXIT

# record a failure with a message
fail() {
  echo "FAIL: $*" >&2
  FAILED=1
}

# the test's verdict as its exit status
finish() {
  if [ "$FAILED" -eq 0 ]; then echo "PASS"; exit 0; fi
  exit 1
}

# a run id unique to this test invocation
run_id() {
  echo "t$$-$1"
}

# pids of the service processes whose command line carries run id $1
service_pids() {
  local id=$1 pid
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [ -r "$d/cmdline" ] || continue
    if tr '\0' ' ' 2>/dev/null < "$d/cmdline" | grep -q -- "--run-id $id "; then
      case "$(tr '\0' ' ' 2>/dev/null < "$d/cmdline")" in
        *hexsim-*) echo "$pid" ;;
      esac
    fi
  done
}

# pids of the services of every run this test started (run ids t$$-*)
service_pids_of_any_run() {
  local d pid
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    tr '\0' ' ' 2>/dev/null < "$d/cmdline" | grep -q -- "--run-id t$$-" && \
      tr '\0' ' ' 2>/dev/null < "$d/cmdline" | grep -q "hexsim-" && echo "$pid"
  done
}

# fail if any service of run $1 is still alive
check_no_leftovers() {
  local left
  left=$(service_pids "$1")
  [ -z "$left" ] || fail "run $1 left service processes behind: $left"
}

# fail unless every line of every CSV in $1 has as many fields as its header and ends in a newline
check_complete_lines() {
  local f
  for f in "$1"/*.csv; do
    [ -s "$f" ] || { fail "$f is empty"; continue; }
    [ "$(tail -c 1 "$f" | od -An -c | tr -d ' ')" = '\n' ] || fail "$f ends in a partial line"
    awk -F, -v f="$f" 'NR == 1 { n = NF; next } NF != n { printf "%s:%d has %d fields, header %d\n", f, NR, NF, n; bad = 1 } END { exit bad }' "$f" \
      || fail "$f has incomplete rows"
  done
}

# fail unless the step column of CSV $1 is exactly first, first+every, ..., last
check_steps() {
  local f=$1 first=$2 every=$3 last=$4
  awk -F, -v a="$first" -v e="$every" -v z="$last" -v f="$f" '
    NR == 1 { next }
    { want = a + (NR - 2) * e; if ($1 != want) { printf "%s:%d: step %s, expected %d\n", f, NR, $1, want; bad = 1; exit } }
    END { if (!bad && $1 != z) { printf "%s: last step %s, expected %d\n", f, $1, z; bad = 1 } exit bad }' "$f" \
    || fail "$f does not hold exactly one row per logged step"
}

# fail unless the CSVs of two output folders are byte-identical
check_same_csvs() {
  local f
  for f in state.csv arm.csv command.csv; do
    cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
  done
}

# start `hexsim run` in the background with the given arguments; sets RUN_PID
start_run() {
  "$HEXSIM" run "$@" > "$TMP/run-$$-$RANDOM.out" 2>&1 &
  RUN_PID=$!
  STARTED_PIDS+=("$RUN_PID")
}

# monotonic-enough wall time in seconds with nanoseconds
now() {
  date +%s.%N
}

# start $LURKER (tests/integration/lurker, a passive stranger in the runs' partitions) with
# arguments "$@" and wait (bounded, 10 s) until its endpoints exist; its pid in LURKER_PID.
# Fails and returns 1 if it did not start
lurker_start() {
  : "${LURKER:?LURKER must name tests/integration/lurker}"
  "$LURKER" "$@" > "$TMP/lurker.out" 2> "$TMP/lurker.err" &
  LURKER_PID=$!
  STARTED_PIDS+=("$LURKER_PID")
  for _ in $(seq 1 200); do
    grep -q '^ready' "$TMP/lurker.out" && return 0
    sleep 0.05
  done
  fail "the lurker did not start: $(cat "$TMP/lurker.err")"
  return 1
}

# stop the lurker of lurker_start; fail unless it took samples (it was in the runs' partitions)
lurker_stop() {
  local samples
  kill -TERM "$LURKER_PID"
  wait "$LURKER_PID"
  samples=$(awk '$1 == "samples" { print $2 }' "$TMP/lurker.out")
  echo "the lurker took ${samples:-no} samples"
  [ "${samples:-0}" -gt 0 ] || fail "the lurker took no sample: it was not in the runs' partitions"
}
