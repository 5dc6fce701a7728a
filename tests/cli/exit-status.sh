#!/usr/bin/env bash
# One exit-status table for every subcommand (docs/running.md, "Exit status"): a usage error
# exits 4 at once, naming what is wrong, before anything starts (no service, no output folder);
# bad input exits 1; the statuses of a run (0, 2, 3) are the crash and integration tests'.
source "$(dirname "$0")/../integration/lib.sh"
S=scenarios/hover-arm.yaml

# expect NAME STATUS PATTERN COMMAND...: COMMAND exits STATUS, its stderr matches PATTERN, and
# for a usage error it started nothing (no output folder, no "starting N services" line)
expect() {
  local name=$1 status=$2 pattern=$3 rc
  shift 3
  timeout 60 "$@" > "$TMP/$name.out" 2> "$TMP/$name.err"; rc=$?
  [ "$rc" -eq "$status" ] || { fail "$name: exit status $rc, expected $status"; cat "$TMP/$name.err" >&2; }
  grep -q -- "$pattern" "$TMP/$name.err" || { fail "$name: no message matching '$pattern'"; cat "$TMP/$name.err" >&2; }
  if [ "$status" -eq 4 ]; then
    [ -e "$TMP/out-$name" ] && fail "$name: a usage error created the output folder"
    grep -q "starting [0-9] service" "$TMP/$name.err" && fail "$name: a usage error started services"
    [ "$(sed '/^usage:/,$d' "$TMP/$name.err" | grep -c .)" -le 1 ] \
      || { fail "$name: more than the one error line before the usage"; cat "$TMP/$name.err" >&2; }
  fi
}

long=$(printf 'r%.0s' $(seq 1 64))
expect only-bogus 4 "'bogus' is not one of" "$HEXSIM" run $S --only plant,bogus --run-id x --out "$TMP/out-only-bogus"
expect unknown-option 4 "unrecognized option" "$HEXSIM" run $S --bogus --out "$TMP/out-unknown-option"
expect inprocess-only 4 "--inprocess takes none of" "$HEXSIM" run $S --inprocess --only clock --out "$TMP/out-inprocess-only"
expect window-0 4 "--window: expected a number in \[1, 512\], got \"0\"" "$HEXSIM" run $S --window 0 --out "$TMP/out-window-0"
expect deadline-0 4 "--deadline: expected a number" "$HEXSIM" run $S --deadline 0 --out "$TMP/out-deadline-0"
expect startup-x 4 "--startup-timeout: expected a number" "$HEXSIM" run $S --startup-timeout x --out "$TMP/out-startup-x"
expect domain-big 4 "--domain: expected a number" "$HEXSIM" run $S --domain 300 --out "$TMP/out-domain-big"
expect run-id-64 4 "--run-id: \"$long\" is not 1..63 characters" "$HEXSIM" run $S --run-id "$long" --out "$TMP/out-run-id-64"
expect run-id-chars 4 "--run-id: \"a/b\" is not 1..63" "$HEXSIM" run $S --run-id a/b --out "$TMP/out-run-id-chars"
expect only-no-run-id 4 "--only needs --run-id" "$HEXSIM" run $S --only clock --out "$TMP/out-only-no-run-id"
expect both-configs 4 "exclude each other" "$HEXSIM" run $S --secure "$TMP" --dds-config config/cyclonedds-loopback.xml --out "$TMP/out-both-configs"
expect no-command 4 "usage: hexsim COMMAND" "$HEXSIM"
expect unknown-command 4 "unknown command 'bogus'" "$HEXSIM" bogus
expect report-no-dir 4 "expected one DIR" "$HEXSIM" report
expect security-action 4 "unknown action 'bogus'" "$HEXSIM" security bogus
expect massprops-option 4 "unrecognized option" "$HEXSIM" massprops $S --bogus
expect tune-option 4 "unrecognized option" "$HEXSIM" tune $S --bogus
expect compare-option 4 "unrecognized option" "$HEXSIM" compare $S --bogus
expect sweep-option 4 "unrecognized option" "$HEXSIM" sweep $S --bogus
expect sweep-grid 4 "a grid axis is KEY=V1,V2" "$HEXSIM" sweep $S --grid nonsense --out "$TMP/out-sweep-grid"
expect sweep-controller 4 "unknown controller 'bogus' (known: pid" "$HEXSIM" sweep $S --controllers pid,bogus --out "$TMP/out-sweep-controller"

# bad input: a file that is not there or not right
expect no-scenario 1 "nosuch.yaml" "$HEXSIM" run "$TMP/nosuch.yaml" --out "$TMP/out-no-scenario"
expect bad-scenario 1 "tests/bad/unknown-key.yaml:" "$HEXSIM" run tests/bad/unknown-key.yaml --out "$TMP/out-bad-scenario"
expect no-dds-config 1 "--dds-config $TMP/nosuch.xml" "$HEXSIM" run $S --dds-config "$TMP/nosuch.xml" --out "$TMP/out-no-dds-config"
expect no-secure-set 1 "$TMP/none/launcher.xml" "$HEXSIM" run $S --secure "$TMP/none" --out "$TMP/out-no-secure-set"

# a start-up wait cut short says how long it waited, not the bound it had
svc=$(dirname "$HEXSIM")/services
"$svc/hexsim-plant" --run-id "$(run_id alone)" --startup-timeout 30 > /dev/null 2> "$TMP/alone.err" &
alone=$!
STARTED_PIDS+=("$alone")
sleep 1
kill -TERM "$alone"
wait "$alone"
waited=$(sed -n 's/.*no run parameters .* after \([0-9.]*\) s .*/\1/p' "$TMP/alone.err")
[ -n "$waited" ] && awk -v w="$waited" 'BEGIN { exit !(w < 30) }' \
  || { fail "the interrupted start-up does not say how long it waited"; cat "$TMP/alone.err" >&2; }

# the documented table is the one the code uses
for code in 0 1 2 3 4; do
  grep -q "^| $code | " docs/running.md || fail "docs/running.md: exit status $code is not in the table"
done
finish
