#!/usr/bin/env bash
# `hexsim security init`: a complete DDS Security set whose keys are owner-only, whose identities
# verify against its CA, whose governance and permissions are signed by it, where only the
# controller may publish ActuatorCommand and only the plant VehicleState, and which is not
# overwritten without --force. Skipped (77) without openssl.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
command -v openssl > /dev/null || { echo "SKIP: no openssl (scripts/install-deps installs it)"; exit 77; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-security.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
SERVICES="clock plant arm controller logger launcher"
D="$TMP/set"

"$HEXSIM" security --help | grep -q "usage: hexsim security init DIR" || fail "security --help"
"$HEXSIM" security init "$D" > "$TMP/out" 2> "$TMP/err" || { cat "$TMP/err"; fail "security init failed"; }
[ -s "$TMP/err" ] && { cat "$TMP/err"; fail "security init wrote to stderr"; }

for f in ca.pem ca_key.pem governance.xml governance.p7s permissions.xml permissions.p7s; do
  [ -s "$D/$f" ] || fail "$f missing"
done
for s in $SERVICES; do
  for f in "$s.pem" "${s}_key.pem" "$s.xml"; do [ -s "$D/$f" ] || fail "$f missing"; done
done

for k in "$D"/*_key.pem; do
  [ "$(stat -c %a "$k")" = 600 ] || fail "$(basename "$k") has mode $(stat -c %a "$k"), not 600"
done

for s in $SERVICES; do
  openssl verify -CAfile "$D/ca.pem" "$D/$s.pem" > /dev/null 2>&1 || fail "$s.pem does not verify against ca.pem"
  openssl x509 -in "$D/$s.pem" -noout -subject | grep -q "CN *= *hexsim-$s\$" || fail "$s.pem subject is not CN=hexsim-$s"
  grep -q "<IdentityCertificate>file:$(cd "$D" && pwd -P)/$s.pem<" "$D/$s.xml" || fail "$s.xml does not name its certificate"
  grep -q '<NetworkInterface address="127.0.0.1"/>' "$D/$s.xml" || fail "$s.xml is not loopback-only"
done

for doc in governance permissions; do
  openssl smime -verify -in "$D/$doc.p7s" -CAfile "$D/ca.pem" -out "$TMP/$doc.out" > /dev/null 2>&1 \
    || fail "$doc.p7s does not verify against ca.pem"
  grep -q "<dds" "$TMP/$doc.out" || fail "$doc.p7s does not hold the document"
done
grep -q "<allow_unauthenticated_participants>false<" "$D/governance.xml" || fail "governance allows unauthenticated participants"
grep -q "<enable_join_access_control>true<" "$D/governance.xml" || fail "governance: no join access control"
grep -q "<data_protection_kind>ENCRYPT<" "$D/governance.xml" || fail "governance: data not encrypted"

# the grants whose <publish> lists a topic, from the permissions document
publishers() {
  awk -v t="<topic>$1</topic>" '
    /<grant name=/ { g = $0; sub(/.*name="/, "", g); sub(/".*/, "", g) }
    /<publish>/ { p = 1 } /<\/publish>/ { p = 0 }
    p && index($0, t) { print g }' "$D/permissions.xml" | sort -u | tr '\n' ' '
}
[ "$(publishers hexsim_ActuatorCommand)" = "hexsim-controller " ] \
  || fail "ActuatorCommand publishers: '$(publishers hexsim_ActuatorCommand)', expected only hexsim-controller"
[ "$(publishers hexsim_VehicleState)" = "hexsim-plant " ] \
  || fail "VehicleState publishers: '$(publishers hexsim_VehicleState)', expected only hexsim-plant"
[ "$(grep -c '<partition>hexsim\.\*</partition>' "$D/permissions.xml")" -gt 0 ] || fail "no hexsim.* partition"

before=$(md5sum "$D/ca.pem")
"$HEXSIM" security init "$D" > /dev/null 2> "$TMP/err"; rc=$?
[ "$rc" -ne 0 ] || fail "a second init without --force succeeded"
grep -q -- "--force" "$TMP/err" || fail "the refusal does not mention --force"
[ "$(md5sum "$D/ca.pem")" = "$before" ] || fail "the refused init changed ca.pem"
"$HEXSIM" security init "$D" --force > /dev/null 2>&1 || fail "init --force failed"
[ "$(md5sum "$D/ca.pem")" != "$before" ] || fail "init --force kept the old CA"
openssl verify -CAfile "$D/ca.pem" "$D/plant.pem" > /dev/null 2>&1 || fail "plant.pem after --force"

"$HEXSIM" security init > /dev/null 2>&1; [ $? -eq 4 ] || fail "init without DIR is not a usage error"
"$HEXSIM" security init "$TMP/h" --hosts 10.0.0.1,10.0.0.2 > /dev/null 2>&1 || fail "init --hosts failed"
grep -q '<Peer address="10.0.0.2"/>' "$TMP/h/arm.xml" || fail "--hosts peers not in arm.xml"
"$HEXSIM" security init "$TMP/bad" --hosts 'a b' > /dev/null 2>&1; [ $? -eq 4 ] || fail "--hosts 'a b' accepted"

# Cyclone loads the security plugins with a generated configuration and enforces the grants:
# only the controller may write ActuatorCommand, only the plant VehicleState.
probe() { # SERVICE TOPIC: the probe's exit status with DIR/SERVICE.xml
  CYCLONEDDS_URI="file://$(cd "$D" && pwd -P)/$1.xml" timeout 10 "$SECURITY_PROBE" "$2" > "$TMP/probe" 2>&1
}
if [ -n "${SECURITY_PROBE:-}" ]; then
  probe controller hexsim_ActuatorCommand || { cat "$TMP/probe"; fail "controller cannot write ActuatorCommand under security"; }
  probe plant hexsim_VehicleState || { cat "$TMP/probe"; fail "plant cannot write VehicleState under security"; }
  probe plant hexsim_ActuatorCommand; [ $? -eq 3 ] || { cat "$TMP/probe"; fail "plant's ActuatorCommand writer was not refused"; }
  probe controller hexsim_VehicleState; [ $? -eq 3 ] || { cat "$TMP/probe"; fail "controller's VehicleState writer was not refused"; }
  probe logger hexsim_VehicleState; [ $? -eq 2 ] || { cat "$TMP/probe"; fail "logger's VehicleState topic was not refused"; }
fi

[ "$FAILED" -eq 0 ] && echo "security: all checks passed"
exit "$FAILED"
