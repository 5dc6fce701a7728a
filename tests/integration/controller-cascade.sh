#!/usr/bin/env bash
# The cascade controller (services/controller_cascade.c) and the open loop
# (services/controller_openloop.c) drop in with --controller NAME: short
# hover-arm runs complete with each, and with the cascade's --massprops (which
# also reads the arm's ArmMassProps) through --controller-cmd.
source "$(dirname "$0")/lib.sh"

svc=$(dirname "$HEXSIM")/services
[ -x "$svc/hexsim-controller-cascade" ] || svc=$(dirname "$HEXSIM")/../services

# run NAME [hexsim run options...]: a 2 s hover-arm run into $TMP/NAME; fails unless it completes
run() {
  local name=$1 id
  shift
  id=$(run_id "$name")
  "$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=2 --no-report --run-id "$id" \
    --out "$TMP/$name" "$@" > "$TMP/$name.stdout" 2> "$TMP/$name.stderr"
  local rc=$?
  [ "$rc" -eq 0 ] || { fail "$name: hexsim run exited $rc"; cat "$TMP/$name.stderr" >&2; }
  grep -q '"status": "completed"' "$TMP/$name/summary.json" || fail "$name: summary.json does not say completed"
  check_steps "$TMP/$name/state.csv" 0 10 2000
  check_complete_lines "$TMP/$name"
  check_no_leftovers "$id"
}

run cascade --controller cascade
run cascade-mp --controller-cmd "$svc/hexsim-controller-cascade --massprops"
run openloop --controller openloop
finish
