#!/usr/bin/env bash
# nkrender against Blender Cycles on smallpt's box from smallpt's camera (tests/scenes/smallpt_quad_light.json),
# equal-time efficiency 1 / (MSE x CPU seconds), both renderers measured in one run (docs/studies/cycles.md).
# Opt-in: it installs Debian's blender package when blender is missing (nothing else in the project needs it).
#
#   scripts/cycles_compare.sh [OUT_DIR]      # default out/cycles; about 11 CPU minutes, half of them Cycles'
#
# Environment: NK_SPP and CYCLES_SPP (compared sample counts, default "16 64 256" and "16 64"), NK_REF_SPP and
# CYCLES_REF_SPP (each reference half, default 1024 and 128: references of 2048 and 256 spp; a Cycles sample costs
# about 5 of nkrender's), THREADS (default 2), WIDTH x HEIGHT (default 256 x 192); CYCLES_ONLY=1 keeps the nkrender
# renders already in OUT_DIR and redoes Cycles'.
# nkrender runs with its CLI defaults (path tracing, Sobol, --max-depth 8) but --seed, --threads and the size.
# Each renderer's renders are compared with its own reference (two halves of other seeds, whose own noise is
# subtracted); CPU seconds are the process's user + system time minus that of a 1-spp render of the same process
# kind (start-up, scene, BVH), for both renderers alike.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/cycles}
nk_spps=${NK_SPP:-16 64 256}
nk_ref=${NK_REF_SPP:-1024}
cy_spps=${CYCLES_SPP:-16 64}
cy_ref=${CYCLES_REF_SPP:-128}
threads=${THREADS:-2}
width=${WIDTH:-256}
height=${HEIGHT:-192}
scene=tests/scenes/smallpt_quad_light.json

if ! command -v blender >/dev/null; then
  echo "cycles_compare: installing Debian's blender (Cycles renders headless with blender -b)"
  if [ "$(id -u)" = 0 ]; then apt-get install -y --no-install-recommends blender; else sudo apt-get install -y --no-install-recommends blender; fi
fi
blender -b --factory-startup --python-expr 'import bpy; print("cycles_compare: blender", bpy.app.version_string)' 2>&1 |
  grep "cycles_compare:"
if [ ! -x build/nkrender ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j2 --target nkrender
fi
mkdir -p "$out"
# The silver mirror's F0: the LUT's colour at normal incidence (linear sRGB), as docs/catalog.md lists it.
f0=$(awk -F'|' '$2 ~ /^ silver / { gsub(/^ +| +$/, "", $4); gsub(/ +/, ",", $4); print $4 }' docs/catalog.md)
echo "cycles_compare: silver F0 $f0"

if [ -n "${CYCLES_ONLY:-}" ]; then  # keep the nkrender renders of an earlier run in OUT_DIR; redo Cycles'
  grep -v "^cycles" "$out/times.tsv" >"$out/times.nk" && mv "$out/times.nk" "$out/times.tsv"
else
  printf 'renderer\tname\tspp\tseed\tcpu_s\twall_s\n' >"$out/times.tsv"
fi
nk() {  # name spp seed: one nkrender run, its CPU seconds (user + system, all threads) and wall seconds
  python3 -c '
import resource, subprocess, sys, time
name, spp, seed, scene, width, height, threads, out = sys.argv[1:]
w = time.perf_counter()
subprocess.run(["./build/nkrender", scene, "--width", width, "--height", height, "--threads", threads, "--spp", spp,
                "--seed", seed, "-q", "-o", out + "/nkrender_" + name], check=True, stdout=subprocess.DEVNULL)
w = time.perf_counter() - w
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print("nkrender\t%s\t%s\t%s\t%.4f\t%.4f" % (name, spp, seed, r.ru_utime + r.ru_stime, w))
' "$1" "$2" "$3" "$scene" "$width" "$height" "$threads" "$out" >>"$out/times.tsv"
  tail -1 "$out/times.tsv"
}
if [ -z "${CYCLES_ONLY:-}" ]; then
  nk warm 1 1 # page cache and LUTs, not counted
  nk one 1 1
  for s in $nk_spps; do nk "s$s" "$s" 1; done
  nk ref_a "$nk_ref" 1001
  nk ref_b "$nk_ref" 1002
fi

renders=(warm:1:0 one:1:0)
for s in $cy_spps; do renders+=("s$s:$s:0"); done
renders+=("ref_a:$cy_ref:1001" "ref_b:$cy_ref:1002")
mkdir -p "$out/cycles"
blender -b --factory-startup --python bench/cycles/smallpt_box.py -- "$scene" "$out/cycles" "$f0" "$width" "$height" \
  "$threads" "${renders[@]}" >"$out/cycles.log" 2>&1 || { tail -20 "$out/cycles.log"; exit 1; }
grep "^cycles:" "$out/cycles.log"
tail -n +2 "$out/cycles/cycles_times.tsv" | while IFS=$'\t' read -r name spp seed cpu wall; do
  mv "$out/cycles/$name.exr" "$out/cycles_$name.exr"
  printf 'cycles\t%s\t%s\t%s\t%s\t%s\n' "$name" "$spp" "$seed" "$cpu" "$wall" >>"$out/times.tsv"
done
blender -b --factory-startup --python bench/cycles/analyze.py -- "$out" 2>&1 | grep '^|' || true
echo "cycles_compare: $out/table.md, $out/results.json, $out/side_by_side.png, $out/equal_time.png"
