#!/usr/bin/env bash
# `hexsim fit-geometry`: synthetic tables made by our own sweep (hexsim massprops --sweep --csv)
# at known dimensions are fitted, from the manipulator's own dimensions, back to those
# dimensions; the overlay it writes gives, under hexsim massprops --sweep, exactly the table
# the fit reported; bad tables files get "FILE:LINE: KEY: message" and a non-zero exit.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
cd "$(dirname "$0")/../.."
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-fit.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }

# the known dimensions: box 3.0 x 1.6 x 0.8 m, links 0.9 and 0.7 m, mount at (-0.1, 0, 0.05) m
KNOWN=(--set 'airframe.size=[3.0, 1.6, 0.8]' --set 'arm.joints[0].origin=[-0.1, 0, 0.05]'
       --set 'arm.joints[2].origin=[0.9, 0, 0]' --set 'arm.bodies[1].pos=[0.45, 0, 0]'
       --set 'arm.bodies[1].size=[0.03, 0.9]' --set 'arm.bodies[2].pos=[0.35, 0, 0]'
       --set 'arm.bodies[2].size=[0.025, 0.7]' --set 'arm.bodies[3].pos=[0.7, 0, 0]')
WANT="box_x=3.0 box_y=1.6 box_z=0.8 link1=0.9 link2=0.7 mount_x=-0.1 mount_z=0.05"

"$HEXSIM" massprops scenarios/manipulator.yaml --sweep --steps 13 --csv "$TMP/sweep.csv" "${KNOWN[@]}" \
  > /dev/null || fail "massprops --sweep of the known dimensions failed"
{
  echo "source: \"a sweep of known dimensions\""
  echo "tables:"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { for (k in col) { v = $col[k]; if (!(k in mx) || v > mx[k]) mx[k] = v; if (!(k in mn) || v < mn[k]) mn[k] = v } }
    END {
      split("cg_x_m X_B cg_y_m Y_B cg_z_m Z_B Jxx_kgm2 Jxx Jyy_kgm2 Jyy Jzz_kgm2 Jzz Jxy_kgm2 Jxy Jxz_kgm2 Jxz Jyz_kgm2 Jyz", m, " ")
      for (i = 1; i < 18; i += 2) printf "  %s: {max: %.12g, min: %.12g}\n", m[i + 1], mx[m[i]], mn[m[i]]
    }' "$TMP/sweep.csv"
  sed -n '/^parameters:/,$p' scenarios/paper-tables.yaml
} > "$TMP/synthetic.yaml"

"$HEXSIM" fit-geometry scenarios/manipulator.yaml --tables "$TMP/synthetic.yaml" --steps 7 --final-steps 13 \
  --out "$TMP/fitted.yaml" --quiet > "$TMP/fit.out" 2> "$TMP/fit.err" || { cat "$TMP/fit.err" >&2; fail "fit-geometry failed"; }
