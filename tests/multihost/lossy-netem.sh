#!/usr/bin/env bash
# The distributed run over bad links: tc netem on every host's link (5 ms
# delay, 5 % loss, a quarter of the packets sent at once and so reordered)
# still completes, with CSVs byte-identical to the loopback run's. DDS's
# reliable delivery repairs the losses; every service reads only the samples
# of the step it needs, so timing cannot change a result.
# Skips (exit 77) where the kernel has no netem queueing discipline.
source "$(dirname "$0")/lib.sh"
mh_setup

# is netem there? (tc loads the sch_netem module on demand where it exists)
if ! tc -n "$MH_SW" qdisc add dev lo root netem delay 1ms 2> "$TMP/tc.err"; then
  mh_skip "tc netem is not available (kernel without sch_netem: $(tr -d '\n' < "$TMP/tc.err"))"
fi
tc -n "$MH_SW" qdisc del dev lo root

for i in 0 1 2; do
  tc -n "${MH_HOSTS[$i]}" qdisc add dev eth0 root netem limit 100000 delay 5ms loss 5% reorder 25% 50% \
    || fail "tc netem on h$((i + 1)) failed"
done
tc -n "${MH_HOSTS[0]}" qdisc show dev eth0

# W = 64: fewer round trips of acknowledgements and grants on the slow links
# (results are the same for every window)
sets=(--set run.duration=1 --window 64)
mh_loopback_run "$(run_id loop)" "$TMP/loop" "${sets[@]}"

id=$(run_id netem)
t0=$(now)
mh_start_all "$id" "$TMP/netem" "${sets[@]}" --startup-timeout 60
mh_wait_all 180 0
echo "distributed run under netem: $(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }') s"
for i in 0 1 2; do
  tc -n "${MH_HOSTS[$i]}" -s qdisc show dev eth0 | sed -n 's/^ *Sent \([0-9]*\) bytes \([0-9]*\) pkt (dropped \([0-9]*\).*/  '"h$((i + 1))"': sent \2 packets, netem dropped \3/p'
done
[ "$FAILED" -eq 0 ] || mh_show "$TMP/netem"
grep -q '"status": "completed"' "$TMP/netem-h1/summary.json" 2>/dev/null || fail "summary.json does not say completed"
check_same_csvs "$TMP/netem-h1" "$TMP/loop"
check_no_leftovers "$id"
finish
