#!/usr/bin/env bash
# Renders scenes/roughness_wedge.json with each --multiscatter mode and stacks them, labelled, into
# docs/roughness_wedge.png (README, "Rough metals"). Usage: scripts/roughness_wedge.sh [spp]
set -euo pipefail
cd "$(dirname "$0")/.."
spp=${1:-256}
out=out/wedge
mkdir -p "$out"
for mode in none tables random-walk; do
  build/nkrender scenes/roughness_wedge.json --width 480 --height 220 --spp "$spp" --sampler random -q --multiscatter "$mode" -o "$out/$mode"
  convert "$out/$mode.png" -gravity northwest -fill black -pointsize 15 -annotate +8+6 "--multiscatter $mode" "$out/$mode-label.png"
done
convert "$out/none-label.png" "$out/tables-label.png" "$out/random-walk-label.png" -append docs/roughness_wedge.png
echo "roughness_wedge: docs/roughness_wedge.png"
