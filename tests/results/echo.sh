#!/usr/bin/env bash
# `hexsim echo TOPIC --run-id ID` prints a running co-simulation's samples: started before a run
# over DDS, it prints the VehicleStates the plant wrote (JSON Lines, the same numbers as
# state.csv, from the first step discovery lets it see on; read best-effort, so one may be lost,
# never invented), logged states of
# PlantRecords, and RunStatus up to "completed", then exits 0; the run it watched is
# byte-identical to the same run in process. No run: exit 1 after
# --timeout; an unknown topic: exit 4 (a usage error).
source "$(dirname "$0")/../integration/lib.sh"
id=$(run_id echo)
"$HEXSIM" echo VehicleState --run-id "$id" --json > "$TMP/vs.jsonl" 2> "$TMP/vs.err" &
p1=$!; STARTED_PIDS+=("$p1")
"$HEXSIM" echo RunStatus --run-id "$id" > "$TMP/status.txt" 2> "$TMP/status.err" &
p2=$!; STARTED_PIDS+=("$p2")
"$HEXSIM" echo PlantRecords --run-id "$id" --json --count 25 > "$TMP/rec.jsonl" 2> "$TMP/rec.err" &
p3=$!; STARTED_PIDS+=("$p3")
sleep 1   # the readers are there before the run starts
"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=5 --run-id "$id" --out "$TMP/run" --quiet \
  --no-report > "$TMP/run.out" 2>&1 || fail "the watched run failed: $(tail -3 "$TMP/run.out")"
for p in "$p1" "$p2" "$p3"; do
  wait "$p" || fail "hexsim echo (pid $p) exited $?: $(cat "$TMP"/*.err)"
done

python3 - "$TMP" <<'PY' || fail "what hexsim echo printed is not the run's samples"
import csv, json, sys
tmp = sys.argv[1]
bad = []
vs = [json.loads(l) for l in open(f"{tmp}/vs.jsonl")]
rows = {int(r["step[-]"]): r for r in csv.DictReader(open(f"{tmp}/run/state.csv"))}
steps = [v["step"] for v in vs]
# the controller answers every 50 steps (controller.period) over 5000 steps. echo's reader is
# matched by the plant's writer only once discovery has told the plant of it, which the run does
# not wait for (echo is no participant): under load the first steps can go by before that (seen:
# the first 1,050). From its first sample on it sees the rest, read best-effort, so a sample may
# be lost, but none is invented, repeated or out of order, and the last state, 4950, is there
want = set(range(0, 5000, 50))
first = steps[0] if steps else 5000
from_first = [k for k in want if k >= first]
if (not set(steps) <= want or steps != sorted(set(steps)) or not steps or steps[-1] != 4950
        or len(steps) < 0.8 * len(from_first) or first > 2500):
    bad.append(f"VehicleState steps {steps[:3]}..{steps[-3:]} ({len(steps)}), expected 0, 50, .., 4950 "
               f"(from the first one seen on)")
for v in vs:
    r = rows.get(v["step"])
    if r and (float(r["altitude[m]"]) != v["altitude"] or float(r["roll[rad]"]) != v["euler"][0]):
        bad.append(f"step {v['step']}: altitude {v['altitude']} != state.csv {r['altitude[m]']}")
        break
rec = [json.loads(l) for l in open(f"{tmp}/rec.jsonl")]
rs = [r["step"] for r in rec]
if len(rec) != 25 or rs != sorted(set(rs)) or any(k % 10 for k in rs):
    bad.append(f"PlantRecords: {len(rec)} lines, steps {[r['step'] for r in rec][:5]}")
status = open(f"{tmp}/status.txt").read().splitlines()
if not status or 'state "completed"' not in status[-1] or "step 5000" not in status[-1]:
    bad.append(f"RunStatus ends with {status[-1:]}")
print(f"VehicleState {len(vs)} lines from step {first}, PlantRecords {len(rec)}, RunStatus {len(status)}")
print("\n".join(bad))
sys.exit(1 if bad else 0)
PY

# watching changes nothing: the same numbers as the run in process
"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=5 --inprocess --out "$TMP/ip" --quiet \
  --no-report > /dev/null 2>&1 || fail "in-process run failed"
for f in state.csv arm.csv command.csv; do
  cmp -s "$TMP/run/$f" "$TMP/ip/$f" || fail "the watched run's $f differs from the in-process run's"
done

"$HEXSIM" echo VehicleState --run-id "$(run_id nobody)" --timeout 1 > /dev/null 2> "$TMP/none.err"
[ $? -eq 1 ] && grep -q "no VehicleState sample of run" "$TMP/none.err" || fail "no run: not exit 1 with a message"
"$HEXSIM" echo NoSuchTopic --run-id x > /dev/null 2>&1
[ $? -eq 4 ] || fail "an unknown topic is not a usage error (exit 4)"
check_no_leftovers "$id"
finish
