#!/usr/bin/env bash
# The README's main command: set up, build, and run pwmesh on a bundled sample.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release >/dev/null
sample=${1:-samples/spot.obj}
build/release/converter/pwmesh info "$sample"
