#!/usr/bin/env bash
# A run started without one participant fails within the start-up timeout,
# naming the missing one; nothing is left running. Also when a participant
# gives up waiting for the missing one before the clock's barrier does (a
# plant started by hand with a shorter start-up timeout): the culprit is still
# the one that never came, not the one that gave up first.
source "$(dirname "$0")/lib.sh"

id=$(run_id missing)
t0=$(now)
"$HEXSIM" run scenarios/hover-arm.yaml --only clock,plant,arm,logger --startup-timeout 3 \
  --run-id "$id" --out "$TMP/missing" > "$TMP/stdout" 2> "$TMP/stderr"
rc=$?
t1=$(now)
elapsed=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
echo "hexsim run exited $rc after $elapsed s"
grep -i "controller" "$TMP/stderr" | head -3
[ "$rc" -ne 0 ] || fail "hexsim run exited 0 without a controller"
awk -v e="$elapsed" 'BEGIN { exit !(e < 3.0 + 3.0) }' || fail "took $elapsed s (start-up timeout 3 s)"
grep -q "controller" "$TMP/stderr" || fail "the error output does not name the missing controller"
grep -q "culprit: controller" "$TMP/stderr" || fail "the abort does not name the controller as the culprit"
check_no_leftovers "$id"

id=$(run_id missing-early)
"$HEXSIM" run scenarios/hover-arm.yaml --only clock,arm,logger --startup-timeout 8 \
  --run-id "$id" --out "$TMP/early" > "$TMP/early.stdout" 2> "$TMP/early.stderr" &
launcher=$!
"$(dirname "$HEXSIM")/services/hexsim-plant" --run-id "$id" --startup-timeout 2 > "$TMP/plant.log" 2>&1
prc=$?
wait "$launcher"
rc=$?
grep "culprit" "$TMP/early.stderr" | head -2
[ "$prc" -ne 0 ] || fail "the plant started without a controller exited 0"
grep -q "VehicleState writer matched 0" "$TMP/plant.log" || fail "the plant did not give up on its own"
[ "$rc" -ne 0 ] || fail "hexsim run exited 0 without a controller (plant gave up first)"
grep -q "culprit: controller" "$TMP/early.stderr" ||
  fail "the plant gave up first and the abort does not name the controller as the culprit"
check_no_leftovers "$id"
finish
