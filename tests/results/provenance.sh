#!/usr/bin/env bash
# A run folder says what produced it: scenario.yaml (the flattened scenario as run, which
# reproduces the run byte for byte) and a summary.json valid against docs/summary.schema.json
# with version, commit, controller, integrator, settings and hosts; in process, as five
# processes over DDS, and as an --only run split over two launchers.
source "$(dirname "$0")/../integration/lib.sh"
validate() { python3 tests/results/validate-summary.py docs/summary.schema.json "$@"; }
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

sets=(--set run.duration=1 --set controller.altitude.kc=0.5)
"$HEXSIM" run scenarios/hover-arm.yaml --inprocess --quiet --no-report "${sets[@]}" --out "$TMP/ip" \
  > "$TMP/ip.out" 2>&1 || fail "in-process run failed: $(tail -3 "$TMP/ip.out")"
id=$(run_id prov)
"$HEXSIM" run scenarios/hover-arm.yaml --quiet --no-report "${sets[@]}" --run-id "$id" --out "$TMP/dds" \
  > "$TMP/dds.out" 2>&1 || fail "five-process run failed: $(tail -3 "$TMP/dds.out")"
validate "$TMP/ip/summary.json" "$TMP/dds/summary.json" || fail "summary.json does not match the schema"

for d in ip dds; do
  s=$TMP/$d/summary.json
  [ -s "$TMP/$d/scenario.yaml" ] || fail "$d: no scenario.yaml"
  grep -q '^    kc: 0.5' "$TMP/$d/scenario.yaml" || fail "$d: scenario.yaml lacks the setting"
  [ "$(field "$s" 'd["settings"]')" = "['run.duration=1', 'controller.altitude.kc=0.5']" ] ||
    fail "$d: settings are $(field "$s" 'd["settings"]')"
  [ "$(field "$s" 'd["controller"]')" = pid ] || fail "$d: controller $(field "$s" 'd["controller"]')"
  [ "$(field "$s" 'd["integrator"]["kind"]')" = cvode ] || fail "$d: integrator"
  commit=$(field "$s" 'd["hexsim"]["commit"]')
  [ "hexsim $(field "$s" 'd["hexsim"]["version"]') (commit $commit)" = "$("$HEXSIM" --version)" ] ||
    fail "$d: version and commit are not the build's ($("$HEXSIM" --version))"
  if git rev-parse --git-dir > /dev/null 2>&1; then
    git cat-file -e "${commit%-dirty}^{commit}" 2> /dev/null || fail "$d: commit $commit is not in the repository"
  fi
  [ "$(field "$s" 'len(d["launch"]["hosts"][0]["services"])')" = 5 ] || fail "$d: hosts"
done
[ "$(field "$TMP/ip/summary.json" 'd["launch"]["mode"]')" = inprocess ] || fail "in-process mode"
[ "$(field "$TMP/dds/summary.json" 'd["launch"]["mode"]')" = processes ] || fail "processes mode"
[ "$(field "$TMP/ip/summary.json" 'd["launch"]["domain"]')" = None ] || fail "in process: a domain"
[ "$(field "$TMP/dds/summary.json" 'd["launch"]["domain"]')" = 0 ] || fail "processes: domain is not the default 0"
cmp -s "$TMP/ip/scenario.yaml" "$TMP/dds/scenario.yaml" || fail "the two scenario.yaml differ"

# the scenario as run, run again without the settings: the same numbers
"$HEXSIM" run "$TMP/ip/scenario.yaml" --inprocess --quiet --no-report --out "$TMP/again" \
  > "$TMP/again.out" 2>&1 || fail "scenario.yaml does not run: $(tail -3 "$TMP/again.out")"
for f in state.csv arm.csv command.csv; do
  cmp -s "$TMP/ip/$f" "$TMP/again/$f" || fail "scenario.yaml does not reproduce $f"
done

# --only: the logger's launcher here, the other four services under a second launcher
id2=$(run_id only)
"$HEXSIM" run scenarios/hover-arm.yaml --quiet --no-report --set run.duration=0.5 --run-id "$id2" \
  --only clock,plant,arm,controller --out "$TMP/only-a" > "$TMP/a.out" 2>&1 &
pa=$!
STARTED_PIDS+=("$pa")
"$HEXSIM" run scenarios/hover-arm.yaml --quiet --no-report --set run.duration=0.5 --run-id "$id2" \
  --only logger --out "$TMP/only" > "$TMP/b.out" 2>&1 || fail "--only logger run failed: $(tail -3 "$TMP/b.out")"
wait "$pa" || fail "--only clock,plant,arm,controller run failed: $(tail -3 "$TMP/a.out")"
validate "$TMP/only/summary.json" || fail "--only summary.json does not match the schema"
[ "$(field "$TMP/only/summary.json" 'd["launch"]["only"]')" = logger ] || fail "--only list not kept"
[ "$(field "$TMP/only/summary.json" 'd["launch"]["elsewhere"]')" = "['plant', 'arm', 'controller', 'clock']" ] ||
  fail "--only: elsewhere is $(field "$TMP/only/summary.json" 'd["launch"]["elsewhere"]')"
finish
