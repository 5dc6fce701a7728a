#!/usr/bin/env bash
# The distributed run over bad links (5 ms delay, 5 % loss, reordering) still
# completes, with CSVs byte-identical to the loopback run's. DDS's reliable
# delivery repairs the losses; every service reads only the samples of the step
# it needs, so timing cannot change a result.
#
# Where the kernel has sch_netem, tc netem on every host's link: 5 ms delay, 5 %
# loss, a quarter of the packets sent at once and so reordered. Elsewhere the
# userspace impairer (impair.c, $IMPAIR) in the switch, which then routes
# instead of bridging (lib.sh, mh_impair_start): every packet between two hosts
# is dropped with probability 5 %, else delayed 5 ms, and a quarter of those held
# 5 ms longer so that later packets overtake them; the test then also requires
# the impairer's counts to show drops and out-of-order deliveries.
source "$(dirname "$0")/lib.sh"
mh_setup

# is netem there? (tc loads the sch_netem module on demand where it exists)
if tc -n "$MH_SW" qdisc add dev lo root netem delay 1ms 2> "$TMP/tc.err"; then
  tc -n "$MH_SW" qdisc del dev lo root
  mode=netem
  echo "link impairment: tc netem on every host's link"
  for i in 0 1 2; do
    tc -n "${MH_HOSTS[$i]}" qdisc add dev eth0 root netem limit 100000 delay 5ms loss 5% reorder 25% 50% \
      || fail "tc netem on h$((i + 1)) failed"
  done
  tc -n "${MH_HOSTS[0]}" qdisc show dev eth0
else
  mode=impair
  echo "link impairment: the userspace impairer in the switch (no tc netem here: $(tr -d '\n' < "$TMP/tc.err"))"
  mh_impair_start --delay 5 --loss 0.05 --reorder 0.25 --hold 5 --seed 6 2> "$TMP/impair.err" \
    || mh_skip "$(cat "$TMP/impair.err")"
fi

# W = 64: fewer round trips of acknowledgements and grants on the slow links
# (results are the same for every window)
sets=(--set run.duration=3 --window 64)
mh_loopback_run "$(run_id loop)" "$TMP/loop" "${sets[@]}"

id=$(run_id netem)
t0=$(now)
mh_start_all "$id" "$TMP/netem" "${sets[@]}" --startup-timeout 60
mh_wait_all 180 0
echo "distributed run under $mode: $(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }') s"
if [ "$mode" = netem ]; then
  for i in 0 1 2; do
    tc -n "${MH_HOSTS[$i]}" -s qdisc show dev eth0 | sed -n 's/^ *Sent \([0-9]*\) bytes \([0-9]*\) pkt (dropped \([0-9]*\).*/  '"h$((i + 1))"': sent \2 packets, netem dropped \3/p'
  done
else
  mh_impair_stop
  echo "  ${MH_IMPAIR_COUNTS:-impair: no counts}"
  [ "$(mh_impair_count dropped)" -gt 0 ] 2>/dev/null || fail "the impairer dropped no packet"
  [ "$(mh_impair_count reordered)" -gt 0 ] 2>/dev/null || fail "the impairer reordered no packet"
fi
[ "$FAILED" -eq 0 ] || mh_show "$TMP/netem"
grep -q '"status": "completed"' "$TMP/netem-h1/summary.json" 2>/dev/null || fail "summary.json does not say completed"
check_steps "$TMP/netem-h1/state.csv" 0 10 3000
check_same_csvs "$TMP/netem-h1" "$TMP/loop"
[ "$FAILED" -eq 0 ] && echo "state.csv, arm.csv, command.csv: byte-identical to the loopback run"
check_no_leftovers "$id"
finish
