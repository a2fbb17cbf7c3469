#!/usr/bin/env bash
# The whole test suite (docs/build_types.md):
#   release   build/ in Release, every test: the README's test command
#   sanitize  build-asan/ in RelWithDebInfo (flags -Og -g1) with IDLEARN_SANITIZE=address,undefined, every
#             test again (benchmarks are not built: ctest does not run them; see docs/build_types.md)
#   all       both, release first (the default)
set -euo pipefail
cd "$(dirname "$0")/.."
pass="${1:-all}"
case "$pass" in
  release | sanitize | all) ;;
  *) echo "usage: bash scripts/run_tests.sh [release|sanitize|all]" >&2; exit 2 ;;
esac
if [ "$pass" != sanitize ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 && ctest --test-dir build --output-on-failure -j2
fi
if [ "$pass" != release ]; then
  # third-party leaks we cannot fix, suppressed by name (also set by CMake on the gtest tests)
  export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan_suppressions.txt"
  # -Og -g1: a third of the compile time of -O2 -g under both sanitizers, lines kept (docs/build_types.md)
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIDLEARN_SANITIZE=address,undefined \
    -DIDLEARN_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-Og -g1 -DNDEBUG" && cmake --build build-asan -j2 && ctest --test-dir build-asan --output-on-failure -j2
fi
