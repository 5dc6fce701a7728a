#!/usr/bin/env bash
# A run of the default scenario with DDS Security on (`hexsim run --secure DIR`, every service
# with its own identity and grants) gives CSVs byte-identical to the same run without security.
source "$(dirname "$0")/lib.sh"

run_ok secure --secure "$SET"
run_ok plain
check_same_csvs "$TMP/secure" "$TMP/plain"
check_complete_lines "$TMP/secure"
finish
