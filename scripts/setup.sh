#!/usr/bin/env bash
# Installs what the project needs from Debian 12 (only what is missing), then configures and builds.
# Usage: scripts/setup.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(cmake g++ make pkg-config libopenexr-dev openexr nlohmann-json3-dev libcli11-dev
          libyaml-cpp-dev libgtest-dev libbenchmark-dev libssl-dev libpng-dev zlib1g-dev gnuplot-nox libfmt-dev
          ninja-build glslang-tools python3 dpkg-dev file  # the package tests, the shader compile, cpack -G DEB
          libegl-dev libgles-dev libgl1-mesa-dri           # the shaders run on Mesa (tests/gles)
          libvulkan-dev mesa-vulkan-drivers                # the HLSL runs on Mesa's lavapipe (tests/vulkan)
          chromium)  # the web viewer's browser test (examples/web; node and npm as the machine has them)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
# The viewer's npm packages (three, ktx-parse, playwright-core), exactly as examples/web/package-lock.json pins them.
if command -v npm >/dev/null; then
  (cd examples/web && npm ci --no-audit --no-fund --loglevel=error)
else
  echo "setup: npm not found: examples/web/node_modules not installed (the browser test needs it)" >&2
fi
build=${1:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)"
