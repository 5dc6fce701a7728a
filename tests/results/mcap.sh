#!/usr/bin/env bash
# `hexsim run --mcap` and `hexsim export DIR --mcap` write the same MCAP file of a run, and the MCAP
# project's own reader (@mcap/core) and Foxglove's message schemas (@foxglove/schemas) accept it:
# every record with its CRCs, the counts, schemas, timestamps, the frame tree and the scene.
source "$(dirname "$0")/../integration/lib.sh"
: "${NPM_DIR:?NPM_DIR must name the folder for the npm packages}"
bash tests/results/npm-setup.sh "$NPM_DIR" || { fail "npm packages not installed"; finish; }
export NODE_PATH=$NPM_DIR/node_modules

check() {   # check DIR FILE: the reader's verdict on FILE of the run in DIR
  python3 - "$1" > "$TMP/expect.json" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = lambda f: sum(1 for _ in open(f"{d}/{f}")) - 1
import re
text = open(f"{d}/scenario.yaml").read()
joints = re.findall(r"^  joints:\n((?:    .*\n)+)", text, re.M)
names = re.findall(r"^  - name: (\S+)", text, re.M)
summary = json.load(open(f"{d}/summary.json"))
n_states = rows("state.csv")
# the arm's joints and bodies from the loaded scenario, by the section they are in
sec = {}
cur = None
for line in text.splitlines():
    m = re.match(r"^(\w+):", line)
    if m: cur = m.group(1)
    m = re.match(r"^  (\w+):\s*$", line)
    if m and cur == "arm": sub = m.group(1)
    m = re.match(r"^  - name: (\S+)", line)
    if m and cur == "arm": sec.setdefault(sub, []).append(m.group(1))
jn = sec.get("joints", [])
frames = ["map>world", "world>airframe"] + [
    f"{'airframe' if i == 0 else 'arm/' + jn[i - 1]}>arm/{j}" for i, j in enumerate(jn)]
first = next(csv.DictReader(open(f"{d}/state.csv")))
print(json.dumps({
    "topics": {
        "/hexsim/state": {"schema": "hexsim.VehicleState", "count": n_states},
        "/hexsim/command": {"schema": "hexsim.ActuatorCommand", "count": rows("command.csv")},
        "/hexsim/arm": {"schema": "hexsim.ArmState", "count": rows("arm.csv")},
        "/tf": {"schema": "foxglove.FrameTransform", "count": n_states * (2 + len(jn))},
        "/scene": {"schema": "foxglove.SceneUpdate", "count": 1},
    },
    "end_ns": round(summary["sim_time_s"] * 1e9),
    "frames": frames,
    "z0": float(first["pos_o_z[m]"]),
    "entities": 1 + len(sec.get("bodies", [])),
}))
PY
  node tests/results/mcap-check.cjs "$2" "$TMP/expect.json"
}

"$HEXSIM" run scenarios/hover-arm.yaml --inprocess --quiet --no-report --mcap --out "$TMP/ip" \
  > "$TMP/ip.out" 2>&1 || fail "run --mcap failed: $(tail -3 "$TMP/ip.out")"
[ -s "$TMP/ip/run.mcap" ] || fail "run --mcap wrote no run.mcap"
check "$TMP/ip" "$TMP/ip/run.mcap" || fail "the reader rejects run --mcap's file"
"$HEXSIM" export "$TMP/ip" --mcap --out "$TMP/again.mcap" > /dev/null || fail "export failed"
cmp -s "$TMP/ip/run.mcap" "$TMP/again.mcap" || fail "export and run --mcap differ"

# over DDS, a short run, exported afterwards
id=$(run_id mcap)
"$HEXSIM" run scenarios/hover-arm.yaml --quiet --no-report --set run.duration=2 --run-id "$id" \
  --out "$TMP/dds" > "$TMP/dds.out" 2>&1 || fail "run failed: $(tail -3 "$TMP/dds.out")"
"$HEXSIM" export "$TMP/dds" --mcap > /dev/null || fail "export of the DDS run failed"
check "$TMP/dds" "$TMP/dds/run.mcap" || fail "the reader rejects the DDS run's file"

# a damaged file is rejected: one byte flipped (in the data section: its CRC no longer matches)
cp "$TMP/ip/run.mcap" "$TMP/bad.mcap"
printf '\x55' | dd of="$TMP/bad.mcap" bs=1 seek=6000 conv=notrunc status=none
check "$TMP/ip" "$TMP/bad.mcap" > "$TMP/bad.out" 2>&1 && fail "a damaged file passed the reader"
"$HEXSIM" export "$TMP/nowhere" --mcap > /dev/null 2>&1 && fail "export of a missing folder succeeded"
finish
