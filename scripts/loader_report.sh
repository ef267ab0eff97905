#!/usr/bin/env bash
# The loader benchmark table of issue 6, as Markdown on stdout: decode speed of
# every level against libdraco cl7 and cl10 in the same run, peak memory, and
# upload bytes per level. Builds build/release first (unless --no-build).
#   scripts/loader_report.sh [--no-build] [--repetitions N] [--filter REGEX]
# The benchmark's own console output goes to build/release/loader_report.log.
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
repetitions=5
filter=.
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --repetitions) repetitions=$2; shift ;;
    --filter) filter=$2; shift ;;
    *) echo "usage: scripts/loader_report.sh [--no-build] [--repetitions N] [--filter REGEX]" >&2; exit 2 ;;
  esac
  shift
done
if [ "$build" = 1 ]; then
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/release -j 2 --target loader_bench >/dev/null
fi
bench=build/release/bench/loader_bench
[ -x "$bench" ] || { echo "loader_report.sh: $bench is not built" >&2; exit 1; }
table=$(mktemp)
trap 'rm -f "$table"' EXIT
echo "loader_report.sh: running $bench ($repetitions repetitions; a few minutes)" >&2
"$bench" --benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true \
  --benchmark_filter="$filter" --markdown="$table" >build/release/loader_report.log
echo "## Loader benchmarks ($(date -u +%Y-%m-%d), $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . || echo ', with local changes'))"
echo
cat "$table"
