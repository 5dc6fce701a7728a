#!/usr/bin/env bash
# A run started without one participant fails within the start-up timeout,
# naming the missing one; nothing is left running.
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
finish
