#!/usr/bin/env bash
# `hexsim run --inprocess` (common/cosim/hx_cosim: the services' own step functions,
# called in the protocol's order in one process) writes byte-identical CSVs to
# a distributed run of the same scenario: the default scenario (controller at
# 20 Hz), the controller at every step, and a run whose controller period does
# not divide the log period and whose last step is not logged, in strict
# lock-step (W = 1) and with a wide window; and every controller of the table
# (common/ctl/hx_ctl): pid, cascade without and with the arm's mass properties,
# openloop in each kind (virtual with a table of deviations named by the
# scenario, relative to it), template, indi, geometric; and in wind (steady, a gust, moderate Dryden
# turbulence: a function of time and the seed, the same in every process).
#
# In process, `--controller NAME` and the scenario's controller.name choose the
# controller: the controllers' command.csv differ from each other; an unknown
# name is refused before anything starts, in process and not.
source "$(dirname "$0")/lib.sh"

# same_as_inprocess NAME SCENARIO [--set K=V]... -- [hexsim run options]
same_as_inprocess() {
  local name=$1 scenario=$2 sets=() run=()
  shift 2
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do sets+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  run=("$@")
  if ! "$HEXSIM" run "$scenario" "${sets[@]}" "${run[@]}" --run-id "$(run_id "$name")" \
      --out "$TMP/$name-dds" --quiet > /dev/null 2> "$TMP/err-$name-dds"; then
    fail "$name: the distributed run failed"
    cat "$TMP/err-$name-dds" >&2
    return
  fi
  if ! "$HEXSIM" run --inprocess --no-report --quiet "$scenario" "${sets[@]}" \
      --out "$TMP/$name-inprocess" > /dev/null 2> "$TMP/err-$name-inprocess"; then
    fail "$name: the in-process run failed"
    cat "$TMP/err-$name-inprocess" >&2
    return
  fi
  check_same_csvs "$TMP/$name-dds" "$TMP/$name-inprocess"
}

same_as_inprocess default scenarios/hover-arm.yaml --set run.duration=2
same_as_inprocess every-step tests/bench/lockstep.yaml --set run.duration=1 -- --window 1
same_as_inprocess uneven scenarios/hover-arm.yaml --set run.duration=0.505 \
  --set controller.period=7 -- --window 64
# every controller: the same CSVs in process and over DDS
same_as_inprocess cascade scenarios/hover-arm.yaml --set run.duration=2 --set controller.name=cascade
same_as_inprocess cascade-massprops scenarios/hover-arm.yaml --set run.duration=2 \
  --set controller.name=cascade --set cascade.use_massprops=true
same_as_inprocess template scenarios/hover-arm.yaml --set run.duration=2 --set controller.name=template
same_as_inprocess indi scenarios/hover-arm.yaml --set run.duration=2 --set controller.name=indi
same_as_inprocess geometric scenarios/hover-arm.yaml --set run.duration=2 --set controller.name=geometric
same_as_inprocess openloop scenarios/hover-arm.yaml --set run.duration=1 --set controller.name=openloop
same_as_inprocess openloop-wrench scenarios/hover-arm.yaml --set run.duration=1 \
  --set controller.name=openloop --set openloop.kind=wrench
mkdir -p "$TMP/ol"
printf '# t u_T u_p u_r u_y: a collective and a roll doublet\n0 0 0 0 0\n0.2 5 0 2 0\n0.4 0 0 -2 0\n0.6 0 0 0 0\n' \
  > "$TMP/ol/du.txt"
printf 'base: %s/scenarios/hover-arm.yaml\ncontroller: {name: openloop}\nopenloop: {kind: virtual, table: du.txt}\n' \
  "$ROOT" > "$TMP/ol/scenario.yaml"
same_as_inprocess openloop-table "$TMP/ol/scenario.yaml" --set run.duration=1

# the table's deviations reached the commands: u_r is 2 above the trim's from 0.2 s to 0.4 s
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /^u_r/) c = i; next }
         $2 + 0 < 0.2 { r0 = $c } $2 + 0 >= 0.25 && $2 + 0 < 0.35 { r1 = $c }
         END { d = r1 - r0; exit !(c && d > 1.999 && d < 2.001) }' \
  "$TMP/openloop-table-inprocess/command.csv" \
  || fail "openloop-table: u_r of command.csv does not show the table's +2 rad/s"

# in process, the controller named is the one that runs: every command.csv differs from the others
run_in() {
  "$HEXSIM" run --inprocess --no-report --quiet scenarios/hover-arm.yaml --set run.duration=1 \
    --out "$TMP/in-$1" "${@:2}" > /dev/null 2> "$TMP/err-in-$1" \
    || { fail "in process, $1 failed"; cat "$TMP/err-in-$1" >&2; }
}
run_in pid
run_in cascade --controller cascade
run_in cascade-massprops --controller cascade --set cascade.use_massprops=true
run_in openloop --controller openloop
run_in template --controller template
run_in indi --controller indi
run_in geometric --controller geometric
names=(pid cascade cascade-massprops openloop template indi geometric)
for a in "${names[@]}"; do
  for b in "${names[@]}"; do
    [[ "$a" < "$b" ]] || continue
    cmp -s "$TMP/in-$a/command.csv" "$TMP/in-$b/command.csv" \
      && fail "in process, --controller $a and $b wrote the same command.csv"
  done
done

# an unknown controller: refused before anything starts, naming the known ones
for mode in --inprocess ""; do
  for how in "--controller cascde" "--set controller.name=cascde"; do
    # shellcheck disable=SC2086
    "$HEXSIM" run $mode --quiet --no-report scenarios/hover-arm.yaml $how --run-id "$(run_id unknown)" \
      --out "$TMP/unknown" > /dev/null 2> "$TMP/err-unknown"
    rc=$?
    [ "$rc" -eq 1 ] || fail "run ${mode:-over DDS} $how: exit $rc, expected 1"
    grep -q "unknown controller 'cascde' (known: pid, cascade, openloop, template, indi, geometric)" "$TMP/err-unknown" \
      || { fail "run ${mode:-over DDS} $how: no clear message"; cat "$TMP/err-unknown" >&2; }
    [ ! -e "$TMP/unknown" ] || fail "run ${mode:-over DDS} $how: something started ($TMP/unknown exists)"
    rm -rf "$TMP/unknown"
  done
done
# the scenario's own key: named with its file and line
printf 'base: %s/scenarios/hover-arm.yaml\ncontroller:\n  name: nope\n' "$ROOT" > "$TMP/nope.yaml"
"$HEXSIM" run --inprocess --quiet --no-report "$TMP/nope.yaml" --out "$TMP/unknown" > /dev/null 2> "$TMP/err-nope"
grep -q "^$TMP/nope.yaml:3: controller.name: unknown controller 'nope' (known: pid," "$TMP/err-nope" \
  || { fail "an unknown controller.name in a file: not named FILE:LINE: KEY"; cat "$TMP/err-nope" >&2; }
same_as_inprocess wind scenarios/hover-arm.yaml --set run.duration=2 \
  --set 'plant.wind={steady: [2, 1, 0], turbulence: {level: moderate}, gusts: [{start: 0.5, length: 0.5, amplitude: [0, 3, 0]}]}'
finish
