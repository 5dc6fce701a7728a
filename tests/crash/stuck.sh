#!/usr/bin/env bash
# A plant stuck computing its first step (RK4 with 2e9 substeps): `hexsim run` ends within the
# step deadline + 2 s of the run's start, allowing 3 s for the start-up (10 s from the launch),
# exit status 2 naming the plant, nothing left running. Prints the time to exit.
source "$(dirname "$0")/lib.sh"
limit=10.0   # up to 3 s of start-up under load + the default --deadline (5 s) + 2 s

id=$(run_id stuck)
out=$TMP/run
t0=$(now)
"$HEXSIM" run scenarios/hover-arm.yaml --set 'integrator={kind: rk4, substeps: 2000000000}' \
  --run-id "$id" --out "$out" --no-report > "$out.stdout" 2> "$out.stderr" &
RUN_PID=$!
STARTED_PIDS+=("$RUN_PID")
crash_wait_run 30 "$t0"
echo "abort time: hexsim run exited $RUN_RC, $ELAPSED s after its launch (limit $limit s)"
sed 's/^/  /' "$out.stderr" | grep -v "t = " | tail -n 2
[ "$RUN_RC" -ne 124 ] || fail "hexsim run still running 30 s after its launch"
[ "$RUN_RC" -eq 2 ] || fail "hexsim run exited $RUN_RC, expected 2"
grep -q "culprit: plant" "$out.stderr" || fail "the abort does not name the plant"
awk -v e="$ELAPSED" -v l="$limit" 'BEGIN { exit !(e <= l) }' || fail "took $ELAPSED s to end (limit $limit s)"
grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
check_no_leftovers "$id"
finish
