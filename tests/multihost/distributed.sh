#!/usr/bin/env bash
# The run split over three hosts (network namespaces on 198.18.0.0/15, one
# Cyclone configuration per host: clock, arm and logger on h1, the plant on h2,
# the controller on h3) completes, and its CSVs are byte-identical to those of
# the same scenario run on loopback on one host.
source "$(dirname "$0")/lib.sh"
mh_setup

sets=(--set run.duration=3)
mh_loopback_run "$(run_id loop)" "$TMP/loop" "${sets[@]}"

id=$(run_id dist)
mh_start_all "$id" "$TMP/dist" "${sets[@]}" --startup-timeout 20
mh_wait_all 60 0
[ "$FAILED" -eq 0 ] || mh_show "$TMP/dist"
grep -q "completed" "$TMP/dist-h1.stdout" || fail "no 'completed' line from the clock's host"
grep -q '"status": "completed"' "$TMP/dist-h1/summary.json" || fail "summary.json does not say completed"
check_steps "$TMP/dist-h1/state.csv" 0 10 3000
check_same_csvs "$TMP/dist-h1" "$TMP/loop"
[ "$FAILED" -eq 0 ] && echo "state.csv, arm.csv, command.csv: byte-identical to the loopback run ($(md5sum < "$TMP/loop/state.csv" | cut -c1-12)...)"
check_no_leftovers "$id"
finish
