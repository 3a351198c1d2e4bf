#!/bin/sh
# Runs reader_fuzz for a bounded time on a scratch copy of the seed corpus, so
# the checked-in corpus stays small and hand-written. Exits non-zero when the
# fuzzer reports a crash, leak or sanitizer error (the reproducer is kept in
# the scratch directory, whose path is printed).
# Usage: tests/fuzz/run_reader_fuzz.sh BUILD_DIR SECONDS
set -eu
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
build_dir=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
fuzzer=$(find "$build_dir" -name reader_fuzz -type f -perm -u+x | head -n 1)
if [ -z "$fuzzer" ]; then
  echo "$0: no reader_fuzz under $build_dir (configure with -DKINEMA_FUZZ=ON, CC=clang CXX=clang++)" >&2
  exit 2
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/reader_fuzz.XXXXXX")
mkdir "$work/corpus" "$work/artifacts"
cp "$here/corpus/reader/"* "$work/corpus/"
echo "reader_fuzz: $seconds s, scratch $work"
status=0
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/fuzz.log" 2>&1 || status=$?
tail -n 25 "$work/fuzz.log"
if [ "$status" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
  echo "reader_fuzz: FAILED (exit $status); reproducers in $work/artifacts" >&2
  exit 1
fi
rm -rf "$work"
echo "reader_fuzz: no findings"
