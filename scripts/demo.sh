#!/usr/bin/env bash
# Sets up (apt packages, build; the build compiles the LUT catalog into generated/), then renders the
# demo: the Cornell box with gold, platinum and copper into out/render.exr and out/render.png, and the
# coated metals (anodised titanium, heat-tinted iron, ...) into out/coated.exr and out/coated.png, and four
# metals under a generated studio environment into out/studio.exr and out/studio.png, and rings and coins
# (generated meshes) under it into out/rings_and_coins.exr and .png (a quick 32 spp; docs/nkrender.md's has more).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
./build/nkc compile --out out/luts   # the same compile the build ran, shown: a table of each metal's F0 and F82
./build/nkrender --width 512 --height 512 --spp 256 --sampler random -o out/render
./build/nkrender scenes/coated_metals.json --width 640 --height 360 --spp 128 --sampler random -o out/coated
./build/nkenv studio -o out/env/studio.exr --png   # a studio HDRI made here: soft boxes over a dim gradient
./build/nkrender scenes/metals_studio.json --width 640 --height 320 --spp 128 --sampler random -o out/studio
./build/nkrender scenes/rings_and_coins.json --width 640 --height 360 --spp 32 --sampler random -o out/rings_and_coins
