#!/bin/sh
# Runs one libFuzzer target for a bounded time on a scratch corpus: the
# checked-in seeds of tests/fuzz/corpus/NAME/ (NAME: the target less
# "_fuzz"), if any, and what the target's seed writer TARGET_seeds writes, if
# it was built; so the checked-in corpus stays small and hand-written. Exits
# non-zero when the fuzzer reports a crash, leak, timeout or sanitizer error
# (the reproducer is kept in the scratch directory, whose path is printed).
# Usage: tests/fuzz/run_fuzz.sh TARGET BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 TARGET BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]" >&2
  exit 2
fi
target=$1
build_dir=$2
seconds=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
fuzzer=$(find "$build_dir" -name "$target" -type f -perm -u+x | head -n 1)
if [ -z "$fuzzer" ]; then
  echo "$0: no $target under $build_dir (configure with -DKINEMA_FUZZ=ON, CC=clang CXX=clang++)" >&2
  exit 2
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/$target.XXXXXX")
mkdir "$work/corpus" "$work/artifacts"
seeds_dir="$here/corpus/${target%_fuzz}"
if [ -d "$seeds_dir" ]; then cp "$seeds_dir/"* "$work/corpus/"; fi
seeder=$(find "$build_dir" -name "${target}_seeds" -type f -perm -u+x | head -n 1)
if [ -n "$seeder" ]; then "$seeder" "$work/corpus"; fi
echo "$target: $seconds s, scratch $work"
status=0
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$@" "$work/corpus" >"$work/fuzz.log" 2>&1 || status=$?
tail -n 25 "$work/fuzz.log"
if [ "$status" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
  echo "$target: FAILED (exit $status); reproducers in $work/artifacts" >&2
  exit 1
fi
rm -rf "$work"
echo "$target: no findings"
