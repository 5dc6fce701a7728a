#!/usr/bin/env bash
# The start-up barrier counts only the run's own peers. A passive extra reader in the run's
# partitions (tests/integration/lurker: readers of every stream topic, as a monitoring tool has)
# matches every stream writer; a barrier that counted it as a peer declared a writer ready
# before the peer's own reader had matched, and the first sample, written then, never reached
# that reader (volatile): the run stalled at step 0 ("plant waits for arm; arm waits for plant").
#  1. Deterministic: with the lurker there and no logger, the plant (PlantRecords writer) and the
#     arm (ArmStates writer) must still wait for the logger: the start-up abort says so. A
#     barrier counting the lurker's readers has them ready and the message names the logger only.
#  2. A bounded loop of short runs, each with the lurker in its partitions: every one completes,
#     with the same CSVs as the first.
# The domain is $STARTUP_STALL_DOMAIN (default 0); the lurker reads only this test's run ids.
source "$(dirname "$0")/lib.sh"
: "${LURKER:?LURKER must name tests/integration/lurker}"
DOMAIN=${STARTUP_STALL_DOMAIN:-0}
RUNS=${STARTUP_STALL_RUNS:-20}

lurker_start --run-id "t$$-" --domain "$DOMAIN" || finish

# 1. no logger: the lurker's readers must not stand in for it. The clock's barrier (6 s) ends
# before the services' own start-up bound (20 s), so its message says whom each one waits for
id=$(run_id nologger)
svc=$(dirname "$HEXSIM")/services
pids=()
for s in plant arm controller-pid; do
  "$svc/hexsim-$s" --run-id "$id" --domain "$DOMAIN" --startup-timeout 20 > "$TMP/nologger-$s.log" 2>&1 &
  pids+=($!); STARTED_PIDS+=($!)
done
"$HEXSIM" run scenarios/hover-arm.yaml --only clock --startup-timeout 6 \
  --domain "$DOMAIN" --run-id "$id" --out "$TMP/nologger" > "$TMP/nologger.out" 2> "$TMP/nologger.err"
rc=$?
for p in "${pids[@]}"; do wait "$p"; done
grep -m1 "not ready" "$TMP/nologger.err"
[ "$rc" -ne 0 ] || fail "a run without a logger exited 0"
for who in plant arm; do
  grep -q "$who waits for logger" "$TMP/nologger.err" ||
    { fail "the $who did not wait for the logger: it took the lurker's reader for the logger's"
      tail -3 "$TMP/nologger.err" >&2; }
done
check_no_leftovers "$id"

# 2. short runs with the lurker present: none stalls
ok=0
for i in $(seq 1 "$RUNS"); do
  id=$(run_id "loop$i")
  if "$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=0.2 --startup-timeout 10 \
       --domain "$DOMAIN" --run-id "$id" --quiet --out "$TMP/loop$i" > "$TMP/loop$i.out" 2> "$TMP/loop$i.err"; then
    ok=$((ok + 1))
    [ "$i" -eq 1 ] || check_same_csvs "$TMP/loop1" "$TMP/loop$i"
    [ "$i" -eq 1 ] || rm -rf "$TMP/loop$i"
  else
    fail "run $i of $RUNS did not complete: $(grep -m1 -E 'aborted|fatal|error' "$TMP/loop$i.err")"
  fi
done
echo "$ok of $RUNS short runs with a passive extra reader completed"
lurker_stop
finish
