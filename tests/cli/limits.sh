#!/usr/bin/env bash
# The scenario loader's limits (docs/scenario.md, "Limits"): inputs that would cost gigabytes,
# read forever or wait forever are refused at once with "FILE:LINE: KEY: message" naming the
# limit. The inputs are generated here (the large ones are not committed). Each load runs under
# a bound of memory (ulimit -v) and time (timeout), so a loader without the limits fails this
# test instead of exhausting the machine: the alias bomb alone needs 2 GB, the 20 MB file about
# as much, /dev/zero all there is, and the FIFO never returns.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
cd "$(dirname "$0")/../.."
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-limits.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
BASE="$PWD/scenarios/hover-arm.yaml"
MEM_KB=524288     # 512 MiB of address space for each load
SECONDS_MAX=20    # a hang is a failure, not a wait

# load FILE with hexsim massprops under the bounds; expect exit 1 and the exact message
expect_refusal() {
  local file=$1 want=$2
  (ulimit -v "$MEM_KB"; exec timeout "$SECONDS_MAX" "$HEXSIM" massprops "$file") > /dev/null 2> "$TMP/err"
  local rc=$?
  [ "$rc" -eq 1 ] || fail "$file: exit status $rc, expected 1 (124: the time bound; 137 or a crash: memory)"
  grep -qxF -- "$want" "$TMP/err" || { fail "$file: did not say: $want"; sed 's/^/  got: /' "$TMP/err" | cut -c1-300 >&2; }
}

# aliases: seven nested levels of ten (2.09 GB expanded without a limit)
{
  echo "base: $BASE"
  echo "bomb:"
  echo "  l0: &l0 [x, x, x, x, x, x, x, x, x, x]"
  for k in 1 2 3 4 5 6; do
    printf '  l%d: &l%d [*l%d' "$k" "$k" "$((k - 1))"
    for _ in 2 3 4 5 6 7 8 9 10; do printf ', *l%d' "$((k - 1))"; done
    echo "]"
  done
} > "$TMP/alias.yaml"
expect_refusal "$TMP/alias.yaml" "$TMP/alias.yaml:6: bomb.l3[7]: aliases expand to more than the limit of 10000 nodes"

# size: 20 MB with one bad key; refused by its size before it is read
{
  echo "base: $BASE"
  printf 'bogus: ['
  yes '0, ' | head -n 6666666 | tr -d '\n'
  echo "0]"
} > "$TMP/big.yaml"
expect_refusal "$TMP/big.yaml" \
  "$TMP/big.yaml:0: (file): $(stat -c %s "$TMP/big.yaml") bytes, more than the limit of 262144 bytes"

# nodes: under the size limit, over the node limit
{
  echo "base: $BASE"
  printf 'bogus: ['
  yes '0,' | head -n 120000 | tr -d '\n'
  echo "0]"
} > "$TMP/nodes.yaml"
expect_refusal "$TMP/nodes.yaml" "$TMP/nodes.yaml:2: bogus[99997]: more than the limit of 100000 YAML nodes"

# nesting and keys of one mapping
{ echo "base: $BASE"; printf 'bogus: %s%s\n' "$(printf '[%.0s' $(seq 70))" "$(printf ']%.0s' $(seq 70))"; } > "$TMP/deep.yaml"
expect_refusal "$TMP/deep.yaml" \
  "$TMP/deep.yaml:2: bogus$(for _ in $(seq 63); do printf '[0]'; done): more than the limit of 64 nested levels"
{ echo "base: $BASE"; echo "bogus:"; seq 0 1000 | sed 's/.*/  k&: 0/'; } > "$TMP/keys.yaml"
expect_refusal "$TMP/keys.yaml" "$TMP/keys.yaml:1003: bogus.k1000: more than the limit of 1000 keys in one mapping"

# only regular files: a device (read until memory runs out), a FIFO (waits for a writer
# forever), a directory; as the file named and as a base
printf 'base: /dev/zero\n' > "$TMP/zero.yaml"
expect_refusal "$TMP/zero.yaml" "$TMP/zero.yaml:1: base: '/dev/zero': not a regular file (a character device)"
mkfifo "$TMP/fifo"
printf 'base: fifo\n' > "$TMP/fifo.yaml"
expect_refusal "$TMP/fifo.yaml" "$TMP/fifo.yaml:1: base: '$TMP/fifo': not a regular file (a FIFO)"
expect_refusal "$TMP/fifo" "$TMP/fifo:0: (file): not a regular file (a FIFO)"
expect_refusal /dev/zero "/dev/zero:0: (file): not a regular file (a character device)"
mkdir "$TMP/dir"
expect_refusal "$TMP/dir" "$TMP/dir:0: (file): not a regular file (a directory)"

# every shipped scenario and test file is well within the limits: each loads (or fails on
# its own error, never on a limit)
for f in scenarios/*.yaml tests/bad/*.yaml tests/cli/*.yaml; do
  (ulimit -v "$MEM_KB"; exec timeout "$SECONDS_MAX" "$HEXSIM" massprops "$f") > /dev/null 2> "$TMP/err"
  [ "$f" = tests/bad/base-dev-zero.yaml ] && continue   # its error is the regular-file rule
  grep -q "more than the limit\|not a regular file" "$TMP/err" && fail "$f hits a limit: $(cat "$TMP/err")"
done

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
