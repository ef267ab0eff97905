#!/usr/bin/env bash
# Installs what pwmesh needs to build and test, and nothing else. Idempotent:
# it only calls apt-get or npm when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

DEB_PACKAGES=(
  build-essential cmake pkg-config
  libtinygltf-dev libdraco-dev draco libglm-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libmeshoptimizer-dev
  emscripten
)
# Node.js may come from elsewhere (the machine image ships its own node and npm,
# which Debian's npm package conflicts with): only ask apt for it when missing.
command -v node >/dev/null 2>&1 || DEB_PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || DEB_PACKAGES+=(npm)

missing=()
for p in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Node tools for the tests (glTF-Validator, a JSON Schema validator, glTF-Transform,
# three.js) go into tools/node, never globally.
if [ -f tools/node/package.json ]; then
  if [ ! -d tools/node/node_modules ] || [ tools/node/package-lock.json -nt tools/node/node_modules ]; then
    echo "setup: installing node tools into tools/node"
    (cd tools/node && npm ci --no-audit --no-fund --loglevel=error)
  fi
fi
