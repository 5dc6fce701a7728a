#!/usr/bin/env bash
# A run of the default scenario with DDS Security on (`hexsim run --secure DIR`, every service
# with its own identity and grants) gives CSVs byte-identical to the same run without security;
# so does a secured run whose controller is started by --controller-cmd (it gets --secure too).
source "$(dirname "$0")/lib.sh"

run_ok secure --secure "$SET"
run_ok plain
check_same_csvs "$TMP/secure" "$TMP/plain"
check_complete_lines "$TMP/secure"
svc=$(dirname "$HEXSIM")/services
run_ok secure-cmd --secure "$SET" --controller-cmd "$svc/hexsim-controller-pid"
check_same_csvs "$TMP/secure" "$TMP/secure-cmd"
finish
