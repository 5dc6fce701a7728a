#!/usr/bin/env bash
# A controller on another DDS implementation: the default scenario (hover-arm, 20 s) runs with
# `--controller-cmd` set to the C++ controller on eProsima Fast DDS (services/fastdds), which
# talks to the Cyclone DDS services over the loopback. The run completes; the commands in the
# log are that controller's law, recomputed here from the logged states (derivative on the
# measured climb rate, not the built-in pid's filtered derivative of the error); the vehicle
# stays finite and holds the hover. Then, in a long run, the controller binds no socket outside
# 127.0.0.1, and a SIGKILL of it aborts the run naming the controller (its liveliness reaches
# Cyclone).
# All of it with a passive stranger in the runs' partitions (tests/integration/lurker --writers:
# a reader and a writer of every stream topic, as a bridge has): the controller's start-up
# barrier counts only the plant's own endpoints (their user data `hexsim:plant`), not matches.
# Deterministic: with the lurker there and no plant, the controller still waits for the plant
# (the clock's start-up abort says so); a barrier counting matches has it ready at once.
# The domain is $CONTROLLER_FASTDDS_DOMAIN (default 0); the lurker reads only this test's run ids.
# Skips (77) when the controller is not built (no Fast DDS or fastddsgen: scripts/install-deps).
source "$(dirname "$0")/lib.sh"
DOMAIN=${CONTROLLER_FASTDDS_DOMAIN:-0}

if [ -z "${FASTDDS_CONTROLLER:-}" ] || [ ! -x "$FASTDDS_CONTROLLER" ]; then
  echo "SKIP: hexsim-controller-fastdds is not built (needs libfastrtps-dev, fastddsgen and a C++ compiler: scripts/install-deps)"
  exit 77
fi
command -v ss > /dev/null || { echo "SKIP: ss (iproute2) is missing"; exit 77; }

# the altitude loop's gains, given explicitly so that the check below does not depend on the
# scenario file's values; period 50 steps of 1 ms: the law's dt is 0.05 s
KC=29.3 TI=3.0 TD=1.0 DT=0.05 REF=10
ALT_MAX_ERR=0.3     # m: the hover error allowed (measured 0.151 m over the 20 s)
TILT_MAX=20         # deg: roll and pitch lean against the arm's moving CG (measured 12.7 deg)
args=(scenarios/hover-arm.yaml --no-report --set controller.altitude.kc=$KC
      --set controller.altitude.ti=$TI --set controller.altitude.td=$TD
      --set references.altitude=$REF)

