#!/usr/bin/env bash
# `hexsim run --inprocess` (common/cosim/hx_cosim: the services' own step functions,
# called in the protocol's order in one process) writes byte-identical CSVs to
# a distributed run of the same scenario: the default scenario (controller at
# 20 Hz), the controller at every step, and a run whose controller period does
# not divide the log period and whose last step is not logged, in strict
# lock-step (W = 1) and with a wide window; and in wind (steady, a gust, moderate Dryden
# turbulence: a function of time and the seed, the same in every process).
source "$(dirname "$0")/lib.sh"

# same_as_inprocess NAME SCENARIO [--set K=V]... -- [hexsim run options]
same_as_inprocess() {
  local name=$1 scenario=$2 sets=() run=()
  shift 2
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do sets+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  run=("$@")
  if ! "$HEXSIM" run "$scenario" "${sets[@]}" "${run[@]}" --run-id "$(run_id "$name")" \
      --out "$TMP/$name-dds" --quiet > /dev/null 2> "$TMP/err-$name-dds"; then
    fail "$name: the distributed run failed"
    cat "$TMP/err-$name-dds" >&2
    return
  fi
  if ! "$HEXSIM" run --inprocess --no-report --quiet "$scenario" "${sets[@]}" \
      --out "$TMP/$name-inprocess" > /dev/null 2> "$TMP/err-$name-inprocess"; then
    fail "$name: the in-process run failed"
    cat "$TMP/err-$name-inprocess" >&2
    return
  fi
  check_same_csvs "$TMP/$name-dds" "$TMP/$name-inprocess"
}

same_as_inprocess default scenarios/hover-arm.yaml --set run.duration=2
same_as_inprocess every-step tests/bench/lockstep.yaml --set run.duration=1 -- --window 1
same_as_inprocess uneven scenarios/hover-arm.yaml --set run.duration=0.505 \
  --set controller.period=7 -- --window 64
same_as_inprocess wind scenarios/hover-arm.yaml --set run.duration=2 \
  --set 'plant.wind={steady: [2, 1, 0], turbulence: {level: moderate}, gusts: [{start: 0.5, length: 0.5, amplitude: [0, 3, 0]}]}'
finish
