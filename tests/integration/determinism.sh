#!/usr/bin/env bash
# The same scenario run twice, with different lock-step windows, gives
# byte-identical CSVs: results depend on data, not on timing.
source "$(dirname "$0")/lib.sh"

for w in 1 16 64; do
  "$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=5 --window "$w" \
    --run-id "$(run_id w$w)" --out "$TMP/w$w" --quiet > /dev/null 2> "$TMP/err-w$w" \
    || { fail "run with window $w failed"; cat "$TMP/err-w$w" >&2; }
done
"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=5 --window 16 \
  --run-id "$(run_id again)" --out "$TMP/again" --quiet > /dev/null 2>&1 || fail "second run failed"
check_same_csvs "$TMP/w16" "$TMP/again"
check_same_csvs "$TMP/w16" "$TMP/w1"
check_same_csvs "$TMP/w16" "$TMP/w64"
finish
