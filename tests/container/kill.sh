#!/usr/bin/env bash
# A fault through the container engine (usage: kill.sh SERVICE, default
# controller): `podman kill` (SIGKILL) of that service's container mid-run.
# The clock aborts the run within the step deadline + 2 s (7 s; the deadline
# is the default 5 s), naming the service; every container has exited by then,
# the clock's and the remaining services' with a non-zero status; the logger's
# files on the volume hold whole rows, step after step; summary.json says
# aborted and names the service (unless the logger itself was killed). Then
# `down -v` leaves no container, network or volume behind. Prints the abort time.
source "$(dirname "$0")/lib.sh"
victim=${1:-controller}
limit=7
ct_setup

id=$(run_id "ct-kill-$victim")
ct_up "$id" 600
ct_wait_under_way "$id" || finish
out=$(ct_out "$id")

t0=$(now)
podman kill "$(ct_name "$victim")" > /dev/null || fail "podman kill of the $victim's container failed"
ct_wait_all $((limit + 5)) "$t0" || fail "containers still running $((limit + 5)) s after the kill"
echo "podman kill of the $victim's container; every container's end (s after the kill):"
ct_show_ends
echo "abort time: the clock's container exited ${CT_END[clock]} s after podman kill of the $victim (limit $limit s)"
[ "${CT_RC[$victim]}" = 137 ] || fail "the $victim's container exited ${CT_RC[$victim]}, not 137 (SIGKILL)"
for s in "${CT_SERVICES[@]}"; do
  [ "${CT_END[$s]}" = - ] && continue
  awk -v t="${CT_END[$s]}" -v l="$limit" 'BEGIN { exit !(t <= l) }' || fail "the $s container took ${CT_END[$s]} s to end (limit $limit s)"
  [ "$s" = "$victim" ] || [ "${CT_RC[$s]}" != 0 ] || fail "the $s container exited 0 after the $victim was killed"
done
want=$victim
[ "$victim" = clock ] && want="the clock"
if [ "$victim" != clock ]; then
  podman logs "$(ct_name clock)" 2>&1 | grep "abort" | sed 's/^/  clock: /'
  podman logs "$(ct_name clock)" 2>&1 | grep -q "abort.*$victim" || fail "the clock's output does not name the $victim"
fi
if [ "$victim" != logger ]; then
  grep -q '"status": "aborted"' "$out/summary.json" 2>/dev/null || fail "summary.json does not say aborted"
  grep -q "\"abort_reason\": \".*$want" "$out/summary.json" 2>/dev/null || fail "summary.json's abort_reason does not name $want"
  grep -o '"abort_reason": .*' "$out/summary.json" | sed 's/^/  summary.json: /'
fi
check_contiguous "$out"
check_complete_lines "$out"
[ "$FAILED" -eq 0 ] || ct_show_logs
ct_down_and_check
finish
