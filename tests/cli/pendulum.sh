#!/usr/bin/env bash
# `hexsim pendulum`: the periods of bodies of known inertia (the forward formula, computed here
# independently) give that inertia back, with the amplitude correction for a wide swing and the
# standard error for several timings; impossible or missing input is refused with a message.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-pendulum.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }

# small-angle period of mass m, inertia j about its CG, pivot at d; and of a swing of amplitude a deg
period() { python3 -c "import math; m,d,j=$1,$2,$3; print('%.12g' % (2*math.pi*math.sqrt((j+m*d*d)/(m*9.806*d))))"; }
wide() { python3 -c "
import math
t0, a = $1, math.radians($2)
x, y = 1.0, math.cos(a / 2)
for _ in range(40): x, y = (x + y) / 2, math.sqrt(x * y)
print('%.12g' % (t0 / x))"; }

T=$(period 34.063 0.6 10.67)
"$HEXSIM" pendulum --mass 34.063 --distance 0.6 --period "$T" --axis x > "$TMP/out" || fail "pendulum failed"
cat "$TMP/out"
grep -q "J_cg    = J_pivot - M D^2       = 10.67 kg m^2: J_xx" "$TMP/out" || fail "J_xx = 10.67 kg m^2 not recovered"
grep -q "J_pivot = M g D T0^2 / (4 pi^2) = 22.9327 kg m^2" "$TMP/out" || fail "J_pivot is not 10.67 + 34.063 * 0.36"

TW=$(wide "$T" 40)
"$HEXSIM" pendulum --mass 34.063 --distance 0.6 --period "$TW" --amplitude 40 --axis y > "$TMP/out" || fail "pendulum --amplitude failed"
grep -q "= 10.67 kg m^2: J_yy" "$TMP/out" || { cat "$TMP/out"; fail "the 40 deg swing was not corrected"; }

"$HEXSIM" pendulum --mass 2 --distance 0.5 --period 1.9,2.0,2.1 > "$TMP/out" || fail "pendulum with three periods failed"
grep -q "mean of 3, standard error 0.0577 s" "$TMP/out" || { cat "$TMP/out"; fail "the three periods' mean and standard error"; }
grep -q "+- " "$TMP/out" || fail "no uncertainty carried to the result"

expect_error() {
  local want_rc=$1 want_msg=$2; shift 2
  "$HEXSIM" pendulum "$@" > /dev/null 2> "$TMP/err"; local rc=$?
  [ "$rc" -eq "$want_rc" ] || fail "'pendulum $*' exited $rc, expected $want_rc"
  grep -qF -- "$want_msg" "$TMP/err" || { fail "'pendulum $*' did not say: $want_msg"; cat "$TMP/err" >&2; }
}
expect_error 4 "--period is required" --mass 2 --distance 0.5
expect_error 4 "--mass takes a number > 0 (got '-2')" --mass -2 --distance 0.5 --period 1
expect_error 4 "--axis takes x, y or z (got 'w')" --mass 2 --distance 0.5 --period 1 --axis w
expect_error 1 "shorter than 1.41" --mass 2 --distance 0.5 --period 1.0
"$HEXSIM" pendulum --help | grep -q "usage: hexsim pendulum" || fail "pendulum --help printed no usage"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
