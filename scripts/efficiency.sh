#!/usr/bin/env bash
# Sets up, then measures the equal-time efficiency tables of docs/studies/samplers.md in one run: each scene with every
# integrator (path, bdpt, path+light) and every sampler at 16, 50 and 256 spp, against a path-traced reference,
# all relative to path tracing with random sampling (nkrender compare). Writes out/efficiency/<scene>/ and copies
# each results.json and efficiency.md to bench/efficiency/<scene>.json and .md. About 25 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
mkdir -p bench/efficiency
run() {  # name, then nkrender compare's arguments
  local name=$1
  shift
  ./build/nkrender compare "$@" --integrator path,bdpt,path+light --spp 16,50,256 --out "out/efficiency/$name"
  cp "out/efficiency/$name/results.json" "bench/efficiency/$name.json"
  cp "out/efficiency/$name/efficiency.md" "bench/efficiency/$name.md"
}
run box --width 128 --height 128 --crop 30,95,32,32
run scratched_metals scenes/scratched_metals.json --width 160 --height 80 --crop 75,25,32,32 --reference-spp 2048
run smallpt_quad_light tests/scenes/smallpt_quad_light.json --width 256 --height 192 --crop 150,130,48,48 --reference-spp 2048
echo "efficiency: tables in bench/efficiency/*.md, figures in bench/efficiency/*.json"
