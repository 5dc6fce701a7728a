#!/usr/bin/env bash
# `hexsim sweep --slurm` on a real one-node Slurm cluster that this test starts and stops itself
# (tests/cli/slurm-cluster.sh): the grid of tests/cli/sweep.sh as a 3-task job array, waited for
# and collected into a sweep.csv equal row for row to the local sweep's; then a task that fails
# on the cluster (its rows file cannot be written) is named by --collect (exit 2) and, once
# fixed, --resubmit --wait runs it again and the collected sweep.csv is the local one again.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-sweep-slurm.XXXXXX")
. "$ROOT/tests/cli/slurm-cluster.sh"
trap 'slurm_stop; rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
SCEN="$ROOT/scenarios/envelope-payload-speed.yaml"
ARGS=(--set run.duration=1 --grid 'arm.bodies[3].mass=-1,10' --grid run.arm_speed=1:4:2
      --controllers pid,cascade-mp=cascade+cascade.use_massprops=true --no-report)

slurm_start "$TMP/cluster"; rc=$?
[ "$rc" -eq 77 ] && exit 77
[ "$rc" -eq 0 ] || { echo "FAIL: the Slurm cluster did not start" >&2; exit 1; }

"$HEXSIM" sweep "$SCEN" "${ARGS[@]}" -j 2 --out "$TMP/local" > /dev/null || fail "the local sweep failed"

# the array, waited for and collected
"$HEXSIM" sweep "$SCEN" "${ARGS[@]}" --slurm --partition test --tasks 3 --wait --out "$TMP/array" > "$TMP/out" 2> "$TMP/err" \
  || { cat "$TMP/err" >&2; fail "the Slurm sweep failed"; }
cat "$TMP/out" "$TMP/err"
grep -q "Slurm job [0-9]*, array 0-2" "$TMP/err" || fail "no job id and array reported"
grep -q "8 points from 3 tasks" "$TMP/out" || fail "the collection did not gather 8 points from 3 tasks"
[ "$(ls "$TMP/array/tasks" | wc -l)" -eq 3 ] || fail "not one rows file per task"
cmp -s "$TMP/local/sweep.csv" "$TMP/array/sweep.csv" || fail "the collected sweep.csv differs from the local one"

# a task that fails on the cluster: named, then sent again
rm -f "$TMP/array/tasks/task-1.csv" "$TMP/array/sweep.csv"; mkdir "$TMP/array/tasks/task-1.csv"
job=$(sbatch --parsable --array=1 --output="$TMP/array/slurm/task-%a.out" "$TMP/array/slurm/job.sh") \
  || fail "sbatch of the failing task failed"
while [ -n "$(squeue --noheader --format=%i --jobs "$job" 2> /dev/null)" ]; do sleep 0.2; done
grep -q "cannot" "$TMP/array/slurm/task-1.out" || fail "the task whose rows file is a folder did not fail"
"$HEXSIM" sweep --collect "$TMP/array" --no-report > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -eq 2 ] || fail "--collect with a failed task exited $rc, expected 2"
grep -q "task 1 failed: 3 of its 3 points have no row" "$TMP/err" || { cat "$TMP/err" >&2; fail "the failed task was not named"; }
grep -q -- "--resubmit" "$TMP/err" || fail "--collect did not say how to resubmit"
grep -q "task 0 failed\|task 2 failed" "$TMP/err" && fail "a task that succeeded was named failed"
[ -e "$TMP/array/sweep.csv" ] && fail "an incomplete collection wrote sweep.csv"
rmdir "$TMP/array/tasks/task-1.csv"
"$HEXSIM" sweep --collect "$TMP/array" --resubmit --wait --no-report > "$TMP/out" 2> "$TMP/err" \
  || { cat "$TMP/err" >&2; fail "--resubmit --wait failed"; }
grep -q "array 1$" "$TMP/err" || fail "the resubmission was not of task 1 alone"
cmp -s "$TMP/local/sweep.csv" "$TMP/array/sweep.csv" || fail "after the resubmission sweep.csv differs from the local one"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
