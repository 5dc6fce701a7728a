#!/usr/bin/env bash
# A link cut mid-run (the switch side of one host's veth set down, and kept
# down for longer than the step deadline): the run aborts within the step
# deadline + 2 s, the clock's host names the participants it lost, every
# host's `hexsim run` exits non-zero, and no process is left behind.
#
# usage: link-cut.sh HOST [DEADLINE]
#   HOST      1 (clock, arm, logger), 2 (plant) or 3 (controller): whose link is cut
#   DEADLINE  the clock's step deadline, s (default 5, the shipped default); below
#             the 2 s DDS lease (e.g. 1) the step deadline, not liveliness, ends the run
source "$(dirname "$0")/lib.sh"
host=${1:?usage: link-cut.sh HOST [DEADLINE]}
deadline=${2:-5}
mh_setup

# who the clock's host must name: the participants behind the cut link
case $host in
  1) lost="plant|controller" ;;
  2) lost="plant" ;;
  3) lost="controller" ;;
  *) echo "link-cut.sh: HOST must be 1, 2 or 3" >&2; exit 2 ;;
esac
# the bound: deadline + 2 s. With a deadline below the 2 s DDS lease the clock
# decides at the deadline, but no host can learn that the other side is gone
# (and so leave) before the lease runs out: then the bound is lease + 2 s.
limit=$(awk -v d="$deadline" 'BEGIN { print (d > 2 ? d : 2) + 2 }')

id=$(run_id cut$host)
out=$TMP/cut
mh_start_all "$id" "$out" --set run.duration=600 --deadline "$deadline" --startup-timeout 20

# wait (bounded) until the run is under way: the logger has written rows
for _ in $(seq 1 400); do
  [ -f "$out-h1/state.csv" ] && [ "$(wc -l < "$out-h1/state.csv")" -gt 50 ] && break
  kill -0 "${MH_PID[0]}" 2>/dev/null || break
  sleep 0.05
done
[ -f "$out-h1/state.csv" ] && [ "$(wc -l < "$out-h1/state.csv")" -gt 50 ] \
  || { fail "the distributed run did not get under way"; mh_show "$out"; finish; }

t0=$(now)
ip -n "$MH_SW" link set "p$host" down
echo "cut the link of h$host (${MH_ONLY[$((host - 1))]}); step deadline $deadline s, limit $limit s"
ended=(0 0 0)
rcs=(- - -)
while :; do
  t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }')
  for i in 0 1 2; do
    if [ "${ended[$i]}" = 0 ] && ! kill -0 "${MH_PID[$i]}" 2>/dev/null; then
      wait "${MH_PID[$i]}"
      rcs[$i]=$?
      ended[$i]=$t
      echo "h$((i + 1)) (${MH_ONLY[$i]}): hexsim run exited ${rcs[$i]}, $t s after the cut"
    fi
  done
  [ "${ended[0]}" != 0 ] && [ "${ended[1]}" != 0 ] && [ "${ended[2]}" != 0 ] && break
  awk -v t="$t" -v l="$limit" 'BEGIN { exit !(t > l + 5) }' && break    # bounded: give up
  sleep 0.05
done
# keep the link down for longer than the deadline, then mend it
while awk -v a="$t0" -v b="$(now)" -v d="$deadline" 'BEGIN { exit !(b - a < d + 0.5) }'; do
  sleep 0.1
done
ip -n "$MH_SW" link set "p$host" up

for i in 0 1 2; do
  if [ "${ended[$i]}" = 0 ]; then
    fail "hexsim run on h$((i + 1)) still running $limit s + 5 s after the cut"
  else
    awk -v t="${ended[$i]}" -v l="$limit" 'BEGIN { exit !(t <= l) }' \
      || fail "h$((i + 1)) took ${ended[$i]} s to end (limit $limit s)"
    [ "${rcs[$i]}" != 0 ] || fail "hexsim run on h$((i + 1)) exited 0 after the cut"
  fi
done
echo "abort time (cut to the clock host's exit): ${ended[0]} s"
grep -E "abort" "$out-h1.stderr" | sed 's/^/  h1: /'
grep -qE "aborted.*($lost)" "$out-h1.stderr" \
  || fail "the clock's host does not name the lost participant(s) ($lost)"
if awk -v d="$deadline" 'BEGIN { exit !(d < 2) }'; then
  grep -q "step deadline" "$out-h1.stderr" || fail "the abort does not come from the step deadline"
fi
grep -q '"status": "aborted"' "$out-h1/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
check_complete_lines "$out-h1"
[ "$FAILED" -eq 0 ] || mh_show "$out"
check_no_leftovers "$id"
finish
