#!/usr/bin/env bash
# `hexsim run --controller-cmd COMMAND` runs any program as the controller, with
# the standard service arguments appended: the PID controller given as a
# command gives CSVs identical to the normal run; the template as a command,
# with an argument of its own before them, completes too; a command
# substitution is refused.
source "$(dirname "$0")/lib.sh"

# the services' build directory: beside hexsim (build/hexsim) or one up (build/cli/hexsim)
svc=$(dirname "$HEXSIM")/services
[ -x "$svc/hexsim-controller-pid" ] || svc=$(dirname "$HEXSIM")/../services
args=(scenarios/hover-arm.yaml --set run.duration=2 --no-report)

# run NAME [hexsim run options...]: one run into $TMP/NAME; fails the test unless it completes
run() {
  local name=$1 id
  shift
  id=$(run_id "$name")
  "$HEXSIM" run "${args[@]}" --run-id "$id" --out "$TMP/$name" "$@" > "$TMP/$name.stdout" 2> "$TMP/$name.stderr"
  local rc=$?
  [ "$rc" -eq 0 ] || { fail "$name: hexsim run exited $rc"; cat "$TMP/$name.stderr" >&2; }
  grep -q '"status": "completed"' "$TMP/$name/summary.json" || fail "$name: summary.json does not say completed"
  check_no_leftovers "$id"
}

run normal
run cmd-pid --controller-cmd "$svc/hexsim-controller-pid"
check_same_csvs "$TMP/normal" "$TMP/cmd-pid"
run cmd-template --controller-cmd "$svc/hexsim-controller-template --quiet"
check_steps "$TMP/cmd-template/state.csv" 0 10 2000

"$HEXSIM" run "${args[@]}" --controller-cmd 'x$(true)' --out "$TMP/bad" > /dev/null 2> "$TMP/bad.stderr" \
  && fail "a command substitution in --controller-cmd was accepted"
grep -q "controller-cmd" "$TMP/bad.stderr" || fail "no --controller-cmd message for a substitution"
finish
