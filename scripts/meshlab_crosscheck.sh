#!/usr/bin/env bash
# Cross-checks `pwmesh distance` against MeshLab's "Hausdorff Distance" filter,
# an implementation nobody here wrote (docs/distance-validation.md has the
# method and the numbers of the last run).
#
# usage: scripts/meshlab_crosscheck.sh [MODEL...]
#   MODEL: file names in the shared models folder (default: fandisk.obj cow.obj horse.off)
# env:   PWMESH         the pwmesh binary (default: build/release/converter/pwmesh)
#        MODELS_DIR     the models folder (default: ../shared/models next to the repository)
#        BITS           quantization levels to test (default: "8 10")
#        RMS_TOLERANCE  largest accepted relative RMS difference (default: 0.05)
#        MAX_TOLERANCE  largest accepted relative max difference (default: 0.10)
#        WORK_DIR       where the PLY files and logs go (default: a temporary folder)
#
# For each model and bit depth it writes the model and a copy quantized to
# BITS bits as binary PLY, then measures both directions with MeshLab
# (meshlabserver under xvfb-run, vertices + Montecarlo face samples, as many
# face samples as pwmesh's default) and with pwmesh, prints one table row per
# direction and fails if an RMS or max differs by more than the tolerance.
# It installs meshlab, xvfb and xauth with apt-get when they are missing. It is
# not part of ctest: MeshLab is a large GUI package that the build does not need.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
pwmesh="${PWMESH:-$repo/build/release/converter/pwmesh}"
models_dir="${MODELS_DIR:-$repo/../shared/models}"
bits_list="${BITS:-8 10}"
rms_tol="${RMS_TOLERANCE:-0.05}"
max_tol="${MAX_TOLERANCE:-0.10}"
models=("$@")
[ ${#models[@]} -gt 0 ] || models=(fandisk.obj cow.obj horse.off)

if ! command -v meshlabserver >/dev/null || ! command -v xvfb-run >/dev/null || ! command -v xauth >/dev/null; then
  echo "crosscheck: installing meshlab xvfb xauth" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends meshlab xvfb xauth >/dev/null
fi
[ -x "$pwmesh" ] || { echo "crosscheck: $pwmesh not found; run scripts/build.sh release" >&2; exit 1; }

work="${WORK_DIR:-$(mktemp -d)}"
mkdir -p "$work"
echo "crosscheck: files in $work" >&2

# The filter script for one direction: SampledMesh and TargetMesh are layer
# numbers in load order. MaxDist is absolute and far beyond any error here, so
# no sample is dropped (samples farther than MaxDist are ignored by MeshLab).
write_mlx() {  # sampled target samples file
  cat >"$4" <<MLX
<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Hausdorff Distance">
  <Param type="RichMesh" value="$1" name="SampledMesh"/>
  <Param type="RichMesh" value="$2" name="TargetMesh"/>
  <Param type="RichBool" value="false" name="SaveSample"/>
  <Param type="RichBool" value="true" name="SampleVert"/>
  <Param type="RichBool" value="false" name="SampleEdge"/>
  <Param type="RichBool" value="false" name="SampleFauxEdge"/>
  <Param type="RichBool" value="true" name="SampleFace"/>
  <Param type="RichInt" value="$3" name="SampleNum"/>
  <Param type="RichAbsPerc" value="1000000" min="0" max="1000000" name="MaxDist"/>
 </filter>
</FilterScript>
MLX
}

# Prints "samples min max mean rms" (absolute values) from a meshlabserver log.
run_meshlab() {  # first.ply second.ply script.mlx log
  xvfb-run -a meshlabserver -i "$1" -i "$2" -s "$3" >"$4" 2>&1
  python3 - "$4" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
n = re.search(r"Sampled (\d+) pts", text)
v = re.search(r"min : ([0-9.eE+-]+)\s+max ([0-9.eE+-]+)\s+mean : ([0-9.eE+-]+)\s+RMS : ([0-9.eE+-]+)", text)
if not n or not v:
    sys.exit(f"crosscheck: no Hausdorff result in {sys.argv[1]}")
print(n.group(1), *v.groups())
PY
}

status=0
printf "%-12s %4s %-6s %9s %9s %12s %12s %8s %12s %12s %8s\n" \
  model bits dir "n mlab" "n pwmesh" "rms mlab" "rms pwmesh" "rms d%" "max mlab" "max pwmesh" "max d%"
# One row per direction and one "sym" row (Hausdorff and pooled RMS); d% is
# (pwmesh - MeshLab) / MeshLab. MeshLab prints 6 decimals, which limits d% for
# small values.
for model in "${models[@]}"; do
  src="$models_dir/$model"
  [ -f "$src" ] || { echo "crosscheck: $src not found" >&2; exit 1; }
  name="${model%.*}"
  for bits in $bits_list; do
    orig="$work/$name.ply"
    quant="$work/${name}_q$bits.ply"
    python3 "$repo/scripts/quantized_ply.py" "$src" "$bits" "$orig" "$quant" >/dev/null
    json="$("$pwmesh" distance "$orig" "$quant" --json)"
    # MeshLab takes as many face samples as pwmesh's default gave, so both
    # tools sample alike (B has A's triangles, so both directions agree).
    samples="$(python3 -c 'import json, sys; print(json.loads(sys.argv[1])["aToB"]["areaSamples"])' "$json")"
    write_mlx 0 1 "$samples" "$work/ab.mlx"
    write_mlx 1 0 "$samples" "$work/ba.mlx"
    ab="$(run_meshlab "$orig" "$quant" "$work/ab.mlx" "$work/${name}_q${bits}_ab.log")"
    ba="$(run_meshlab "$orig" "$quant" "$work/ba.mlx" "$work/${name}_q${bits}_ba.log")"
    python3 - "$name" "$bits" "$rms_tol" "$max_tol" "$json" "$ab" "$ba" <<'PY' || status=1
import json, sys
name, bits, rms_tol, max_tol, js, ab, ba = sys.argv[1:]
ours = json.loads(js)
ok = True
for label, key, mlab in (("A->B", "aToB", ab), ("B->A", "bToA", ba)):
    n, mn, mx, mean, rms = mlab.split()
    mx, rms = float(mx), float(rms)
    o = ours[key]
    drms = (o["rms"] - rms) / rms
    dmax = (o["max"] - mx) / mx
    print(f"{name:<12} {bits:>4} {label:<6} {int(n):>9} {o['samples']:>9} {rms:>12.6g} {o['rms']:>12.6g} "
          f"{100 * drms:>+8.2f} {mx:>12.6g} {o['max']:>12.6g} {100 * dmax:>+8.2f}")
    if abs(drms) > float(rms_tol) or abs(dmax) > float(max_tol):
        ok = False
        print(f"crosscheck: {name} {bits} bits {label}: outside tolerance", file=sys.stderr)
# The symmetric values as pwmesh defines them, computed from MeshLab's two
# directions: Hausdorff = larger max, RMS pooled over both directions' samples.
(n1, _, m1, _, r1), (n2, _, m2, _, r2) = (tuple(map(float, x.split())) for x in (ab, ba))
rms = ((n1 * r1 * r1 + n2 * r2 * r2) / (n1 + n2)) ** 0.5
mx = max(m1, m2)
drms, dmax = (ours["rms"] - rms) / rms, (ours["hausdorff"] - mx) / mx
print(f"{name:<12} {bits:>4} {'sym':<6} {int(n1 + n2):>9} {ours['samples']:>9} {rms:>12.6g} {ours['rms']:>12.6g} "
      f"{100 * drms:>+8.2f} {mx:>12.6g} {ours['hausdorff']:>12.6g} {100 * dmax:>+8.2f}")
sys.exit(0 if ok else 1)
PY
  done
done
exit $status
