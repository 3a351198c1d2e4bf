#!/bin/sh
# Installs a kinema build into a temporary prefix and checks that it is usable
# from outside the source tree: every installed header compiles on its own,
# and a consumer project finds the package, links kinema::engine and runs.
#   usage: check_install.sh BUILD_DIR
# Exits non-zero on the first failure.
set -eu

if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build_dir=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
cxx=${CXX:-c++}

work=$(mktemp -d "${TMPDIR:-/tmp}/kinema_install.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM
prefix=$work/prefix

echo "== install $build_dir -> $prefix"
cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log" >&2; echo "FAIL: cmake --install" >&2; exit 1; }

# The package's interface include directory; headers include each other as
# "engine/x.hpp" from there.
include_dir=$prefix/include/kinema
[ -f "$include_dir/engine/pipeline.hpp" ] ||
  { echo "FAIL: $include_dir/engine/pipeline.hpp not installed" >&2; exit 1; }

echo "== every installed header compiles standalone"
headers=$(cd "$include_dir" && find . -name '*.hpp' -o -name '*.h' | sed 's|^\./||' | sort)
for h in $headers; do
  printf '#include "%s"\n' "$h" >"$work/header.cpp"
  "$cxx" -std=c++17 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -I"$include_dir" \
    "$work/header.cpp" || { echo "FAIL: $h does not compile on its own" >&2; exit 1; }
done

echo "== configure, build and run the consumer"
cmake -S "$here/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; echo "FAIL: consumer configure" >&2; exit 1; }
cmake --build "$work/consumer" >"$work/build.log" 2>&1 ||
  { cat "$work/build.log" >&2; echo "FAIL: consumer build" >&2; exit 1; }
"$work/consumer/kinema_consumer" || { echo "FAIL: consumer run" >&2; exit 1; }
echo "PASS: installed kinema is usable"
