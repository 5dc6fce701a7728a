#!/usr/bin/env bash
# A participant with a valid certificate from the set but the logger's identity and permissions
# (DIR/logger.xml) follows a secured run (its grant allows RunStatus) and tries to command it:
# the ActuatorCommand topic is refused ("Not Allowed By Security"), nothing is written, and the
# run's CSVs are identical to the same run without it.
source "$(dirname "$0")/lib.sh"

run_ok alone --secure "$SET"

id=$(run_id guarded)
start_peer writer "$SET/logger.xml" writer "$id"; writer_pid=$PEER_PID
run_ok guarded --secure "$SET"
stop_peer "$writer_pid"
check_same_csvs "$TMP/alone" "$TMP/guarded"

grep -q "^cmd_topic Not Allowed By Security" "$TMP/writer.peer" || \
  grep -q "^cmd_writer Not Allowed By Security" "$TMP/writer.peer" || \
  fail "the logger's identity got an ActuatorCommand writer: $(grep '^cmd_' "$TMP/writer.peer" | tr '\n' ' ')"
[ "$(peer_value writer written)" = 0 ] || fail "the logger's identity wrote $(peer_value writer written) commands"
[ "$(peer_value writer run_status)" -gt 0 ] 2>/dev/null || \
  fail "the logger's identity got no RunStatus: it was not authenticated, so the refusal proves nothing"
finish
