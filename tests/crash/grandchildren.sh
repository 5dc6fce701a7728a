#!/usr/bin/env bash
# What a service starts ends with the run: a --controller-cmd whose shell has a child of its own
# (`bash -c 'sleep N; true'`, which never becomes ready) makes the run fail at the start-up
# timeout, and neither the shell nor its sleep outlives `hexsim run` (the launcher signals each
# service's process group). Prints how long the run took to end.
source "$(dirname "$0")/lib.sh"

id=$(run_id grandchildren)
out=$TMP/run
nap="99$$"   # the sleep's argument, unique to this test: how its process is found
t0=$(now)
"$HEXSIM" run scenarios/hover-arm.yaml --run-id "$id" --out "$out" --startup-timeout 3 \
  --controller-cmd "bash -c 'sleep $nap; true' w" > "$out.stdout" 2> "$out.stderr" &
RUN_PID=$!
STARTED_PIDS+=("$RUN_PID")
crash_wait_run 60 "$t0"
echo "end time: hexsim run exited $RUN_RC, $ELAPSED s after its start (start-up timeout 3 s)"
sed 's/^/  /' "$out.stderr" | tail -n 6

# the processes whose command line is exactly `sleep $nap`: this test's grandchild
sleepers() {
  local d
  for d in /proc/[0-9]*; do
    [ "$(tr '\0' ' ' 2>/dev/null < "$d/cmdline")" = "sleep $nap " ] && echo "${d#/proc/}"
  done
}
left=$(sleepers)
for pid in $left; do STARTED_PIDS+=("$pid"); done   # ended by pid at cleanup
[ "$RUN_RC" -ne 124 ] || fail "hexsim run still running 60 s after its start"
[ "$RUN_RC" -eq 2 ] || fail "hexsim run exited $RUN_RC, expected 2 (the run did not start)"
[ -z "$left" ] || fail "the controller command's child outlived the run: sleep $nap (pid $left)"
check_no_leftovers "$id"
finish
