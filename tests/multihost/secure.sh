#!/usr/bin/env bash
# The distributed run with DDS Security on: one `hexsim security init --hosts`
# set for the three hosts (network namespaces on 198.18.0.0/15), every service
# and launcher authenticated and encrypted across the links. The run completes
# and its CSVs are byte-identical to the plain loopback run's.
source "$(dirname "$0")/lib.sh"
mh_setup

sets=(--set run.duration=3)
mh_loopback_run "$(run_id loop)" "$TMP/loop" "${sets[@]}"

"$HEXSIM" security init "$TMP/sec" --hosts "$(IFS=,; echo "${MH_ADDR[*]}")" > "$TMP/sec.log" 2>&1 ||
  { cat "$TMP/sec.log" >&2; fail "hexsim security init --hosts failed"; finish; }
grep -q "<Peer address=\"${MH_ADDR[1]}\"/>" "$TMP/sec/plant.xml" || fail "plant.xml does not name the plant's host as a peer"

MH_SECURE=$TMP/sec
id=$(run_id sec)
mh_start_all "$id" "$TMP/sec-run" "${sets[@]}" --startup-timeout 30
mh_wait_all 90 0
[ "$FAILED" -eq 0 ] || mh_show "$TMP/sec-run"
grep -q '"status": "completed"' "$TMP/sec-run-h1/summary.json" || fail "summary.json does not say completed"
check_steps "$TMP/sec-run-h1/state.csv" 0 10 3000
check_same_csvs "$TMP/sec-run-h1" "$TMP/loop"
[ "$FAILED" -eq 0 ] && echo "secured across three hosts: state.csv, arm.csv, command.csv byte-identical to the loopback run"
check_no_leftovers "$id"
finish
