#!/usr/bin/env bash
# Run one libFuzzer target for a bounded time; exit non-zero on any crash, leak, timeout or
# sanitizer report. New inputs go to a fresh temporary directory given first, so the committed
# corpus directories (read after it) are never modified; a crashing input is kept in KEEPDIR.
#
#   run.sh TARGET SECONDS KEEPDIR [--dict FILE] [--seed HELPER [ARG...]] -- CORPUS_DIR...
#
# --seed: seed the temporary corpus by running HELPER TMPCORPUS ARG... first (fuzz_flatten:
# the shipped scenarios flattened, fuzz_sample_seeds: one valid sample of each kind).
# FUZZ_ARGS: extra libFuzzer flags (e.g. FUZZ_ARGS=-max_len=65536).
set -uo pipefail

target=$1 seconds=$2 keep=$3
shift 3
dict=() seed=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case $1 in
    --dict) dict=("-dict=$2"); shift 2 ;;
    --seed) shift; while [ $# -gt 0 ] && [ "$1" != "--" ]; do seed+=("$1"); shift; done ;;
    *) echo "run.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ "${1:-}" = "--" ] && shift

work=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus" "$work/artifacts"
if [ ${#seed[@]} -gt 0 ]; then
  "${seed[0]}" "$work/corpus" "${seed[@]:1}" || exit 1
fi

# ASan's leak check is on by default; UBSan findings abort (the build adds -fno-sanitize-recover)
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# shellcheck disable=SC2086
"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "${dict[@]}" ${FUZZ_ARGS:-} "$work/corpus" "$@"
status=$?

found=$(ls -A "$work/artifacts")
if [ -n "$found" ]; then
  mkdir -p "$keep"
  cp "$work/artifacts/"* "$keep/"
  echo "run.sh: $(basename "$target"): inputs kept in $keep: $found" >&2
  [ "$status" -eq 0 ] && status=1
fi
# libFuzzer's error exit code is 77, which meson reads as a skip
[ "$status" -eq 77 ] && status=1
echo "run.sh: $(basename "$target"): exit $status, new corpus inputs: $(ls "$work/corpus" | wc -l)"
exit "$status"
