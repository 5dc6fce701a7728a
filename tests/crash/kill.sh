#!/usr/bin/env bash
# SIGKILL of one service mid-run (usage: kill.sh clock|plant|arm|controller|logger):
# `hexsim run` ends with a non-zero status and a message naming the service,
# every other service is gone (no orphans), and the logger's files hold whole
# rows, step after step, up to where they end (when the logger itself is
# killed: whatever it had written). Prints the time from the kill to the end
# of `hexsim run`; fails only if that exceeds 10 s (nothing may hang).
source "$(dirname "$0")/lib.sh"
victim=${1:?usage: kill.sh SERVICE}

id=$(run_id "kill-$victim")
out=$TMP/run
crash_start "$id" "$out" || finish
pid=$(crash_service_pid "$victim") || { fail "no $victim process among the launcher's children"; finish; }

t0=$(now)
kill -KILL "$pid"
crash_wait_run 10 "$t0"
echo "abort time: hexsim run exited $RUN_RC, $ELAPSED s after SIGKILL of the $victim (pid $pid)"
sed 's/^/  /' "$out.stderr" | grep -v "t = " | tail -n 12
[ "$RUN_RC" -ne 124 ] || fail "hexsim run still running 10 s after the $victim was killed"
[ "$RUN_RC" -ne 0 ] || fail "hexsim run exited 0 after the $victim was killed"
grep -q "$victim.*killed by SIGKILL" "$out.stderr" || fail "hexsim run does not say that the $victim was killed"
if [ "$victim" != logger ]; then
  grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
  want=$victim
  [ "$victim" = clock ] && want="the clock"
  grep -q "\"abort_reason\": \".*$want" "$out/summary.json" 2>/dev/null \
    || fail "summary.json's abort_reason does not name the $victim"
  grep -o '"abort_reason": .*' "$out/summary.json" | sed 's/^/  summary.json: /'
fi
check_complete_lines "$out"
check_contiguous "$out"
check_no_leftovers "$id"
finish
