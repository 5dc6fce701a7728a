#!/usr/bin/env bash
# Two launches with one run id, at the same time, of two different runs (the second starts 20 m
# lower): neither may exit 0 or say "completed" holding the other's data. Each launch has its own
# instance (RunParams.instance, partition hexsim.ID.INSTANCE), so no sample crosses between them;
# each clock sees the other's RunParams and refuses the run with a message naming the run id.
# Three rounds, as a swap was seen in about half of the tries before.
source "$(dirname "$0")/lib.sh"
S=scenarios/hover-arm.yaml
for round in 1 2 3; do
  id=$(run_id "same-$round")
  "$HEXSIM" run $S --run-id "$id" --set run.duration=30 --out "$TMP/a$round" --no-report \
    > "$TMP/a$round.out" 2> "$TMP/a$round.err" &
  pa=$!
  "$HEXSIM" run $S --run-id "$id" --set run.duration=30 --set 'initial.position=[0,0,-20]' \
    --out "$TMP/b$round" --no-report > "$TMP/b$round.out" 2> "$TMP/b$round.err" &
  pb=$!
  STARTED_PIDS+=("$pa" "$pb")
  wait "$pa"; ra=$?
  wait "$pb"; rb=$?
  echo "round $round: exit statuses $ra and $rb"
  for x in a b; do
    rc=$ra; [ $x = b ] && rc=$rb
    grep -h "run id $id is in use by another launch\|two participants" "$TMP/$x$round.err" | tail -n 1 | sed 's/^/  /'
    [ "$rc" -eq 2 ] || fail "round $round, launch $x: exit status $rc, expected 2 (refused)"
    grep -q "in use by another launch\|two participants .*another launch" "$TMP/$x$round.err" \
      || { fail "round $round, launch $x: no message about the other launch"; tail -n 3 "$TMP/$x$round.err" >&2; }
    grep -q '"status": "completed"' "$TMP/$x$round/summary.json" 2>/dev/null \
      && fail "round $round, launch $x: summary.json says completed"
  done
  check_no_leftovers "$id"
done
finish
