#!/usr/bin/env bash
# `hexsim tune`: Ziegler-Nichols on the manipulator's altitude loop (shortened with --set: RK4 at
# 10 ms, the controller at 20 Hz, 150 s runs to see some cycles of the slow oscillation) finds a
# K_u, prints the Table 5 form, and writes an overlay that loads; a gain range where the loop is
# unstable at every gain is refused with a message and a non-zero exit; so is a scenario whose
# controller is not pid.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-tune.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
SHORT=(--set integrator.kind=rk4 --set run.dt=0.01 --set controller.period=5 --set run.duration=150)

"$HEXSIM" tune "$ROOT/scenarios/manipulator.yaml" --loop altitude --rule pid "${SHORT[@]}" \
  --out "$TMP/alt.yaml" > "$TMP/out" 2> "$TMP/err" || { cat "$TMP/err" >&2; fail "tune altitude failed"; }
cat "$TMP/out"
grep -q "bisect   k = " "$TMP/out" || fail "no bisection progress printed"
grep -q "^K_u = " "$TMP/out" || fail "no K_u printed"
grep -q "^altitude " "$TMP/out" || fail "no Table 5 row for altitude"
grep -q "motor lag tau_m" "$TMP/out" || fail "the phase lag's sources are not named"
grep -q "^base: " "$TMP/alt.yaml" || fail "the overlay has no base"
grep -q "altitude: {kc: " "$TMP/alt.yaml" || fail "the overlay has no controller.altitude"
"$HEXSIM" massprops "$TMP/alt.yaml" --json > /dev/null || fail "the overlay does not load"

"$HEXSIM" tune "$ROOT/scenarios/manipulator.yaml" --loop pitch --range 10,1000 "${SHORT[@]}" \
  > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] || fail "an untunable range exited $rc, expected 1"
grep -q "cannot tune the pitch loop: the loop is unstable at every gain down to 10" "$TMP/err" \
  || { cat "$TMP/err" >&2; fail "the refusal did not say why"; }

"$HEXSIM" tune "$ROOT/scenarios/manipulator.yaml" > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 4 ] && grep -q -- "--loop is required" "$TMP/err" || fail "a missing --loop is not a usage error"
"$HEXSIM" tune --help | grep -q "usage: hexsim tune" || fail "tune --help printed no usage"

# it tunes the pid entry of the controller table: another controller, or an unknown one, is refused
"$HEXSIM" tune "$ROOT/scenarios/manipulator.yaml" --loop altitude --set controller.name=cascade \
  > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "controller.name: 'cascade': hexsim tune tunes the pid controller" "$TMP/err" \
  || { cat "$TMP/err" >&2; fail "tuning a cascade scenario: exit $rc"; }
"$HEXSIM" tune "$ROOT/scenarios/manipulator.yaml" --loop altitude --set controller.name=pdi \
  > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "unknown controller 'pdi' (known: pid, cascade, openloop, template" "$TMP/err" \
  || { cat "$TMP/err" >&2; fail "tuning an unknown controller: exit $rc"; }

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
