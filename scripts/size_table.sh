#!/usr/bin/env bash
# Lossless size of every OBJ/PLY/OFF model in a folder at Q = 10 and 12, with
# `pwmesh verify` on each stream. Prints a Markdown table.
# Usage: scripts/size_table.sh [MODELS_DIR] [PWMESH]
set -euo pipefail
dir=${1:-../shared/models}
pwmesh=${2:-build/release/converter/pwmesh}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| model | Q | V | bytes | bpv | connectivity bpv | geometry bpv | levels | verify |"
echo "|---|---|---|---|---|---|---|---|---|"
for f in "$dir"/*.obj "$dir"/*.ply "$dir"/*.off; do
  [ -e "$f" ] || continue
  name=$(basename "${f%.*}")
  for q in 10 12; do
    json=$("$pwmesh" encode "$f" "$tmp/s.pwm" --quant "$q" --json)
    if "$pwmesh" verify "$f" "$tmp/s.pwm" --quant "$q" > /dev/null 2>&1; then ok=pass; else ok=FAIL; fi
    python3 -c '
import json, sys
j = json.loads(sys.argv[1])
V = j["vertices"]
row = [sys.argv[2], j["quant"], V, j["bytes"], "%.2f" % j["bpv"], "%.2f" % (j["connectivityBits"] / V),
       "%.2f" % (j["geometryBits"] / V), len(j["levels"]), sys.argv[3]]
print("| " + " | ".join(str(x) for x in row) + " |")
' "$json" "$name" "$ok"
  done
done
