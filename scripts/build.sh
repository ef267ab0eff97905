#!/usr/bin/env bash
# Configures and builds one build tree. Usage: scripts/build.sh [release|asan]
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
jobs=$(nproc 2>/dev/null || echo 2)
case "$kind" in
  release) cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null ;;
  asan)    cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPWMESH_SANITIZE=ON -DPWMESH_BUILD_BENCH=OFF >/dev/null ;;
  *) echo "usage: scripts/build.sh [release|asan]" >&2; exit 2 ;;
esac
cmake --build "build/$kind" -j "$jobs"
