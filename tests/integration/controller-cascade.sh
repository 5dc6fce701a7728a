#!/usr/bin/env bash
# The cascade controller (services/controller_cascade.c) and the open loop
# (services/controller_openloop.c) drop in with --controller NAME: short
# hover-arm runs complete with each, and with the cascade's --massprops (which
# also feeds the arm's mass properties forward) through --controller-cmd. The open loop's
# three kinds of channel (rotor speeds, virtual inputs, wrench) all hold the
# hover trim: the same altitude history to within 1e-6 m (rotor against
# virtual) and 1 cm (wrench, whose allocation spreads the same wrench over the
# rotors differently).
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
run openloop-virtual --controller-cmd "$svc/hexsim-controller-openloop --kind virtual"
run openloop-wrench --controller-cmd "$svc/hexsim-controller-openloop --kind wrench"

# altitude_gap A B TOL: fails unless the altitude columns of A's and B's state.csv stay within TOL m
altitude_gap() {
  local col gap
  col=$(head -1 "$TMP/$1/state.csv" | tr ',' '\n' | grep -n '^altitude\[m\]$' | cut -d: -f1)
  [ -n "$col" ] || { fail "no altitude column in $1/state.csv"; return; }
  gap=$(paste -d, <(cut -d, -f"$col" "$TMP/$1/state.csv") <(cut -d, -f"$col" "$TMP/$2/state.csv") |
        awk -F, 'NR > 1 { d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
  echo "open loop $1 against $2: altitude gap $gap m"
  awk -v g="$gap" -v t="$3" 'BEGIN { exit !(g <= t) }' || fail "$1 and $2 differ by $gap m in altitude (> $3)"
}
altitude_gap openloop openloop-virtual 1e-6
altitude_gap openloop openloop-wrench 0.01
"$svc/hexsim-controller-openloop" --kind nonsense > "$TMP/kind.err" 2>&1 && fail "--kind nonsense accepted"
grep -q "is not rotor, virtual or wrench" "$TMP/kind.err" || fail "--kind nonsense: no clear message"
finish
