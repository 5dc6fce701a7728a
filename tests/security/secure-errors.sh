#!/usr/bin/env bash
# --secure refuses what cannot work, at once and naming the file: with --dds-config, a folder
# without the service's configuration, and a certificate Cyclone's security plugins reject.
source "$(dirname "$0")/lib.sh"
svc=$(dirname "$HEXSIM")/services

# expect NAME STATUS PATTERN COMMAND...: COMMAND exits STATUS and its stderr matches PATTERN
expect() {
  local name=$1 status=$2 pattern=$3 rc
  shift 3
  timeout 20 "$@" > "$TMP/$name.out" 2> "$TMP/$name.err"; rc=$?
  [ "$rc" -eq "$status" ] || { fail "$name: exit status $rc, expected $status"; cat "$TMP/$name.err" >&2; }
  grep -q -- "$pattern" "$TMP/$name.err" || { fail "$name: no message matching '$pattern'"; cat "$TMP/$name.err" >&2; }
}

expect run-both 4 "exclude each other" \
  "$HEXSIM" run "${SCEN[@]}" --secure "$SET" --dds-config config/cyclonedds-loopback.xml --out "$TMP/o1"
expect run-nodir 1 "$TMP/none/launcher.xml" "$HEXSIM" run "${SCEN[@]}" --secure "$TMP/none" --out "$TMP/o2"
expect plant-both 1 "exclude each other" \
  "$svc/hexsim-plant" --secure "$SET" --dds-config config/cyclonedds-loopback.xml --run-id "$(run_id x)"
mkdir -p "$TMP/partial" && cp "$SET/clock.xml" "$TMP/partial/"
expect plant-nofile 1 "$TMP/partial/plant.xml" "$svc/hexsim-plant" --secure "$TMP/partial" --run-id "$(run_id x)"

# a certificate that is not one: Cyclone refuses the identity and the service says so
mkdir -p "$TMP/badcert"
echo "not a certificate" > "$TMP/badcert/junk.pem"
sed "s|<IdentityCertificate>file:[^<]*<|<IdentityCertificate>file:$TMP/badcert/junk.pem<|" \
  "$SET/plant.xml" > "$TMP/badcert/plant.xml"
grep -q "junk.pem" "$TMP/badcert/plant.xml" || fail "could not make the bad-certificate configuration"
expect plant-badcert 1 "DDS Security did not initialise with $TMP/badcert/plant.xml as plant" \
  "$svc/hexsim-plant" --secure "$TMP/badcert" --run-id "$(run_id x)"

# a signed document altered after signing: the file is named, not only the configuration
for doc in permissions governance; do
  mkdir -p "$TMP/tampered-$doc"
  cp "$SET"/* "$TMP/tampered-$doc/"
  sed -i "s|file:[^<]*/|file:$TMP/tampered-$doc/|" "$TMP/tampered-$doc"/*.xml
  sed -i '0,/<\/dds>/s//<!-- altered --><\/dds>/' "$TMP/tampered-$doc/$doc.p7s"
  cmp -s "$SET/$doc.p7s" "$TMP/tampered-$doc/$doc.p7s" && fail "could not alter $doc.p7s"
  expect "run-tampered-$doc" 1 "$TMP/tampered-$doc/$doc.p7s: its signature does not verify" \
    "$HEXSIM" run "${SCEN[@]}" --secure "$TMP/tampered-$doc" --out "$TMP/o-$doc"
done
finish
