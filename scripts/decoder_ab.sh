#!/usr/bin/env bash
# Decode speed of the working tree's loader against another revision's, in one
# process (bench/decoder_ab/): both decode the same streams, alternately, and
# the median ratio of each pair is printed as Markdown. Use it for changes of
# a few percent, which separate benchmark runs on a noisy machine cannot show.
# The streams are encoded at Q12 by build/release/converter/pwmesh (build it
# first; --pwmesh names another), so both sides must read the working tree's
# bitstream.
#   scripts/decoder_ab.sh [--base REV] [--pairs N] [--pwmesh PATH] [MESH...]
# Default: --base HEAD --pairs 30, feline, horse and fandisk from ../shared/models.
set -euo pipefail
cd "$(dirname "$0")/.."
base=HEAD
pairs=30
pwmesh=build/release/converter/pwmesh
meshes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base=$2; shift ;;
    --pairs) pairs=$2; shift ;;
    --pwmesh) pwmesh=$2; shift ;;
    -*) echo "usage: scripts/decoder_ab.sh [--base REV] [--pairs N] [--pwmesh PATH] [MESH...]" >&2; exit 2 ;;
    *) meshes+=("$1") ;;
  esac
  shift
done
[ ${#meshes[@]} -gt 0 ] || meshes=(../shared/models/feline.off ../shared/models/horse.off ../shared/models/fandisk.obj)
[ -x "$pwmesh" ] || { echo "decoder_ab.sh: $pwmesh is not built (scripts/build.sh release)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git archive "$base" loader | tar -x -C "$work" --one-top-level=base
mkdir -p "$work/obj"
# The C API's extern "C" names would clash between the two sides; the codec does not need it.
for side in A B; do
  if [ "$side" = A ]; then tree=$work/base; else tree=.; fi
  for src in bench/decoder_ab/variant.cpp $(ls "$tree"/loader/src/*.cpp | grep -v '/c_api\.cpp$'); do
    g++ -std=c++20 -O3 -DNDEBUG -Dpwmesh=pwmesh_ab_$side -DPWMESH_AB_SIDE=$side -I"$tree/loader/include" -I"$tree/loader/src" \
      -c "$src" -o "$work/obj/${side}_$(basename "$src" .cpp).o"
  done
done
g++ -std=c++20 -O2 bench/decoder_ab/driver.cpp "$work"/obj/*.o -o "$work/decoder_ab"
streams=()
for mesh in "${meshes[@]}"; do
  stream=$work/$(basename "${mesh%.*}").pwm
  "$pwmesh" encode "$mesh" "$stream" --quant 12 >/dev/null
  streams+=("$stream")
done
echo "A: $base ($(git rev-parse --short "$base")); B: the working tree; $pairs pairs, medians"
echo
(cd "$work" && ./decoder_ab "$pairs" "${streams[@]##*/}")
