#!/usr/bin/env bash
# `hexsim massprops`: a pose against a hand calculation, --sweep against the
# poses it names, and clear errors with a non-zero exit for bad input.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
cd "$(dirname "$0")/../.."
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }

# one pose, by hand (tests/cli/point-arm.yaml says how)
"$HEXSIM" massprops tests/cli/point-arm.yaml --q 0,-90,0 --json > "$TMP/pose.json" || fail "massprops --json failed"
python3 - "$TMP/pose.json" <<'PY' || fail "the pose disagrees with the hand calculation"
import json, sys
d = json.load(open(sys.argv[1]))
M, z = 32.0, 1.65
c = 7.0 * z / M
jo = [25 * (2**2 + 1**2) / 12 + 7 * z * z, 25 * (3.5**2 + 1**2) / 12 + 7 * z * z, 25 * (3.5**2 + 2**2) / 12]
jc = [jo[0] - M * c * c, jo[1] - M * c * c, jo[2]]
want = {"mass": M, "cg": [0, 0, c]}
bad = []
def near(a, b, what):
    if abs(a - b) > 1e-9 * max(1.0, abs(b)):
        bad.append(f"{what}: {a} != {b}")
near(d["mass"], M, "mass")
for i in range(3):
    near(d["cg"][i], want["cg"][i], f"cg[{i}]")
    for j in range(3):
        near(d["inertia_o"][i][j], jo[i] if i == j else 0.0, f"inertia_o[{i}][{j}]")
        near(d["inertia_cg"][i][j], jc[i] if i == j else 0.0, f"inertia_cg[{i}][{j}]")
print("\n".join(bad) if bad else "pose matches the hand calculation")
sys.exit(1 if bad else 0)
PY

# the sweep's extreme CG x is what a single pose at the named angles gives
"$HEXSIM" massprops scenarios/manipulator.yaml --sweep --steps 13 --csv "$TMP/sweep.csv" > "$TMP/sweep.txt" || fail "--sweep failed"
rows=$(($(wc -l < "$TMP/sweep.csv") - 1))
[ "$rows" -eq $((13 * 13 * 13)) ] || fail "--csv has $rows poses, expected 2197"
read -r xmax pose < <(awk '/Table 2/ { t = 1 } t && $1 == "Max" { gsub(/[()]/, "", $7); print $2, $7; exit }' "$TMP/sweep.txt")
"$HEXSIM" massprops scenarios/manipulator.yaml --q "$pose" --json > "$TMP/at.json" || fail "--q $pose failed"
python3 -c "import json,sys; d=json.load(open('$TMP/at.json')); sys.exit(0 if abs(d['cg'][0] - $xmax) < 1e-4 else 1)" \
  || fail "the sweep's max X_B $xmax is not the CG x at its pose ($pose)"

# --numeric: the analytic inertia agrees with the point-mass integration of the same solids
"$HEXSIM" massprops scenarios/paper-table-4.yaml --q 72,-158,46.5 --numeric --json > "$TMP/num.json" || fail "--numeric failed"
python3 -c "import json,sys; e=json.load(open('$TMP/num.json'))['numeric_error_pct']; print('--numeric errors %:', e); sys.exit(0 if len(e) == 6 and max(e.values()) < 1e-4 else 1)" \
  || fail "--numeric errors are not all below 1e-4 %"

# bad input: exact messages, non-zero exits
expect_error() {
  local want_rc=$1 want_msg=$2; shift 2
  "$HEXSIM" "$@" > /dev/null 2> "$TMP/err"; local rc=$?
  [ "$rc" -eq "$want_rc" ] || fail "'$*' exited $rc, expected $want_rc"
  grep -qF -- "$want_msg" "$TMP/err" || { fail "'$*' did not say: $want_msg"; cat "$TMP/err" >&2; }
}
expect_error 1 "tests/bad/negative-mass.yaml:7: arm.bodies[2].mass: must be >= 0 (got -0.78)" massprops tests/bad/negative-mass.yaml
expect_error 4 "joint theta2: 0 deg is outside its limits [-175, -5] deg" massprops scenarios/manipulator.yaml --q 0,0,0
expect_error 4 "--q has 2 angles; scenarios/manipulator.yaml has 3 joints" massprops scenarios/manipulator.yaml --q 0,-5
expect_error 4 "--numeric takes an integer from 1 to 16 (got '0')" massprops scenarios/manipulator.yaml --numeric=0
expect_error 1 "no-such-file.yaml" massprops no-such-file.yaml
expect_error 4 "unknown command 'nonsense'" nonsense

# every subcommand and service answers --help with exit 0
for sub in "" massprops run report pendulum fit-geometry tune compare sweep security; do
  "$HEXSIM" $sub --help > "$TMP/help" 2>&1 || fail "hexsim $sub --help exited non-zero"
  grep -q "usage:" "$TMP/help" || fail "hexsim $sub --help printed no usage"
done
for svc in clock plant arm controller-pid controller-cascade controller-openloop controller-template logger; do
  exe="$(dirname "$HEXSIM")/services/hexsim-$svc"
  "$exe" --help > "$TMP/help" 2>&1 || fail "hexsim-$svc --help exited non-zero"
  grep -q "usage:" "$TMP/help" || fail "hexsim-$svc --help printed no usage"
done

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
