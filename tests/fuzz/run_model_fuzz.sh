#!/bin/sh
# Runs model_fuzz for a bounded time (tests/fuzz/run_fuzz.sh) on a scratch
# copy of the hand-written seed models tests/fuzz/corpus/model/.
# Usage: tests/fuzz/run_model_fuzz.sh BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]
set -eu
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS [LIBFUZZER_FLAGS...]" >&2
  exit 2
fi
exec sh "$(dirname "$0")/run_fuzz.sh" model_fuzz "$@"
