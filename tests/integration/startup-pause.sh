#!/usr/bin/env bash
# A service that stops answering for longer than the DDS lease (2 s) before it is ready, as a
# live one may on a loaded host while every process of a domain discovers every other, is
# waited for, not taken for dead: the controller is stopped (SIGSTOP) for 3.5 s once it has the
# run parameters, while the plant, its peer, has not started yet; then it is resumed and the
# plant started, and the run must complete with the same CSVs as an undisturbed one. A clock
# that aborts on the first lost liveliness ends it with `participant "controller" is gone
# before it was ready`. And one that never comes back is still named: the start-up barrier
# ends a run whose controller stays stopped (`start-up: not ready after ...`). Last, a signal
# during a service's start-up wait is reported as an interruption, not as a start-up timeout.
# And the pause of case 2 once more with the controller on Fast DDS ($FASTDDS_CONTROLLER, when
# it is built), which must tolerate the clock's lost lease before the run as the others do.
# The domain is $STARTUP_PAUSE_DOMAIN (default 0).
source "$(dirname "$0")/lib.sh"
DOMAIN=${STARTUP_PAUSE_DOMAIN:-0}
svc=$(dirname "$HEXSIM")/services
scen=scenarios/hover-arm.yaml

# the controller the paused runs use: controller-pid, or the Fast DDS one (case 5)
CTL_EXE=$svc/hexsim-controller-pid

# start service $2 of run $1 by hand (its log $TMP/$1-$2.log); its pid in SVC_PID
start_service() {
  local extra=() exe=$svc/hexsim-$2
  [ "$2" = logger ] && extra=(--out "$TMP/$1")
  [ "$2" = controller-pid ] && exe=$CTL_EXE
  "$exe" --run-id "$1" --domain "$DOMAIN" --startup-timeout "$3" "${extra[@]}" \
    > "$TMP/$1-$2.log" 2>&1 &
  SVC_PID=$!
  STARTED_PIDS+=("$SVC_PID")
}

# wait up to 20 s for the controller of run $1 to have the run parameters (its log says so),
# and 1 s more for the clock to hear it (it says it is present at once)
await_params() {
  for _ in $(seq 1 400); do
    grep -q "run $1: scenario" "$TMP/$1-controller-pid.log" && { sleep 1; return 0; }
    sleep 0.05
  done
  fail "the controller of run $1 never got the run parameters: $(tail -2 "$TMP/$1-controller-pid.log")"
  return 1
}

# one run, id $1: the controller stopped for $2 s once it has the run parameters (never resumed
# if $2 is "never"), the plant started after; the clock's start-up bound $3 s. Sets RC.
paused_run() {
  local id=$1 pids=() ctl
  for s in arm logger controller-pid; do
    start_service "$id" "$s" 30
    pids+=("$SVC_PID")
    [ "$s" = controller-pid ] && ctl=$SVC_PID
  done
  "$HEXSIM" run "$scen" --set run.duration=0.5 --only clock --startup-timeout "$3" --domain "$DOMAIN" \
    --run-id "$id" --out "$TMP/$id-clock" > "$TMP/$id.out" 2> "$TMP/$id.err" &
  local clock=$!
  STARTED_PIDS+=("$clock")
  await_params "$id" || { RC=99; return; }
  kill -STOP "$ctl"
  if [ "$2" != never ]; then
    sleep "$2"
    kill -CONT "$ctl"
  fi
  start_service "$id" plant 30
  pids+=("$SVC_PID")
  wait "$clock"
  RC=$?
  kill -CONT "$ctl" 2>/dev/null
  for p in "${pids[@]}"; do
    [ "$p" = "$ctl" ] && [ "$2" = never ] && kill -TERM "$p" 2>/dev/null
    wait "$p"
  done
}

# 1. undisturbed reference
id=$(run_id ref)
"$HEXSIM" run "$scen" --set run.duration=0.5 --domain "$DOMAIN" --run-id "$id" --quiet \
  --out "$TMP/ref" > "$TMP/ref.out" 2> "$TMP/ref.err" || fail "the reference run failed: $(tail -3 "$TMP/ref.err")"

