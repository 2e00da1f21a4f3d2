#!/usr/bin/env bash
# Fuzzes every parser a user's file reaches with libFuzzer (clang, with AddressSanitizer and UBSan), each target
# for a bounded time, seeded with the shipped files of its format (tests/fuzz/CMakeLists.txt lists them):
# FreeSnell/SOPRA tables, refractiveindex.info YAML, scene JSON, the material catalog, the colorimetry catalog,
# OBJ meshes and OpenEXR environment maps.
# Usage: scripts/fuzz.sh [seconds per target, default 60] [target ...]. Crashes land in out/fuzz/crashes/<target>/;
# copy each into tests/fuzz_regressions/<target>/ so that the test suite replays it forever after.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
all=(nk_text refractiveindex_yaml scene_json catalog_json colorimetry_json obj_mesh exr_environment)
targets=("${@:-${all[@]}}")
[ $# -eq 0 ] && targets=("${all[@]}")
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq $missing
fi
scripts/setup.sh build >/dev/null   # the other dependencies, and a normal build
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DNK_FUZZ=ON -DNKC_REGENERATE=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
data=${NKC_DATA_DIR:-../shared/data}
export NKC_DATA_DIR=$data
s=tests/fuzz/seeds
declare -A seeds=([nk_text]="$data/nk/freesnell" [refractiveindex_yaml]="$data/nk/refractiveindex"
                  [scene_json]="scenes tests/scenes" [catalog_json]="nk_data/catalog.json $s/catalog_json"
                  [colorimetry_json]="cie/catalog.json $s/colorimetry_json"
                  [obj_mesh]="tests/scenes/tri.obj $s/obj_mesh" [exr_environment]="$s/exr_environment")
status=0
for target in "${targets[@]}"; do
  corpus=out/fuzz/corpus/$target crashes=out/fuzz/crashes/$target seed_dir=out/fuzz/seeds/$target
  mkdir -p "$corpus" "$crashes"
  # libFuzzer takes folders only: the seed files and folders (and any regressions) copied into one.
  rm -rf "$seed_dir" && mkdir -p "$seed_dir"
  # shellcheck disable=SC2086
  for s in ${seeds[$target]} tests/fuzz_regressions/$target; do
    if [ -d "$s" ]; then find "$s" -type f -exec cp -t "$seed_dir" {} +; elif [ -f "$s" ]; then cp "$s" "$seed_dir"; fi
  done
  echo "fuzz: $target for ${seconds}s"
  # The corpus folder first: libFuzzer writes new inputs only there.
  # shellcheck disable=SC2086
  if ! ./build-fuzz/tests/fuzz/fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
       -malloc_limit_mb=3072 -print_final_stats=1 -artifact_prefix="$crashes/" \
       "$corpus" "$seed_dir" 2>out/fuzz/$target.log; then
    echo "fuzz: $target FOUND A PROBLEM: see out/fuzz/$target.log and $crashes/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" out/fuzz/$target.log | tr '\n' ' '; echo
done
exit $status
