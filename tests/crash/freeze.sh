#!/usr/bin/env bash
# A frozen service (usage: freeze.sh clock|plant|arm|controller|logger): SIGSTOP of one service
# mid-run, never resumed by the test. `hexsim run` ends within the step deadline + 2 s (5 + 2 s)
# of the freeze, exit status 2, nothing left running (the launcher resumes what it stops), the
# files hold whole rows step after step, and summary.json says aborted and holds every step the
# logger acknowledged (also when the logger is the frozen one). Prints the time to exit.
source "$(dirname "$0")/lib.sh"
victim=${1:?usage: freeze.sh SERVICE}
limit=7.0   # the default --deadline (5 s) + 2 s

id=$(run_id "freeze-$victim")
out=$TMP/run
crash_start "$id" "$out" || finish
pid=$(crash_service_pid "$victim") || { fail "no $victim process among the launcher's children"; finish; }
STARTED_PIDS+=("$pid")   # resumed and ended at cleanup if the launcher left it

t0=$(now)
kill -STOP "$pid"
crash_wait_run 20 "$t0"
echo "abort time: hexsim run exited $RUN_RC, $ELAPSED s after SIGSTOP of the $victim (limit $limit s)"
sed 's/^/  /' "$out.stderr" | grep -v "t = " | tail -n 4
kill -0 "$pid" 2>/dev/null && { kill -CONT "$pid"; fail "the frozen $victim outlived hexsim run"; }
[ "$RUN_RC" -ne 124 ] || fail "hexsim run still running 20 s after the $victim was frozen"
[ "$RUN_RC" -eq 2 ] || fail "hexsim run exited $RUN_RC after the $victim was frozen, expected 2"
awk -v e="$ELAPSED" -v l="$limit" 'BEGIN { exit !(e <= l) }' || fail "took $ELAPSED s to end (limit $limit s)"
grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
check_complete_lines "$out"
check_contiguous "$out"
# every step the logger acknowledged (summary.json's steps: those done) has its state.csv row
steps=$(sed -n 's/^  "steps": \([0-9]*\),$/\1/p' "$out/summary.json" 2>/dev/null)
last=$(tail -n 1 "$out/state.csv" | cut -d, -f1)
if [ -n "$steps" ] && [ "$steps" -gt 0 ]; then
  want=$(( (steps - 1) / 10 * 10 ))
  echo "  rows kept: state.csv through step $last; the logger acknowledged through step $((steps - 1))"
  [ "$last" -ge "$want" ] || fail "state.csv ends at step $last, the logger acknowledged step $((steps - 1))"
fi
check_no_leftovers "$id"
finish
