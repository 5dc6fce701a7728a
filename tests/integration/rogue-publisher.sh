#!/usr/bin/env bash
# A rogue publisher, security off: a stranger joins a running run's partition and writes
# ActuatorCommands with NaN, out-of-range speeds, wrong run ids, duplicate, stale and future
# steps, and well-formed ones racing the real controller's (tests/integration/rogue.c). The
# rule (docs/protocol.md, Validation) is "ignored": the run completes, its CSVs are
# byte-identical to a run without the rogue, and summary.json counts every command the rogue
# sent under the plant, by reason. Then the rogue as the run's only controller, sending only
# invalid commands: the step deadline aborts the run saying why, and the state stays finite.
source "$(dirname "$0")/lib.sh"
: "${ROGUE:?ROGUE must name the rogue test helper}"

SET=(--set run.duration=60)

# the value of "reason" in the "rejected" entry of service $2 in summary.json $1
rejected() {
  grep "\"$2\": {\"nonfinite\"" "$1" | sed "s/.*\"$3\": \([0-9]*\).*/\1/"
}

# the value of KEY=N in the rogue's "sent ..." line $1
sent() {
  sed -n "s/.* $2=\([0-9]*\).*/\1/p; s/^sent $2=\([0-9]*\).*/\1/p" "$1" | head -1
}

# fail unless every number in the data rows of CSV $1 is finite
check_finite() {
  if tail -n +2 "$1" | grep -qiE 'nan|inf'; then
    fail "$1 holds non-finite values"
  fi
}

# 1. the reference run, no rogue
ref=$TMP/ref
"$HEXSIM" run scenarios/hover-arm.yaml "${SET[@]}" --run-id "$(run_id ref)" --out "$ref" --no-report \
  > "$TMP/ref.out" 2>&1 || { fail "the reference run failed"; cat "$TMP/ref.out" >&2; finish; }

# 2. the same run with the rogue joining it at step 20000
id=$(run_id rogue)
out=$TMP/rogue
"$HEXSIM" run scenarios/hover-arm.yaml "${SET[@]}" --run-id "$id" --out "$out" --no-report \
  > "$TMP/rogue-run.out" 2>&1 &
RUN_PID=$!
STARTED_PIDS+=("$RUN_PID")
"$ROGUE" --at-step 20000 --rounds 3 --run-id "$id" > "$TMP/sent" 2> "$TMP/rogue.err"
rc_rogue=$?
wait "$RUN_PID"
rc=$?
cat "$TMP/sent"
[ "$rc_rogue" -eq 0 ] || { fail "the rogue exited $rc_rogue"; cat "$TMP/rogue.err" >&2; }
[ "$rc" -eq 0 ] || fail "hexsim run exited $rc with the rogue"
grep -q '"status": "completed"' "$out/summary.json" || fail "summary.json does not say completed"
check_same_csvs "$ref" "$out"
check_finite "$out/state.csv"
sed -n '/"rejected"/,/}$/p' "$out/summary.json" | head -7

# every command counted under the plant: exactly where the verdict does not depend on timing,
# as a sum where it does (the step verdicts depend on what the plant had taken)
for reason in nonfinite range run_id; do
  got=$(rejected "$out/summary.json" plant "$reason")
  want=$(sent "$TMP/sent" "$reason")
  [ -n "$want" ] && [ "$want" -gt 0 ] || fail "the rogue sent no $reason command"
  [ "$got" = "$want" ] || fail "plant rejected $got commands as $reason, the rogue sent $want"
done
steps_got=0; steps_want=0
for reason in duplicate stale future source; do
  steps_got=$((steps_got + $(rejected "$out/summary.json" plant "$reason")))
  steps_want=$((steps_want + $(sent "$TMP/sent" "$reason")))
done
[ "$steps_got" -eq "$steps_want" ] || \
  fail "plant rejected $steps_got commands for their step or writer, the rogue sent $steps_want"
[ "$(rejected "$out/summary.json" plant duplicate)" -ge "$(sent "$TMP/sent" duplicate)" ] || \
  fail "fewer duplicates counted than sent"
[ "$(rejected "$out/summary.json" plant future)" -ge "$(sent "$TMP/sent" future)" ] || \
  fail "fewer future steps counted than sent"
total=$(rejected "$out/summary.json" plant total)
for svc in arm controller logger clock; do
  [ "$(rejected "$out/summary.json" "$svc" total)" = 0 ] || fail "$svc rejected samples it should not have"
done
grep -q "rejected ActuatorCommand" "$out/logs/plant.log" || fail "the plant's log names no rejected command"
grep -q "samples taken: .* $total rejected" "$out/logs/plant.log" || fail "the plant's log has no totals line"
grep -q "^samples rejected: plant $total " "$TMP/rogue-run.out" || fail "hexsim run does not print the total rejected"
check_no_leftovers "$id"

# 3. the rogue as the only controller, every command invalid: the deadline aborts, saying why
id=$(run_id bad)
out=$TMP/bad
"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=5 --run-id "$id" --out "$out" --no-report \
  --deadline 2 --controller-cmd "$ROGUE --mode controller" > "$TMP/bad.out" 2>&1
rc=$?
want="plant: step 0: no valid ActuatorCommand (3 rejected: 2 nonfinite, 1 range)"
[ "$rc" -eq 2 ] || fail "hexsim run exited $rc with only invalid commands, not 2 (aborted)"
grep -qF "$want" "$TMP/bad.out" || { fail "the abort message does not say: $want"; cat "$TMP/bad.out" >&2; }
grep -q '"status": "aborted"' "$out/summary.json" || fail "summary.json does not say aborted"
grep -qF "$want" "$out/summary.json" || fail "summary.json's abort_reason does not say: $want"
[ "$(rejected "$out/summary.json" plant nonfinite)" = 2 ] || fail "summary.json: plant nonfinite is not 2"
[ "$(rejected "$out/summary.json" plant range)" = 1 ] || fail "summary.json: plant range is not 1"
check_finite "$out/state.csv"
check_no_leftovers "$id"
finish
