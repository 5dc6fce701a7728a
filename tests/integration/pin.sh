#!/usr/bin/env bash
# `hexsim run --pin`: the plant and the controller run on the last CPU the launcher may use,
# every thread of them, and the clock, the arm and the logger on the others; the results are
# those of the same run unpinned. With one CPU there is nothing to place, and it says so.
# With --inprocess it is refused.
source "$(dirname "$0")/lib.sh"

args=(tests/bench/lockstep.yaml --set run.duration=30 --set integrator.kind=rk4 --no-report)
# a CPU list as the kernel writes it ("0-2,5") as one CPU a line
expand_cpus() {
  echo "$1" | tr ',' '\n' | awk -F- '{ for (c = $1; c <= ($2 == "" ? $1 : $2); c++) print c }'
}
cpus=$(expand_cpus "$(taskset -pc $$ | sed 's/.*: //')")
last=$(echo "$cpus" | tail -1)
rest=$(echo "$cpus" | head -n -1 | paste -sd,)

id=$(run_id pin)
"$HEXSIM" run "${args[@]}" --pin --run-id "$id" --out "$TMP/pin" > "$TMP/pin.out" 2> "$TMP/pin.err" &
run=$!; STARTED_PIDS+=($run)

# the run's service processes (not the launcher): pid and executable's name per line
services_of() {
  local pid exe
  for pid in $(service_pids "$1"); do
    exe=$(tr '\0' '\n' < "/proc/$pid/cmdline" 2>/dev/null | head -1)
    case ${exe##*/} in hexsim-*) echo "$pid ${exe##*/}" ;; esac
  done
}

# the CPUs every thread of each service may run on, once all five are up
placed=
for _ in $(seq 1 200); do
  procs=$(services_of "$id")
  [ "$(echo "$procs" | grep -c .)" -ge 5 ] && { placed=1; break; }
  sleep 0.05
done
[ -n "$placed" ] || fail "the five services of the pinned run were not seen running"
while read -r pid name; do
  for t in /proc/"$pid"/task/*; do
    got=$(sed -n 's/^Cpus_allowed_list:\s*//p' "$t/status" 2>/dev/null) || continue
    [ -n "$got" ] || continue
    case $name in
      hexsim-plant|hexsim-controller-*) want=$last ;;
      *) want=$rest ;;
    esac
    [ -z "$rest" ] && want=$last
    # compared CPU by CPU: the kernel writes ranges ("0-2"), the lists here are commas
    got=$(expand_cpus "$got" | paste -sd,)
    [ "$got" = "$want" ] || fail "$name thread ${t##*/} may run on CPUs $got, not $want"
  done
  echo "$name: CPUs $(sed -n 's/^Cpus_allowed_list:\s*//p' "/proc/$pid/status" 2>/dev/null)"
done <<< "$procs"
wait "$run" || { fail "the pinned run failed"; cat "$TMP/pin.err" >&2; }
if [ -n "$rest" ]; then
  grep -q -- "--pin: plant and controller on CPU $last" "$TMP/pin.err" || fail "no line saying where --pin placed them"
else
  grep -q -- "--pin: one CPU only" "$TMP/pin.err" || fail "one CPU: no line saying there was nothing to place"
fi

"$HEXSIM" run "${args[@]}" --quiet --run-id "$(run_id free)" --out "$TMP/free" > /dev/null 2>&1 || fail "the unpinned run failed"
check_same_csvs "$TMP/pin" "$TMP/free"

"$HEXSIM" run "${args[@]}" --pin --inprocess --out "$TMP/ip" > "$TMP/ip.out" 2>&1
rc=$?
[ "$rc" -eq 4 ] || fail "--pin --inprocess exited $rc, expected 4 (a usage error)"
finish
