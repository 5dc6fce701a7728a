#!/usr/bin/env bash
# The deployment of docker/compose.yaml for real: clock, plant, arm, controller
# and logger each in its own container on the internal network 198.18.10.0/24,
# the logger's output on a named volume. The run completes, every container
# exits 0, and state.csv, arm.csv and command.csv are byte-identical to those of
# the same scenario and settings run on loopback on the host (`hexsim run`).
# Then `down -v` leaves no container, network or volume behind.
# With the argument "secure": the same with DDS Security, a set made by
# `hexsim security init --hosts` for the containers' addresses and
# docker/compose.secure.yaml.
source "$(dirname "$0")/lib.sh"
variant=${1:-plain}
ct_setup

duration=3
mh_loopback_run "$(run_id loop)" "$TMP/loop" --set run.duration=$duration

files=()
if [ "$variant" = secure ]; then
  hosts=$(ct_addresses)
  "$HEXSIM" security init "$TMP/sec" --hosts "$hosts" > "$TMP/sec.log" 2>&1 ||
    { cat "$TMP/sec.log" >&2; fail "hexsim security init --hosts $hosts failed"; finish; }
  echo "security set for $hosts"
  export HEXSIM_SECURITY=$TMP/sec
  files=(-f "$ROOT/docker/compose.secure.yaml")
fi

id=$(run_id "ct-$variant")
t0=$(now)
ct_up "$id" "$duration" "${files[@]}"
ct_wait_all 120 "$t0" || fail "containers still running 120 s after the start"
echo "the $variant deployment ended (s after the start of compose-podman up):"
ct_show_ends
for s in "${CT_SERVICES[@]}"; do
  [ "${CT_RC[$s]}" = 0 ] || fail "the $s container exited ${CT_RC[$s]}"
done
out=$(ct_out "$id")
if [ "$variant" = secure ]; then
  for s in "${CT_SERVICES[@]}"; do
    podman inspect --format '{{join .Config.Cmd " "}}' "$(ct_name "$s")" | grep -q -- "--secure $TMP/sec" ||
      fail "the $s container did not run with --secure $TMP/sec"
  done
fi
podman logs "$(ct_name clock)" 2>&1 | grep -q "completed" || fail "no 'completed' line from the clock"
grep -q '"status": "completed"' "$out/summary.json" 2>/dev/null || fail "summary.json on the volume does not say completed"
check_steps "$out/state.csv" 0 10 $((duration * 1000))
check_same_csvs "$out" "$TMP/loop"
[ "$FAILED" -eq 0 ] || ct_show_logs
[ "$FAILED" -eq 0 ] &&
  echo "five containers ($variant): state.csv, arm.csv, command.csv byte-identical to the loopback run ($(md5sum < "$TMP/loop/state.csv" | cut -c1-12)...)"
ct_down_and_check
finish
