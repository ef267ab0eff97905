#!/usr/bin/env bash
# The README's test command: set up, build Release and ASan+UBSan, and run the
# whole suite through ctest in both; then the loader thread test under ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)

scripts/build.sh release
(cd build/release && ctest --output-on-failure -j "$jobs")

scripts/build.sh asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest --output-on-failure -j "$jobs")

# ThreadSanitizer: only the loader's thread test (independent primitives of one
# asset decoded on several threads), to keep this step short.
cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPWMESH_TSAN=ON -DPWMESH_BUILD_BENCH=OFF -DPWMESH_BUILD_SAMPLES=OFF >/dev/null
cmake --build build/tsan --target loader_thread_test -j "$jobs"
TSAN_OPTIONS=halt_on_error=1 build/tsan/tests/loader_thread_test
