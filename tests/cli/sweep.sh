#!/usr/bin/env bash
# `hexsim sweep` on scenarios/envelope-payload-speed.yaml cut to 1 s: a 2 x 2 x 2 grid with a
# refused value (a payload of -1 kg) on two cores; every row equal to what a lone
# `hexsim run --inprocess` with the point's settings gives (the run's files byte for byte, and
# the row's outcome from the lone run's folder); a sweep stopped by SIGTERM keeps its finished
# rows and a rerun completes it, a killed one's cut last row is dropped, and either ends equal
# to an uninterrupted sweep's sweep.csv; another grid, other --set items or another build on the
# same folder are refused; the maps,
# sweep.html and the envelope document are written.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-sweep.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
SCEN="$ROOT/scenarios/envelope-payload-speed.yaml"
SHORT=(--set run.duration=1)
GRID=(--grid 'arm.bodies[3].mass=-1,10' --grid run.arm_speed=1:4:2 --controllers pid,cascade-mp=cascade+cascade.use_massprops=true)

# the grid, two at a time
"$HEXSIM" sweep "$SCEN" "${SHORT[@]}" "${GRID[@]}" -j 2 --keep --out "$TMP/a" --doc "$TMP/doc/env.md" \
  > "$TMP/out" 2> "$TMP/err" || { cat "$TMP/err" >&2; fail "the sweep failed"; }
cat "$TMP/out"
[ "$(wc -l < "$TMP/a/sweep.csv")" -eq 9 ] || fail "sweep.csv has not a header and 8 rows"
head -1 "$TMP/a/sweep.csv" | grep -q '^point,arm.bodies\[3\].mass,run.arm_speed,controller,status,reason,steps,max_tilt\[deg\]' \
  || fail "sweep.csv's header: $(head -1 "$TMP/a/sweep.csv")"
