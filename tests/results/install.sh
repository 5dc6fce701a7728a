#!/usr/bin/env bash
# `meson install` gives a working tool with the source and build trees gone: installed into a
# DESTDIR, the prefix moved to a scratch folder, then, in a private mount namespace where the
# source and build trees are hidden under empty tmpfs mounts and under strace, the installed
# hexsim runs the default scenario over DDS with its shipped configuration, the C example is
# compiled against the installed header and pkg-config file and run, and the Python example
# runs libhexsim through ctypes. The trace must show no path into the source or build tree.
set -u
: "${HEXSIM:?}" "${MESON:?}" "${BUILD:?}" "${SRC:?}" "${PREFIX:?}" "${LIBDIR:?}"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-install.XXXXXX")
trap '[ -n "${KEEP_TMP:-}" ] && echo "kept $TMP" || rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
case "$TMP" in "$SRC"/*|"$BUILD"/*) echo "FAIL: scratch folder inside the trees" >&2; exit 1 ;; esac
command -v unshare > /dev/null && command -v strace > /dev/null || { echo "SKIP: needs unshare and strace"; exit 77; }
unshare -m true 2> /dev/null || { echo "SKIP: no mount namespaces here"; exit 77; }

"$MESON" install -C "$BUILD" --no-rebuild --quiet --destdir "$TMP/dest" > "$TMP/install.log" 2>&1 ||
  { cat "$TMP/install.log" >&2; fail "meson install failed"; exit 1; }
mv "$TMP/dest$PREFIX" "$TMP/prefix"
P=$TMP/prefix

# what must be where
for f in bin/hexsim libexec/hexsim/hexsim-clock libexec/hexsim/hexsim-logger \
         libexec/hexsim/hexsim-controller-pid share/hexsim/config/cyclonedds-loopback.xml \
         share/hexsim/scenarios/hover-arm.yaml share/hexsim/idl/hexsim.idl \
         share/hexsim/summary.schema.json share/man/man1/hexsim.1 share/man/man1/hexsim-run.1 \
         share/bash-completion/completions/hexsim include/hexsim.h "$LIBDIR/libhexsim.so.1" \
         "$LIBDIR/pkgconfig/hexsim.pc" share/doc/hexsim/examples/run_scenario.py; do
  [ -e "$P/$f" ] || fail "not installed: $f"
done
[ -e "$P/bin/hexsim-clock" ] && fail "services installed in bin/"
# no path of the trees in what a binary uses (its debug information names the build folder; a
# build folder outside the sources leaves relative "../" source names in SVC_CHECK's __FILE__,
# which name a line in messages and are never opened)
for b in "$P/bin/hexsim" "$P/libexec/hexsim/"* "$P/$LIBDIR/libhexsim.so.1"; do
  objcopy --strip-debug "$b" "$TMP/stripped" &&
    strings "$TMP/stripped" | grep -v '^\.\./' | grep -q -e "$SRC" -e "$BUILD" &&
    fail "$b holds a path of the source or build tree"
done

cat > "$TMP/inside.sh" <<'INSIDE'
set -u
P=$1 LIBDIR=$2
cd "$TMP_IN"
export PATH=$P/bin:/usr/bin:/bin HOME=$TMP_IN
export PKG_CONFIG_PATH=$P/$LIBDIR/pkgconfig
hexsim --version
hexsim run "$P/share/hexsim/scenarios/hover-arm.yaml" --run-id "inst$$" --out run > run.log 2>&1 ||
  { echo "default scenario: exit $?"; tail -5 run.log; }
man -l "$P/share/man/man1/hexsim-run.1" 2> /dev/null | head -3 > man.txt
source "$P/share/bash-completion/completions/hexsim"
COMP_WORDS=(hexsim r); COMP_CWORD=1; _hexsim; echo "complete1: ${COMPREPLY[*]}"
COMP_WORDS=(hexsim run --qu); COMP_CWORD=2; _hexsim; echo "complete2: ${COMPREPLY[*]}"
cc -o run_scenario "$P/share/doc/hexsim/examples/run_scenario.c" \
  $(pkg-config --define-variable=prefix="$P" --cflags --libs hexsim) || echo "C example: no build"
LD_LIBRARY_PATH=$P/$LIBDIR ./run_scenario "$P/share/hexsim/scenarios/hover-arm.yaml" c-run \
  run.duration=2 > c.txt 2>&1 || { echo "C example: exit $?"; cat c.txt; }
HEXSIM_LIB=$P/$LIBDIR/libhexsim.so.1 python3 "$P/share/doc/hexsim/examples/run_scenario.py" \
  "$P/share/hexsim/scenarios/hover-arm.yaml" py-run run.duration=2 controller.altitude.kc=2 \
  > py.txt 2>&1 || { echo "Python example: exit $?"; cat py.txt; }
INSIDE

mkdir -p "$TMP/work"
hide=("$SRC")
case "$BUILD" in "$SRC"/*) ;; *) hide+=("$BUILD") ;; esac
cd "$TMP/work"
env -i PATH=/usr/bin:/bin TMP_IN="$TMP/work" unshare -m --propagation private bash -c '
  for d in "${@:4}"; do mount -t tmpfs -o ro,size=4k hexsim-hidden "$d" || exit 99; done
  [ -z "$(ls -A "$4")" ] || { echo "the source tree is still visible"; exit 98; }
  strace -f --seccomp-bpf -qq -e trace=%file,%process -o "$3/trace" bash "$3/inside.sh" "$1" "$2"
' hide "$P" "$LIBDIR" "$TMP" "${hide[@]}" > "$TMP/inside.out" 2>&1
rc=$?
cat "$TMP/inside.out"
[ "$rc" -eq 0 ] || fail "the run in the namespace exited $rc"
grep -q "^hexsim 0\|^hexsim [0-9]" "$TMP/inside.out" || fail "hexsim --version"
grep -q "exit\|no build" "$TMP/inside.out" && fail "a step inside failed (above)"
W=$TMP/work
grep -q '"status": "completed"' "$W/run/summary.json" 2> /dev/null || fail "default scenario did not complete"
[ -s "$W/run/scenario.yaml" ] && [ -s "$W/run/report.html" ] || fail "no scenario.yaml or report"
grep -q "completed after 2000 steps" "$W/c.txt" || fail "C example: $(cat "$W/c.txt")"
grep -q "completed after 2000 steps.*controller.altitude.kc=2" "$W/py.txt" || fail "Python example: $(cat "$W/py.txt")"
python3 "$SRC/tests/results/validate-summary.py" "$P/share/hexsim/summary.schema.json" \
  "$W/run/summary.json" "$W/c-run/summary.json" "$W/py-run/summary.json" || fail "summaries against the installed schema"
grep -qi "hexsim-run" "$W/man.txt" || command -v man > /dev/null || true
grep -q "^complete1: run" "$TMP/inside.out" || fail "completion of a subcommand"
grep -q "^complete2: --quiet" "$TMP/inside.out" || fail "completion of an option"
# the proof: nothing inside opened, executed or looked up a path of the source or build tree
grep -n -e "\"$SRC[/\"]" -e "\"$BUILD[/\"]" "$TMP/trace" | head -5 > "$TMP/leaks"
[ -s "$TMP/trace" ] && grep -q "execve(\"$P/libexec/hexsim/hexsim-clock\"" "$TMP/trace" ||
  fail "the trace does not show the installed services starting"
[ -s "$TMP/leaks" ] && { cat "$TMP/leaks" >&2; fail "paths into the source or build tree were used"; }
echo "trace: $(wc -l < "$TMP/trace") file and process calls, none into the source or build tree"
[ "$FAILED" -eq 0 ] && { echo PASS; exit 0; }
exit 1