# 2. stopped for 3.5 s before it is ready: the run completes, identical
id=$(run_id pause)
paused_run "$id" 3.5 20
lost=$(grep -h "lost its DDS liveliness" "$TMP/$id-clock/logs/clock.log" "$TMP/$id"-*.log)
echo "$lost" | head -3
if [ "$RC" -ne 0 ]; then
  fail "a run whose controller paused 3.5 s before it was ready exited $RC: $(grep -m1 -E 'aborted|not ready' "$TMP/$id.err")"
else
  # the clock runs quiet under `hexsim run`; the controller, back, finds its own lease of the
  # clock run out too and says so
  [ -n "$lost" ] || fail "nobody lost a liveliness during the pause: it tested nothing"
  check_same_csvs "$TMP/ref" "$TMP/$id"
fi
check_no_leftovers "$id"

# 3. stopped for good: the start-up barrier (6 s) ends the run and names the controller
id=$(run_id stuck)
paused_run "$id" never 6
grep -m1 "not ready" "$TMP/$id.err"
[ "$RC" -ne 0 ] || fail "a run whose controller never came back exited 0"
grep -q "not ready after.*controller" "$TMP/$id.err" || fail "the start-up abort does not name the controller"
check_no_leftovers "$id"

# 4. a signal during the start-up wait is an interruption, not a start-up timeout: the controller,
# with the run parameters and no plant to match, gets SIGTERM and says so
id=$(run_id term)
"$HEXSIM" run "$scen" --set run.duration=0.5 --only clock --startup-timeout 20 --domain "$DOMAIN" \
  --run-id "$id" --out "$TMP/$id-clock" > "$TMP/$id.out" 2> "$TMP/$id.err" &
clock=$!
STARTED_PIDS+=("$clock")
start_service "$id" controller-pid 30
ctl=$SVC_PID
if await_params "$id"; then
  kill -TERM "$ctl"
  wait "$ctl"
  grep -m1 "matched" "$TMP/$id-controller-pid.log"
  grep -q "interrupted: .*matched 0 of 1 peers (plant)" "$TMP/$id-controller-pid.log" ||
    fail "the controller's interrupted start-up does not say it was interrupted"
fi
wait "$clock"
check_no_leftovers "$id"

# 5. the same pause of a controller on another DDS implementation (services/fastdds, when it is
# built): it too waits for the clock whose lease ran out while it was stopped, and the run
# completes with the CSVs of its undisturbed run
if [ -n "${FASTDDS_CONTROLLER:-}" ] && [ -x "$FASTDDS_CONTROLLER" ]; then
  id=$(run_id fdref)
  "$HEXSIM" run "$scen" --set run.duration=0.5 --domain "$DOMAIN" --run-id "$id" --quiet \
    --controller-cmd "$FASTDDS_CONTROLLER" --out "$TMP/fdref" > "$TMP/fdref.out" 2> "$TMP/fdref.err" ||
    fail "the Fast DDS controller's reference run failed: $(tail -3 "$TMP/fdref.err")"
  CTL_EXE=$FASTDDS_CONTROLLER
  id=$(run_id fdpause)
  paused_run "$id" 3.5 20
  grep -h "before the run started\|gone" "$TMP/$id"-controller-pid.log | head -3
  if [ "$RC" -ne 0 ]; then
    fail "a run whose Fast DDS controller paused 3.5 s before it was ready exited $RC: $(grep -m1 -E 'aborted|not ready' "$TMP/$id.err"); the controller said: $(tail -3 "$TMP/$id"-controller-pid.log)"
  else
    check_same_csvs "$TMP/fdref" "$TMP/$id"
  fi
  check_no_leftovers "$id"
else
  echo "case 5 skipped: hexsim-controller-fastdds is not built"
fi
finish
