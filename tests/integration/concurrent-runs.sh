#!/usr/bin/env bash
# Two different runs started at once on the same domain both complete and
# match their solo results: no crosstalk between runs.
source "$(dirname "$0")/lib.sh"

a_args=(scenarios/hover-arm.yaml --set run.duration=4)
b_args=(scenarios/hover-arm.yaml --set run.duration=4 --set initial.position=[0,0,-20])

"$HEXSIM" run "${a_args[@]}" --run-id "$(run_id a)" --out "$TMP/a" --quiet > /dev/null 2>&1 &
pa=$!; STARTED_PIDS+=("$pa")
"$HEXSIM" run "${b_args[@]}" --run-id "$(run_id b)" --out "$TMP/b" --quiet > /dev/null 2>&1 &
pb=$!; STARTED_PIDS+=("$pb")
wait "$pa" || fail "run a (concurrent) failed"
wait "$pb" || fail "run b (concurrent) failed"

"$HEXSIM" run "${a_args[@]}" --run-id "$(run_id a-solo)" --out "$TMP/a-solo" --quiet > /dev/null 2>&1 \
  || fail "run a (solo) failed"
"$HEXSIM" run "${b_args[@]}" --run-id "$(run_id b-solo)" --out "$TMP/b-solo" --quiet > /dev/null 2>&1 \
  || fail "run b (solo) failed"
check_same_csvs "$TMP/a" "$TMP/a-solo"
check_same_csvs "$TMP/b" "$TMP/b-solo"
cmp -s "$TMP/a/state.csv" "$TMP/b/state.csv" && fail "runs a and b gave the same states: the test proves nothing"
finish