cat "$TMP/fit.out"
for kv in $WANT; do
  name=${kv%=*} want=${kv#*=}
  got=$(awk -v n="$name" '$1 == n { print $3; exit }' "$TMP/fit.out")
  awk -v g="$got" -v w="$want" 'BEGIN { exit !(g != "" && (g - w) ^ 2 < 1e-6) }' \
    || fail "$name: fitted '$got', the known value is $want (to 1 mm)"
done

# the overlay gives, under massprops --sweep, the very table the fit printed
"$HEXSIM" massprops "$TMP/fitted.yaml" --sweep --steps 13 > "$TMP/check.txt" || fail "massprops of the overlay failed"
python3 - "$TMP/fit.out" "$TMP/check.txt" <<'PY' || fail "the overlay does not give the fit's table"
import sys
fit, ms = open(sys.argv[1]).read().split('\n'), open(sys.argv[2]).read().split('\n')
ours = {}
for line in fit:
    f = line.split()
    if len(f) >= 3 and f[1] in ('max', 'min'):
        ours[(f[0], f[1])] = float(f[2])
mp, names = {}, []
for line in ms:
    f = line.split()
    if f and f[0] in ('X_B', 'Jxx'):
        names = f
    elif f and f[0] in ('Max', 'Min'):
        for n, v in zip(names, f[1:1 + len(names)]):
            mp[(n, f[0].lower())] = float(v)
bad = [f'{k}: fit {v}, massprops {mp.get(k)}' for k, v in ours.items() if k not in mp or abs(mp[k] - v) > 1.5e-4]
if len(ours) != 18:
    bad.append(f'the fit printed {len(ours)} table entries, not 18')
print('\n'.join(bad) if bad else 'the overlay reproduces the fit table under massprops --sweep')
sys.exit(1 if bad else 0)
PY
base=$(sed -n 's/^base: //p' "$TMP/fitted.yaml")
case "$base" in
  /*|"") fail "the overlay's base '$base' is not a path relative to its own folder" ;;
  *) [ "$(realpath "$TMP/$base")" = "$(realpath scenarios/manipulator.yaml)" ] \
       || fail "the overlay's base '$base' is not scenarios/manipulator.yaml" ;;
esac

# bad tables files and options: exact messages, non-zero exits
expect_error() {
  local want_rc=$1 want_msg=$2; shift 2
  "$HEXSIM" fit-geometry "$@" --out "$TMP/x.yaml" --quiet > /dev/null 2> "$TMP/err"; local rc=$?
  [ "$rc" -eq "$want_rc" ] || fail "'fit-geometry $*' exited $rc, expected $want_rc"
  grep -qF -- "$want_msg" "$TMP/err" || { fail "'fit-geometry $*' did not say: $want_msg"; cat "$TMP/err" >&2; }
}
grep -v '^  Jyy:' scenarios/paper-tables.yaml > "$TMP/no-jyy.yaml"
line=$(grep -n '^tables:' "$TMP/no-jyy.yaml" | cut -d: -f1)
expect_error 1 "$TMP/no-jyy.yaml:$line: tables.Jyy: missing key" scenarios/manipulator.yaml --tables "$TMP/no-jyy.yaml"
sed 's/^  Jzz: {max:/  Jzz: {maxi:/' scenarios/paper-tables.yaml > "$TMP/typo.yaml"
line=$(grep -n 'maxi:' "$TMP/typo.yaml" | cut -d: -f1)
expect_error 1 "$TMP/typo.yaml:$line: tables.Jzz.maxi: unknown key (valid keys: max, min, weight)" \
  scenarios/manipulator.yaml --tables "$TMP/typo.yaml"
sed 's/"airframe.size\[0\]"/"airframe.sizes[0]"/' scenarios/paper-tables.yaml > "$TMP/badkey.yaml"
expect_error 1 "parameter box_x: 'airframe.sizes[0]' is not a number in scenarios/manipulator.yaml" \
  scenarios/manipulator.yaml --tables "$TMP/badkey.yaml"
sed 's/range: \[0.1, 3\]/range: [3, 0.1]/' scenarios/paper-tables.yaml > "$TMP/range.yaml"
line=$(grep -n 'range: \[3, 0.1\]' "$TMP/range.yaml" | head -1 | cut -d: -f1)
expect_error 1 "$TMP/range.yaml:$line: parameters[3].range: expected [lo, hi] with lo < hi" \
  scenarios/manipulator.yaml --tables "$TMP/range.yaml"
expect_error 1 "$TMP/none.yaml:0: (file): cannot read" scenarios/manipulator.yaml --tables "$TMP/none.yaml"
expect_error 4 "--weight takes FIGURE=W" scenarios/manipulator.yaml --weight Q_B=1
expect_error 4 "--inertia-about takes cg or o" scenarios/manipulator.yaml --inertia-about x
"$HEXSIM" fit-geometry --help | grep -q "usage: hexsim fit-geometry SCENARIO" || fail "fit-geometry --help printed no usage"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
