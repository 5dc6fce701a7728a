#!/usr/bin/env bash
# `podman stop` of all five containers at once, mid-run: each service ends by
# itself on the SIGTERM (none needs the SIGKILL podman sends after its 10 s
# timeout: no exit status 137), every container has exited within that
# timeout, and the logger's files on the volume hold whole rows, step after
# step, up to where they end. Then `down -v` leaves no container, network or
# volume behind.
source "$(dirname "$0")/lib.sh"
timeout=10
ct_setup

id=$(run_id ct-stop)
ct_up "$id" 600
ct_wait_under_way "$id" || finish
out=$(ct_out "$id")

names=()
for s in "${CT_SERVICES[@]}"; do names+=("$(ct_name "$s")"); done
t0=$(now)
podman stop -t "$timeout" "${names[@]}" > /dev/null || fail "podman stop failed"
ct_wait_all $((timeout + 5)) "$t0" || fail "containers still running $((timeout + 5)) s after podman stop"
echo "podman stop -t $timeout of all five containers; their ends (s after the stop):"
ct_show_ends
for s in "${CT_SERVICES[@]}"; do
  [ "${CT_END[$s]}" = - ] && continue
  [ "${CT_RC[$s]}" != 137 ] || fail "the $s container was killed (137): it did not end on SIGTERM"
  awk -v t="${CT_END[$s]}" -v l="$timeout" 'BEGIN { exit !(t < l) }' || fail "the $s container took ${CT_END[$s]} s to end"
done
podman logs "$(ct_name clock)" 2>&1 | grep -E "interrupt|abort" | sed 's/^/  clock: /'
check_contiguous "$out"
check_complete_lines "$out"
[ "$FAILED" -eq 0 ] || ct_show_logs
ct_down_and_check
finish