[ "$(cut -d, -f1 "$TMP/a/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0 1 2 3 4 5 6 7 " ] || fail "rows not in point order"
# the refused points: a row each with the loader's message, not a crash of the sweep
grep -c '^[0-9]*,-1,.*,refused,--set:2: arm.bodies\[3\].mass: must be >= 0 (got -1),0,' "$TMP/a/sweep.csv" | grep -qx 4 \
  || fail "the four points of payload -1 are not refused rows with the loader's message"
grep -q '^6,10,1,cascade-mp,completed,,1000,' "$TMP/a/sweep.csv" || fail "point 6 (10 kg, speed 1, cascade-mp) did not complete"
grep -q "4 completed .*4 refused" "$TMP/out" || fail "the closing line does not count the statuses"
[ -s "$TMP/a/maps/pid.png" ] && [ -s "$TMP/a/maps/cascade-mp.svg" ] && [ -s "$TMP/a/sweep.html" ] || fail "no maps or no sweep.html"
grep -q '<img src="maps/pid.png"' "$TMP/a/sweep.html" || fail "sweep.html does not show the maps"
grep -q "^| pid |" "$TMP/doc/env.md" && [ -s "$TMP/doc/env/pid.png" ] || fail "the envelope document or its maps are missing"

# each completed row equals a lone in-process run with the same settings
for p in 2 3 6 7; do
  IFS=, read -r _ mass speed ctl _ < <(grep "^$p," "$TMP/a/sweep.csv")
  sets=(--set "arm.bodies[3].mass=$mass" --set "run.arm_speed=$speed" --set controller.name=pid)
  [ "$ctl" = cascade-mp ] && sets=(--set "arm.bodies[3].mass=$mass" --set "run.arm_speed=$speed" \
    --set controller.name=cascade --set cascade.use_massprops=true)
  "$HEXSIM" run "$SCEN" --inprocess --no-report "${SHORT[@]}" "${sets[@]}" --out "$TMP/lone$p" > /dev/null 2>&1 \
    || fail "the lone run of point $p failed"
  for f in state.csv command.csv arm.csv; do
    cmp -s "$TMP/lone$p/$f" "$TMP/a/runs/$p/$f" || fail "point $p: $f differs from the lone run's"
  done
  want=$("$HEXSIM" sweep "$SCEN" "${SHORT[@]}" "${sets[@]}" --row "$TMP/lone$p") || fail "--row of point $p failed"
  got=$(grep "^$p," "$TMP/a/sweep.csv" | cut -d, -f5-)
  [ "$got" = "$want" ] || fail "point $p's row differs from the lone run's: '$got' vs '$want'"
done

# stopped by SIGTERM after its first rows: they are kept, a rerun runs only the others (twelve
# points one at a time, stopped after two, so that the sweep is still running when it is told)
STOP=(--set run.duration=1 --grid run.arm_speed=1:4:12 --no-report)
"$HEXSIM" sweep "$SCEN" "${STOP[@]}" -j 2 --out "$TMP/whole" > /dev/null || fail "the twelve-point sweep failed"
"$HEXSIM" sweep "$SCEN" "${STOP[@]}" -j 1 --out "$TMP/b" > /dev/null 2> "$TMP/err_b" &
pid=$!
for _ in $(seq 600); do
  [ -f "$TMP/b/sweep.csv" ] && [ "$(wc -l < "$TMP/b/sweep.csv")" -ge 3 ] && break
  sleep 0.05
done
kill -TERM "$pid"; wait "$pid"; rc=$?
[ "$rc" -eq 3 ] || fail "a sweep stopped by SIGTERM exited $rc, expected 3"
grep -q "interrupted with" "$TMP/err_b" || fail "the stopped sweep did not say so"
rows=$(($(wc -l < "$TMP/b/sweep.csv") - 1))
[ "$rows" -ge 2 ] && [ "$rows" -lt 12 ] || fail "the stopped sweep kept $rows rows (want 2..11)"
"$HEXSIM" sweep "$SCEN" "${STOP[@]}" -j 2 --out "$TMP/b" > /dev/null 2> "$TMP/err_b2" || fail "the resumed sweep failed"
grep -q "$rows of the points already have a row" "$TMP/err_b2" || fail "the rerun did not skip the $rows finished points"
cmp -s "$TMP/whole/sweep.csv" "$TMP/b/sweep.csv" || fail "the resumed sweep.csv differs from the uninterrupted one"

# killed while writing a row: the cut row is dropped and run again
head -4 "$TMP/a/sweep.csv" > "$TMP/c.csv"; printf '3,-1,4,pid,ref' >> "$TMP/c.csv"
mkdir -p "$TMP/c"; mv "$TMP/c.csv" "$TMP/c/sweep.csv"
"$HEXSIM" sweep "$SCEN" "${SHORT[@]}" "${GRID[@]}" --no-report --out "$TMP/c" > /dev/null 2> "$TMP/err_c" \
  || fail "the sweep after a cut row failed"
grep -q "3 of the points already have a row" "$TMP/err_c" || fail "the cut row was counted as finished"
cmp -s "$TMP/a/sweep.csv" "$TMP/c/sweep.csv" || fail "the sweep after a cut row differs from the uninterrupted one"

# the progress line: on a terminal only (script(1) gives the sweep one), with its ETA
grep -q "ETA" "$TMP/err" && fail "a progress line was written to a stderr that is not a terminal"
if command -v script > /dev/null; then
  script -qec "'$HEXSIM' sweep '$SCEN' --set run.duration=0.2 --grid run.arm_speed=1,2 --no-report --out '$TMP/tty'" \
    /dev/null > "$TMP/tty.out" 2>&1 || fail "the sweep on a terminal failed"
  grep -q "sweep: 2/2 points (100%), .* elapsed, ETA 0:00" "$TMP/tty.out" || fail "no progress line with its ETA on a terminal"
fi

# Monte Carlo: the same seed draws the same points, another seed others
for s in 3 3 4; do
  "$HEXSIM" sweep "$SCEN" --set run.duration=0.2 --grid 'arm.bodies[3].mass=0:10:2' --grid run.arm_speed=0.5:2:2 \
    --random 3 --seed "$s" --out "$TMP/mc$s-$RANDOM" > "$TMP/mc.out" || fail "the random sweep (seed $s) failed"
  grep -q "no maps: random points" "$TMP/mc.out" || fail "a random sweep drew maps"
done
mc=("$TMP"/mc3-*/sweep.csv); mc4=("$TMP"/mc4-*/sweep.csv)
cmp -s "${mc[0]}" "${mc[1]}" || fail "two random sweeps of seed 3 differ"
cmp -s "${mc[0]}" "${mc4[0]}" && fail "the random sweeps of seeds 3 and 4 are the same"
[ "$(wc -l < "${mc[0]}")" -eq 4 ] || fail "--random 3 did not give 3 rows"

# a point whose run aborts is a row with the run's reason, the other points go on
"$HEXSIM" sweep "$SCEN" --set run.duration=0.2 --grid integrator.max_steps=1,10000 --no-report --out "$TMP/abort" \
  > /dev/null 2> "$TMP/err" || fail "a sweep with an aborting point failed"
grep -q '^0,1,scenario,aborted,.*[a-z]' "$TMP/abort/sweep.csv" || fail "the point with max_steps 1 is not an aborted row with a reason"
grep -q '^1,10000,scenario,completed,' "$TMP/abort/sweep.csv" || fail "the point after an aborted one did not complete"

# another grid on a folder with rows is refused; so is a bad --grid
"$HEXSIM" sweep "$SCEN" "${SHORT[@]}" --grid 'arm.bodies[3].mass=1,2' --no-report --out "$TMP/a" > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "other columns than this sweep's" "$TMP/err" || fail "another grid on the same folder was not refused"
# provenance: the folder records the scenario and the hexsim that made its rows; a rerun with
# other --set items, or by another build, is refused naming the file
grep -q '"commit": "' "$TMP/a/sweep.json" && grep -q '"command": \["sweep", ' "$TMP/a/sweep.json" \
  || fail "sweep.json does not record the commit and the command"
[ -s "$TMP/a/scenario.yaml" ] || fail "the sweep folder has no scenario.yaml"
"$HEXSIM" sweep "$SCEN" "${SHORT[@]}" "${GRID[@]}" --set initial.position=[0,0,-3] --no-report --out "$TMP/a" > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "a/scenario.yaml: this sweep's rows are of another scenario" "$TMP/err" \
  || fail "a rerun with other --set items was not refused naming scenario.yaml"
cp -r "$TMP/a" "$TMP/other-build"
sed -i 's/"commit": "/"commit": "0ther/' "$TMP/other-build/sweep.json"
"$HEXSIM" sweep "$SCEN" "${SHORT[@]}" "${GRID[@]}" --no-report --out "$TMP/other-build" > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "sweep.json: this sweep's rows were made by another hexsim (0ther" "$TMP/err" \
  || fail "a rerun by another build was not refused naming sweep.json"
"$HEXSIM" sweep "$SCEN" --grid 'run.arm_speed=1:2' > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 4 ] && grep -q "a range is LO:HI:N" "$TMP/err" || fail "a bad range is not a usage error"
"$HEXSIM" sweep --help | grep -q "usage: hexsim sweep" || fail "sweep --help printed no usage"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
