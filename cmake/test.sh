#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: the README's test command.
#   bash cmake/test.sh              release build in build/
#   bash cmake/test.sh --sanitize   AddressSanitizer + UBSan build in build-asan/
# Under CI (CI=true) warnings are errors.
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/setup.sh

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIRRORTRACK_SANITIZE=ON)
fi
if [ "${CI:-}" = "true" ]; then flags+=(-DMIRRORTRACK_WERROR=ON); fi

if [ "$build" = build-asan ]; then
  # third-party leaks are suppressed by library name (cmake/lsan.supp)
  export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS=print_stacktrace=1
fi
cmake -S . -B "$build" -G Ninja "${flags[@]}"
cmake --build "$build" -j2
cd "$build" && ctest -j2 --output-on-failure --timeout 300
