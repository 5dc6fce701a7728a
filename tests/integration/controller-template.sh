#!/usr/bin/env bash
# The template controller (common/ctl/hx_ctl_template.c, its main services/controller_template.c) drops in with
# --controller template: a short hover-arm run completes with it.
source "$(dirname "$0")/lib.sh"

id=$(run_id template)
out=$TMP/template
"$HEXSIM" run scenarios/hover-arm.yaml --controller template --set run.duration=2 --no-report \
  --run-id "$id" --out "$out" > "$TMP/stdout" 2> "$TMP/stderr"
rc=$?
[ "$rc" -eq 0 ] || { fail "hexsim run exited $rc"; cat "$TMP/stderr" >&2; }
grep -q '"status": "completed"' "$out/summary.json" || fail "summary.json does not say completed"
check_steps "$out/state.csv" 0 10 2000
check_complete_lines "$out"
check_no_leftovers "$id"
finish
