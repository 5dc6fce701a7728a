#!/usr/bin/env bash
# The default scenario completes over DDS; every CSV has exactly one row per
# logged step, every row complete; summary.json says "completed".
source "$(dirname "$0")/lib.sh"

id=$(run_id default)
out=$TMP/default
"$HEXSIM" run scenarios/hover-arm.yaml --run-id "$id" --out "$out" > "$TMP/stdout" 2> "$TMP/stderr"
rc=$?
[ "$rc" -eq 0 ] || { fail "hexsim run exited $rc"; cat "$TMP/stderr" >&2; }
grep -q "completed" "$TMP/stdout" || fail "no 'completed' line on stdout"
grep -q '"status": "completed"' "$out/summary.json" || fail "summary.json does not say completed"

# hover-arm: 20 s at 1 ms, logged every 10 steps; states 0..N, arm and commands 0..N-1
check_steps "$out/state.csv" 0 10 20000
check_steps "$out/arm.csv" 0 10 19990
check_steps "$out/command.csv" 0 10 19990
check_complete_lines "$out"
check_no_leftovers "$id"
finish
