#!/usr/bin/env bash
# `hexsim run --domain auto`: runs started at once each get a DDS domain of their own (no
# participant of one discovers another's), summary.json names it, every run completes with the
# results of a run on the default domain; a domain another hexsim run on this host holds (one
# of its slots locked) is passed over; with --only the choice is refused (the other hosts could
# not know it).
source "$(dirname "$0")/lib.sh"

args=(scenarios/hover-arm.yaml --set run.duration=2 --quiet --no-report)
domain_of() {
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["launch"]["domain"])' "$1/summary.json"
}

pids=()
for i in 1 2 3; do
  "$HEXSIM" run "${args[@]}" --domain auto --run-id "$(run_id auto-$i)" --out "$TMP/auto-$i" \
    > "$TMP/auto-$i.out" 2>&1 &
  pids+=($!); STARTED_PIDS+=($!)
done
for i in 1 2 3; do
  wait "${pids[$((i - 1))]}" || { fail "run $i with --domain auto failed"; cat "$TMP/auto-$i.out" >&2; }
done
"$HEXSIM" run "${args[@]}" --run-id "$(run_id solo)" --out "$TMP/solo" > /dev/null 2>&1 ||
  fail "the run on the default domain failed"

domains=()
for i in 1 2 3; do
  d=$(domain_of "$TMP/auto-$i") || { fail "no launch.domain in run $i's summary.json"; continue; }
  echo "run $i: domain $d"
  [ "$d" -ge 1 ] && [ "$d" -le 100 ] || fail "run $i: domain $d is outside 1..100"
  for e in "${domains[@]}"; do [ "$d" != "$e" ] || fail "two runs at once got domain $d"; done
  domains+=("$d")
  check_same_csvs "$TMP/auto-$i" "$TMP/solo"
done
[ "$(domain_of "$TMP/solo")" = 0 ] || fail "the default domain is not 0"

# a domain with one slot held by another run on this host is not chosen: the one a run alone
# gets (the lowest free one) is held, and the next run must go elsewhere
"$HEXSIM" run "${args[@]}" --set run.duration=0.2 --domain auto --run-id "$(run_id probe)" \
  --out "$TMP/probe" > /dev/null 2>&1 || fail "the probe run failed"
d=$(domain_of "$TMP/probe")
# the lock as `hexsim run` takes it (the slot files are in /tmp), by a process that is the
# sleep itself, so that ending it by pid frees the lock; it says when it holds it, and the test
# waits for that however long the holder takes to start on a loaded machine
bash -c 'exec 9> "$1" && flock -n 9 && : > "$2" && exec sleep 60' _ "/tmp/hexsim-domain-$d.slot-5" "$TMP/holding" &
holder=$!; STARTED_PIDS+=($holder)
for _ in $(seq 1 600); do
  [ -e "$TMP/holding" ] || ! kill -0 "$holder" 2>/dev/null && break
  sleep 0.05
done
[ -e "$TMP/holding" ] || fail "could not hold a slot of domain $d"
"$HEXSIM" run "${args[@]}" --set run.duration=0.2 --domain auto --run-id "$(run_id held)" \
  --out "$TMP/held" > "$TMP/held.out" 2>&1 || fail "the run beside a held domain failed"
got=$(domain_of "$TMP/held")
echo "domain $d held by another run: chose $got"
[ "$got" != "$d" ] || fail "--domain auto chose domain $d although a run holds one of its slots"
kill "$holder" 2>/dev/null

# --only: refused, naming the option
"$HEXSIM" run "${args[@]}" --domain auto --only clock --run-id "$(run_id only)" > "$TMP/only.out" 2>&1
rc=$?
[ "$rc" -eq 4 ] || fail "--domain auto --only exited $rc, expected 4 (a usage error)"
grep -q -- '--domain auto needs every service started here' "$TMP/only.out" ||
  fail "--domain auto --only: no message saying why: $(cat "$TMP/only.out")"
finish
