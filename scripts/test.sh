#!/usr/bin/env bash
# The README's test command: set up, build Release and ASan+UBSan, and run the
# whole suite through ctest in both.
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
