#!/usr/bin/env bash
# SIGINT or SIGTERM to `hexsim run` mid-run (usage: signal.sh INT|TERM): every
# service stops within 2 s, the launcher exits 3 (interrupted), the logger's
# files are flushed (whole rows, step after step, up to the step the summary
# gives) and summary.json says "aborted" and why. Prints the stop time.
source "$(dirname "$0")/lib.sh"
sig=${1:?usage: signal.sh INT|TERM}

id=$(run_id "sig$sig")
out=$TMP/run
crash_start "$id" "$out" || finish
kids=$(cat "/proc/$RUN_PID/task/$RUN_PID/children")

t0=$(now)
kill -"$sig" "$RUN_PID"
crash_wait_run 10 "$t0"
left=""
for p in $kids; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
echo "stop time: hexsim run exited $RUN_RC, $ELAPSED s after SIG$sig"
sed 's/^/  /' "$out.stderr" | grep -v "t = " | tail -n 8
[ "$RUN_RC" -ne 124 ] || fail "hexsim run still running 10 s after SIG$sig"
[ -z "$left" ] || fail "services still running after hexsim run ended:$left"
awk -v e="$ELAPSED" 'BEGIN { exit !(e <= 2.0) }' || fail "took $ELAPSED s to stop (limit 2 s)"
[ "$RUN_RC" -eq 3 ] || fail "hexsim run exited $RUN_RC after SIG$sig, expected 3 (interrupted)"
grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
reason=$(sed -n 's/^  "abort_reason": \(.*\),$/\1/p' "$out/summary.json" 2>/dev/null)
echo "  summary.json abort_reason: $reason"
case $reason in *nterrupt*|*signal*) ;; *) fail "summary.json's abort_reason does not say it was interrupted" ;; esac
check_complete_lines "$out"
check_contiguous "$out"
# flushed: state.csv reaches the last logged step the summary counts
steps=$(sed -n 's/^  "steps": \([0-9]*\),$/\1/p' "$out/summary.json" 2>/dev/null)
last=$(tail -n 1 "$out/state.csv" | cut -d, -f1)
echo "  summary.json steps: $steps; last row of state.csv: step $last"
[ -n "$steps" ] && [ "$last" -ge $(( steps / 10 * 10 - 10 )) ] \
  || fail "state.csv ends at step $last, the summary counts $steps steps: not flushed"
check_no_leftovers "$id"
finish
