#!/usr/bin/env bash
# --out on a full disk (a 256 KiB tmpfs): the run aborts at once, the launcher's stderr (not on
# that disk) names the file and the step (`no space left writing state.csv at step K`), every
# CSV holds whole rows only, summary.json says aborted with that reason, and no temporary file
# is left; the same for the in-process runner (which aborts at the failed write, not at the
# run's end). Needs root for the mount (skipped, 77, otherwise). Prints how many rows were kept.
source "$(dirname "$0")/lib.sh"
[ "$(id -u)" -eq 0 ] || { echo "SKIP: mounting a tmpfs needs root"; exit 77; }
disk=$TMP/disk
mkdir -p "$disk"
mount -t tmpfs -o size=256k hexsim-test-full "$disk" || { echo "SKIP: cannot mount a tmpfs"; exit 77; }
trap 'umount "$disk"; cleanup' EXIT

# run hexsim run with "$@" into $out on the full disk and check how it ends; $1: what it is
run_on_full_disk() {
  local what=$1; shift
  local t0
  t0=$(now)
  "$HEXSIM" run scenarios/hover-arm.yaml "$@" --out "$out" --no-report > "$TMP/stdout" 2> "$TMP/stderr" &
  RUN_PID=$!
  STARTED_PIDS+=("$RUN_PID")
  crash_wait_run 60 "$t0"
  rows=$(for f in state arm command; do echo -n "$f.csv $(( $(wc -l < "$out/$f.csv" 2>/dev/null || echo 1) - 1 )) rows; "; done)
  echo "disk full, $what: hexsim run exited $RUN_RC after $ELAPSED s; kept $rows"
  grep -v "t = " "$TMP/stderr" | tail -n 3 | sed 's/^/  /'
  [ "$RUN_RC" -ne 124 ] || fail "$what: hexsim run still running 60 s after its start"
  [ "$RUN_RC" -eq 2 ] || fail "$what: hexsim run exited $RUN_RC, expected 2 (aborted)"
  grep -q "no space left writing \(state\|arm\|command\)\.csv at step [0-9]" "$TMP/stderr" \
    || fail "$what: the launcher's stderr does not name the file and the step"
  check_complete_lines "$out"
  check_contiguous "$out"
  grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "$what: summary.json does not say aborted"
  grep -q '"abort_reason": ".*no space left writing' "$out/summary.json" 2>/dev/null \
    || fail "$what: summary.json's abort_reason does not say the disk is full"
  [ -e "$out/summary.json.tmp" ] && fail "$what: summary.json.tmp left behind"
}

id=$(run_id disk-full)
out=$disk/run
run_on_full_disk "five processes" --set run.duration=20 --run-id "$id"
check_no_leftovers "$id"

# in process, 200 s: a runner that noticed the full disk only at its end would take seconds
rm -rf "$out"
out=$disk/inprocess
run_on_full_disk "in process" --inprocess --set run.duration=200
finish
