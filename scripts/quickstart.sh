#!/usr/bin/env bash
# The README's main command: set up, build, and convert a bundled sample into a
# progressive GLB, printing the level table and the size against Draco.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release >/dev/null
sample=${1:-samples/spot.obj}
out=build/quickstart/$(basename "${sample%.*}").glb
mkdir -p build/quickstart
build/release/converter/pwmesh convert "$sample" "$out"
echo
build/release/converter/pwmesh info "$out"
echo
echo "wrote $out; open it in any glTF viewer (the base level shows without the extension),"
echo "or decode a level back to a plain glTF: build/release/converter/pwmesh decode $out lod.glb --level 3"
