#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer, ASan and UBSan (clang only).
#   scripts/fuzz.sh [loader|readers] [seconds]     (default: loader, 600 s)
# Configures build/fuzz with clang and PWMESH_FUZZ=ON, builds the fuzzer and the
# pwmesh tool, makes seeds (tests/golden/v11 streams, GLBs converted from the
# bundled meshes, the small files in tests/data and samples/), and runs one
# fuzzer process on one core. The corpus grows in build/fuzz/corpus/<target>;
# crashes land in build/fuzz/artifacts/<target>/. Minimize one with
#   build/fuzz/tests/fuzz/<target>_fuzzer -minimize_crash=1 -runs=10000 CRASH
# and replay it in any build with <target>_fuzz_replay CRASH (see tests/fuzz/).
# Nothing generated here is committed; regression inputs go to tests/data/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-loader}
seconds=${2:-600}
case "$target" in
  loader)  fuzzer=loader_fuzzer;      maxlen=65536 ;;
  readers) fuzzer=mesh_reader_fuzzer; maxlen=16384 ;;
  *) echo "usage: scripts/fuzz.sh [loader|readers] [seconds]" >&2; exit 2 ;;
esac
build=build/fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPWMESH_FUZZ=ON -DPWMESH_SANITIZE=ON \
  -DPWMESH_WERROR=OFF -DPWMESH_BUILD_TESTS=OFF -DPWMESH_BUILD_BENCH=OFF -DPWMESH_BUILD_SAMPLES=OFF >/dev/null
cmake --build "$build" -j 1 --target "$fuzzer" pwmesh

# Seeds, with the mode byte each target reads first (tests/fuzz/*_fuzzer.cpp).
seeds=$build/seeds/$target
rm -rf "$seeds" && mkdir -p "$seeds" "$build/corpus/$target" "$build/artifacts/$target"
seed() {  # seed MODE FILE: FILE's bytes after the byte MODE
  { printf "\\$(printf %03o "$1")"; cat "$2"; } >"$seeds/$1_$(basename "$2")"
}
if [ "$target" = loader ]; then
  glbs=$build/seeds/glb && rm -rf "$glbs" && mkdir -p "$glbs"
  pwmesh=$build/converter/pwmesh
  "$pwmesh" convert samples/spot.obj "$glbs/spot.glb" --fallback none >/dev/null
  "$pwmesh" convert samples/spot.obj "$glbs/spot_lifted.glb" --lifting --quant 10 --fallback none >/dev/null
  "$pwmesh" convert samples/spot.obj "$glbs/spot_adaptive.glb" --adaptive --fallback none >/dev/null
  "$pwmesh" convert samples/BoxTextured.glb "$glbs/box.glb" >/dev/null
  "$pwmesh" convert tests/data/quad_uv_normal.obj "$glbs/quad.glb" >/dev/null
  "$pwmesh" convert tests/data/tetra_be.ply "$glbs/tetra.glb" --fallback full >/dev/null
  for f in "$glbs"/*.glb samples/BoxTextured.glb; do
    for m in 0 1 2 130; do seed $m "$f"; done
  done
  for f in tests/golden/v11/*.pwm tests/golden/v10/*.pwm; do seed 3 "$f"; done
  printf '\004{"version":1,"levels":[{"bufferView":0,"vertexCount":3,"triangleCount":1,"error":0}],"attributes":{"POSITION":0}}' \
    >"$seeds/4_extension.json"
else
  for f in tests/data/*.obj; do seed 0 "$f"; done
  for f in tests/data/*.ply; do seed 1 "$f"; done
  for f in tests/data/*.off tests/data/*.coff; do seed 2 "$f"; done
  seed 4 samples/BoxTextured.glb
  # A triangle as .gltf with its buffer in a data: uri.
  cat >"$build/seeds/triangle.gltf" <<'GLTF'
{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
"buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]}
GLTF
  seed 3 "$build/seeds/triangle.gltf"
fi

# One process, one core: -jobs/-workers are left at 1.
exec "$build/tests/fuzz/$fuzzer" "$build/corpus/$target" "$seeds" \
  -max_len=$maxlen -rss_limit_mb=2048 -timeout=10 -max_total_time="$seconds" \
  -artifact_prefix="$build/artifacts/$target/" -print_final_stats=1
