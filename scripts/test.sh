#!/usr/bin/env bash
# The README's test command: set up, build Release and ASan+UBSan, and run the
# whole suite through ctest in both; then the two thread tests under ThreadSanitizer.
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

# ThreadSanitizer: only the two thread tests (independent primitives of one
# asset decoded on several threads; a scene's primitives encoded on several),
# to keep this step short.
cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPWMESH_TSAN=ON -DPWMESH_BUILD_BENCH=OFF -DPWMESH_BUILD_SAMPLES=OFF >/dev/null
cmake --build build/tsan --target loader_thread_test converter_thread_test -j "$jobs"
TSAN_OPTIONS=halt_on_error=1 build/tsan/tests/loader_thread_test
TSAN_OPTIONS=halt_on_error=1 build/tsan/tests/converter_thread_test
