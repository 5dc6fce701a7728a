#!/usr/bin/env bash
# SIGKILL of the controller mid-run: `hexsim run` exits non-zero within the documented bound
# (the step deadline, 5 s by default, + 2 s: docs/running.md), naming the controller;
# no service is left behind; every CSV line is complete.
source "$(dirname "$0")/lib.sh"

id=$(run_id kill)
out=$TMP/kill
"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=600 --run-id "$id" --out "$out" \
  > "$TMP/stdout" 2> "$TMP/stderr" &
run=$!
STARTED_PIDS+=("$run")

# wait (bounded) until the run is well under way
for _ in $(seq 1 300); do
  [ -f "$out/state.csv" ] && [ "$(wc -l < "$out/state.csv")" -gt 200 ] && break
  sleep 0.1
done
ctl=""
for pid in $(service_pids "$id"); do
  grep -q "hexsim-controller" "/proc/$pid/cmdline" 2>/dev/null && ctl=$pid
done
[ -n "$ctl" ] || { fail "no controller process found for run $id"; finish; }

t0=$(now)
kill -KILL "$ctl"
rc=0
for _ in $(seq 1 100); do   # at most 10 s, then fail
  kill -0 "$run" 2>/dev/null || break
  sleep 0.05
done
if kill -0 "$run" 2>/dev/null; then
  fail "hexsim run still running 10 s after the controller was killed"
else
  wait "$run"; rc=$?
fi
t1=$(now)
elapsed=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
echo "hexsim run exited $rc, $elapsed s after SIGKILL of the controller"
[ "$rc" -ne 0 ] || fail "hexsim run exited 0 after the controller was killed"
awk -v e="$elapsed" 'BEGIN { exit !(e < 7.0) }' || fail "took $elapsed s to exit (limit: deadline 5 s + 2 s)"
grep -q "controller" "$TMP/stderr" || fail "the error output does not name the controller"
grep -i "abort" "$TMP/stderr" | head -3
grep -q '"status": "aborted"' "$out/summary.json" || fail "summary.json does not say aborted"
check_no_leftovers "$id"
check_complete_lines "$out"
finish