# pid of the Fast DDS controller that `hexsim run` (pid $1) started, waiting (bounded, 10 s) for
# it: the launcher's children, which is quicker than a scan of every process
controller_pid() {
  local pid
  for _ in $(seq 1 200); do
    for pid in $(cat /proc/"$1"/task/*/children 2>/dev/null); do
      grep -q "hexsim-controller-fastdds" "/proc/$pid/cmdline" 2>/dev/null && { echo "$pid"; return; }
    done
    sleep 0.05
  done
}

# ---- the lurker: in every run of this test from here on
lurker_start --writers --run-id "t$$-" --domain "$DOMAIN" || finish

# ---- no plant: the lurker's endpoints must not stand in for the plant's. The clock's barrier
# (6 s) ends before the controller's own start-up bound (20 s), so its message says whom the
# controller waits for
id=$(run_id noplant)
"$FASTDDS_CONTROLLER" --run-id "$id" --domain "$DOMAIN" --startup-timeout 20 > "$TMP/noplant-ctl.log" 2>&1 &
ctl=$!
STARTED_PIDS+=("$ctl")
"$HEXSIM" run "${args[@]}" --only clock --startup-timeout 6 --domain "$DOMAIN" --run-id "$id" \
  --out "$TMP/noplant" > "$TMP/noplant.out" 2> "$TMP/noplant.err"
rc=$?
wait "$ctl"
grep -m1 "not ready" "$TMP/noplant.err"
[ "$rc" -ne 0 ] || fail "a run without a plant exited 0"
grep -q "controller waits for plant" "$TMP/noplant.err" ||
  { fail "the Fast DDS controller did not wait for the plant: it took the lurker's endpoints for the plant's"
    tail -3 "$TMP/noplant.err" >&2; cat "$TMP/noplant-ctl.log" >&2; }
check_no_leftovers "$id"

# ---- the run completes
id=$(run_id fastdds)
out=$TMP/fastdds
"$HEXSIM" run "${args[@]}" --domain "$DOMAIN" --run-id "$id" --out "$out" --controller-cmd "$FASTDDS_CONTROLLER" \
  > "$TMP/stdout" 2> "$TMP/stderr" &
run=$!
STARTED_PIDS+=("$run")
wait "$run"
rc=$?
[ "$rc" -eq 0 ] || { fail "hexsim run exited $rc"; cat "$TMP/stderr" >&2; cat "$out/logs/controller.log" >&2; }
grep -q '"status": "completed"' "$out/summary.json" || fail "summary.json does not say completed"
grep "completed" "$TMP/stdout"
check_steps "$out/state.csv" 0 10 20000
check_steps "$out/command.csv" 0 10 19990
check_complete_lines "$out"
check_no_leftovers "$id"

# ---- the commands are the Fast DDS controller's law: at every update k (ctrl_step = step),
# u_T = trim + KC (e + I / TI - TD climb), e = REF - altitude, I = sum of the earlier e * DT,
# with the trim taken from the first command; the built-in pid's u_T differs by far more
awk -F, -v kc=$KC -v ti=$TI -v td=$TD -v dt=$DT -v ref=$REF '
  FNR == 1 { next }
  FILENAME == ARGV[1] { alt[$1] = $25; climb[$1] = -$24; next }
  $1 != $3 { next }
  {
    e = ref - alt[$1]
    if (n == 0) trim = $4 - kc * (e - td * climb[$1])
    want = trim + kc * (e + integ / ti - td * climb[$1])
    d = $4 - want; if (d < 0) d = -d; if (d > worst) worst = d
    integ += e * dt; n++
  }
  END {
    printf "altitude law: %d updates, largest difference %.3g rad/s\n", n, worst
    exit !(n == 400 && worst < 1e-6)
  }' "$out/state.csv" "$out/command.csv" || fail "the logged u_T is not the Fast DDS controller law"

# ---- the vehicle: every state value finite, altitude within ALT_MAX_ERR of REF, tilt bounded
awk -F, -v ref=$REF -v emax=$ALT_MAX_ERR -v tmax=$TILT_MAX '
  NR == 1 { next }
  {
    for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) { print "not finite: row " NR; bad = 1 }
    e = $25 - ref; if (e < 0) e = -e; if (e > m) m = e
    for (i = 16; i <= 17; i++) { a = $i * 57.29577951; if (a < 0) a = -a; if (a > t) t = a }
  }
  END {
    printf "hover: largest altitude error %.4f m (limit %s), largest roll/pitch %.2f deg (limit %s)\n", m, emax, t, tmax
    exit bad || m > emax || t > tmax
  }' "$out/state.csv" || fail "the vehicle did not hold the hover"

# ---- a long run: the controller's sockets while it runs, then a SIGKILL of it aborts the run
id=$(run_id fastdds-kill)
out=$TMP/kill
"$HEXSIM" run scenarios/hover-arm.yaml --no-report --set run.duration=600 --domain "$DOMAIN" \
  --run-id "$id" --out "$out" \
  --controller-cmd "$FASTDDS_CONTROLLER" > "$TMP/kill.stdout" 2> "$TMP/kill.stderr" &
run=$!
STARTED_PIDS+=("$run")
for _ in $(seq 1 300); do
  [ -f "$out/state.csv" ] && [ "$(wc -l < "$out/state.csv")" -gt 200 ] && break
  sleep 0.1
done
ctl=$(controller_pid "$run")
if [ -z "$ctl" ]; then
  fail "no Fast DDS controller process seen for run $id"
else
  # every UDP socket of the controller is bound to 127.0.0.1 (none to 0.0.0.0 or another address)
  ss -uanp 2>/dev/null | grep "pid=$ctl," > "$TMP/sockets"
  [ -s "$TMP/sockets" ] || fail "no UDP socket of the controller (pid $ctl) seen"
  awk '{ n = split($4, a, ":"); if (a[1] != "127.0.0.1") { print "not loopback: " $0; bad = 1 } } END { exit bad }' \
    "$TMP/sockets" || fail "the Fast DDS controller binds outside 127.0.0.1"
  echo "controller sockets: $(awk '{ printf "%s ", $4 }' "$TMP/sockets")"
  kill -KILL "$ctl"
  for _ in $(seq 1 200); do   # at most 10 s
    kill -0 "$run" 2>/dev/null || break
    sleep 0.05
  done
  if kill -0 "$run" 2>/dev/null; then
    fail "hexsim run still running 10 s after the Fast DDS controller was killed"
  else
    wait "$run"
    rc=$?
    [ "$rc" -eq 2 ] || fail "hexsim run exited $rc after the Fast DDS controller was killed (expected 2)"
  fi
  grep -q 'participant "controller" is gone' "$TMP/kill.stderr" ||
    fail "the abort does not say the controller is gone"
  check_no_leftovers "$id"
fi
lurker_stop
finish
