#!/usr/bin/env bash
# Decode speed in WebAssembly, as Markdown on stdout: pwmesh's loader against
# Google's draco3d (npm) on feline, armadillo, horse and fandisk from the
# shared models, at Q = 12, in one Node process (bench/wasm_decode_bench.mjs);
# then level by level, with the decoder on the main thread and in a worker.
# Builds build/release first (unless --no-build).
#   scripts/wasm_report.sh [--no-build] [--runs N] [MODELS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
runs=15
models=../shared/models
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --runs) runs=$2; shift ;;
    -*) echo "usage: scripts/wasm_report.sh [--no-build] [--runs N] [MODELS_DIR]" >&2; exit 2 ;;
    *) models=$1 ;;
  esac
  shift
done
if [ "$build" = 1 ]; then
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/release -j 2 --target pwmesh pwmesh_wasm >/dev/null
fi
pwmesh=build/release/converter/pwmesh
wasm=build/release/wasm/pwmesh_loader.wasm
for f in "$pwmesh" "$wasm"; do [ -e "$f" ] || { echo "wasm_report.sh: $f is not built" >&2; exit 1; }; done
work=build/release/wasm-report
mkdir -p "$work"
specs=()
for file in feline.off armadillo.obj horse.off fandisk.obj; do
  [ -f "$models/$file" ] || { echo "wasm_report.sh: $models/$file is missing" >&2; exit 1; }
  name=${file%.*}
  # The same grid points for both codecs: Draco encodes pwmesh's decoded mesh.
  "$pwmesh" encode "$models/$file" "$work/$name.pwm" --quant 12 >/dev/null
  "$pwmesh" decode "$work/$name.pwm" "$work/$name.ply" >/dev/null
  "$pwmesh" convert "$models/$file" "$work/$name.glb" --quant 12 --quiet >/dev/null
  for cl in 7 10; do
    draco_encoder -i "$work/$name.ply" -o "$work/${name}_cl$cl.drc" -qp 12 -cl $cl >/dev/null
  done
  specs+=("$name=$work/$name.glb,$work/${name}_cl7.drc,$work/${name}_cl10.drc")
done
echo "## WebAssembly decoding ($(date -u +%Y-%m-%d), $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . || echo ', with local changes'); node $(node --version))"
echo
node bench/wasm_decode_bench.mjs "$wasm" --runs "$runs" "${specs[@]}"
