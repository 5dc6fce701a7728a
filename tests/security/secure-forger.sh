#!/usr/bin/env bash
# A forger holding a valid certificate of the set, the logger's: every other identity's topic is
# refused to it (each one's StepAck topic, RunParams, RunStatus, StepGrant, VehicleState,
# ActuatorCommand, PlantRecords, ArmMotion, ArmStates), and on its own StepAck topic it
# acknowledges step 19999 in the name of plant, arm, controller and logger. A secured clock alone
# (`--only clock`) must not take that for a run: the acknowledgements naming others are rejected
# as forged, nobody else ever becomes ready, the run is aborted at the start-up timeout, exit 2.
source "$(dirname "$0")/lib.sh"

id=$(run_id forged)
"$HEXSIM" run "${SCEN[@]}" --secure "$SET" --only clock --run-id "$id" --startup-timeout 6 \
  --out "$TMP/forged" > "$TMP/forged.stdout" 2> "$TMP/forged.stderr" &
run_pid=$!
STARTED_PIDS+=("$run_pid")
start_peer forger "$SET/logger.xml" forger "$id"
forger_pid=$PEER_PID
wait "$run_pid"
rc=$?
stop_peer "$forger_pid"
echo "the secured clock with the forger: exit status $rc"
grep -v "^ *$" "$TMP/forged.stderr" | tail -n 2 | sed 's/^/  /'
[ "$rc" -eq 2 ] || { fail "hexsim run --only clock exited $rc with only forged acknowledgements, expected 2"; cat "$TMP/forged.stdout" >&2; }
grep -q "completed" "$TMP/forged.stdout" && fail "the forged acknowledgements completed the run"
grep -q "rejected StepAck" "$TMP/forged/logs/clock.log" || fail "the clock did not reject the forged acknowledgements"
[ "$(peer_value forger written)" -gt 0 ] 2>/dev/null || fail "the forger wrote nothing: the test proves nothing"
for kind in hexsim_StepAck_plant hexsim_StepAck_arm hexsim_StepAck_controller hexsim_RunParams \
            hexsim_RunStatus hexsim_StepGrant hexsim_VehicleState hexsim_ActuatorCommand \
            hexsim_PlantRecords hexsim_ArmMotion hexsim_ArmStates; do
  grep -q "^refused $kind " "$TMP/forger.peer" || fail "the logger's identity may write $kind"
done
finish
