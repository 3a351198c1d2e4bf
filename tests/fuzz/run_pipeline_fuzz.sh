#!/bin/sh
# Runs pipeline_fuzz for a bounded time (tests/fuzz/run_fuzz.sh), seeded with
# the simulated streams pipeline_fuzz_seeds writes (up to 14 KB each; inputs
# may grow to 16 KB, about 1,200 samples).
# Usage: tests/fuzz/run_pipeline_fuzz.sh BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]
set -eu
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]" >&2
  exit 2
fi
exec sh "$(dirname "$0")/run_fuzz.sh" pipeline_fuzz "$@" -max_len=16384
