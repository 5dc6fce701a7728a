#!/usr/bin/env bash
# A participant without a certificate from the set's CA (sec_peer on the plain loopback
# configuration) tries to join a secured run: readers of VehicleState and RunStatus and a writer
# of forged ActuatorCommands, in the run's partition. It matches no hexsim endpoint and gets no
# sample, the run completes, and its CSVs are identical to the same secured run without it.
# It was live on the domain all along: it matched a plain beacon's writer and got its samples,
# before and while the run went on; and, as a control, the same readers do get a plain run's data.
source "$(dirname "$0")/lib.sh"
LOOP="$ROOT/config/cyclonedds-loopback.xml"

run_ok alone --secure "$SET"

id=$(run_id intruded)
start_peer beacon "$LOOP" beacon "$id"; beacon_pid=$PEER_PID
start_peer intruder "$LOOP" intruder "$id"; intruder_pid=$PEER_PID
run_ok intruded --secure "$SET"
kill -0 "$intruder_pid" 2>/dev/null || fail "the intruder died during the run"
stop_peer "$intruder_pid"
stop_peer "$beacon_pid"
check_same_csvs "$TMP/alone" "$TMP/intruded"

v() { peer_value intruder "$1"; }
[ "$(v beacon_states)" -gt 0 ] 2>/dev/null || fail "the intruder got no beacon sample: it was not live on the domain"
[ "$(v state_matched)" = 1 ] || fail "the intruder's VehicleState reader matched $(v state_matched) writers, expected only the beacon's"
[ "$(v run_states)" = 0 ] || fail "the intruder got $(v run_states) VehicleState samples of the secured run"
[ "$(v run_status)" = 0 ] || fail "the intruder got $(v run_status) RunStatus samples of the secured run"
[ "$(v status_matched)" = 0 ] || fail "the intruder's RunStatus reader matched $(v status_matched) writers"
[ "$(v cmd_matched)" = 0 ] || fail "the intruder's ActuatorCommand writer matched $(v cmd_matched) readers"
[ "$(v written)" -gt 0 ] 2>/dev/null || fail "the intruder wrote no command"

# control: the same readers on a plain run get its data
id=$(run_id plain)
start_peer listener "$LOOP" listener "$id"; listener_pid=$PEER_PID
SCEN+=(--set run.duration=2)
run_ok plain
stop_peer "$listener_pid"
[ "$(peer_value listener run_states)" -gt 0 ] 2>/dev/null || fail "control: the listener got no VehicleState of a plain run"
[ "$(peer_value listener status_matched)" -gt 0 ] 2>/dev/null || fail "control: the listener matched no RunStatus writer of a plain run"
finish
