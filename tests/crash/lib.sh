# Shared helpers of the crash tests: a long loopback run of the real services
# through `hexsim run`, a fault injected into it, and what must hold afterwards.
# Builds on tests/integration/lib.sh (TMP, fail, finish, run_id, check_*).
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"

# start a long run ($1: run id, $2: output folder) in the background, wait
# (bounded) until the logger has written rows; sets RUN_PID
crash_start() {
  local id=$1 out=$2 i
  "$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=600 --run-id "$id" --out "$out" \
    > "$out.stdout" 2> "$out.stderr" &
  RUN_PID=$!
  STARTED_PIDS+=("$RUN_PID")
  for i in $(seq 1 300); do
    [ -f "$out/state.csv" ] && [ "$(wc -l < "$out/state.csv")" -gt 200 ] && return 0
    kill -0 "$RUN_PID" 2>/dev/null || break
    sleep 0.05
  done
  fail "the run did not get under way"
  cat "$out.stderr" >&2
  return 1
}

# pid of service $1 (clock, plant, arm, controller, logger) among the launcher's children
crash_service_pid() {
  local p
  for p in $(cat "/proc/$RUN_PID/task/$RUN_PID/children" 2>/dev/null); do
    case "$(tr '\0' '\n' 2>/dev/null < "/proc/$p/cmdline" | head -1)" in
      */hexsim-"$1"|*/hexsim-"$1"-*) echo "$p"; return 0 ;;
    esac
  done
  return 1
}

# wait at most $1 s for the launcher to end; sets RUN_RC (124: still running)
# and ELAPSED (s since $2, a time from `now`)
crash_wait_run() {
  local limit=$1 t0=$2 n
  n=$(awk -v l="$limit" 'BEGIN { print int(l / 0.02) }')
  for _ in $(seq 1 "$n"); do
    kill -0 "$RUN_PID" 2>/dev/null || break
    sleep 0.02
  done
  if kill -0 "$RUN_PID" 2>/dev/null; then
    RUN_RC=124
  else
    wait "$RUN_PID"
    RUN_RC=$?
  fi
  ELAPSED=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }')
}

# fail unless state.csv, arm.csv and command.csv of $1 hold exactly the
# logged steps 0, E, 2E, ... up to their last row (no gap, no partial row)
check_contiguous() {
  local f last
  for f in state arm command; do
    [ -s "$1/$f.csv" ] || { fail "$1/$f.csv is missing or empty"; continue; }
    last=$(tail -n 1 "$1/$f.csv" | cut -d, -f1)
    [ "$(wc -l < "$1/$f.csv")" -gt 1 ] || continue   # the header only: nothing to check
    check_steps "$1/$f.csv" 0 10 "$last"
  done
}
