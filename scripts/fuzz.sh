#!/usr/bin/env bash
# Fuzzes the FreeSnell/SOPRA parser, the YAML importer and the scene loader with libFuzzer (clang, with
# AddressSanitizer and UBSan), each for a bounded time, seeded with the shipped datasets and scenes.
# Usage: scripts/fuzz.sh [seconds per target, default 60]. Crashes land in out/fuzz/crashes/<target>/;
# copy each into tests/fuzz_regressions/<target>/ so that the test suite replays it forever after.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq $missing
fi
scripts/setup.sh build >/dev/null   # the other dependencies, and a normal build
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DNK_FUZZ=ON -DNKC_REGENERATE=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_nk_text fuzz_refractiveindex_yaml fuzz_scene_json
data=${NKC_DATA_DIR:-../shared/data}
declare -A seeds=([nk_text]="$data/nk/freesnell" [refractiveindex_yaml]="$data/nk/refractiveindex" [scene_json]="scenes tests/scenes")
status=0
for target in nk_text refractiveindex_yaml scene_json; do
  corpus=out/fuzz/corpus/$target crashes=out/fuzz/crashes/$target
  mkdir -p "$corpus" "$crashes"
  echo "fuzz: $target for ${seconds}s"
  # shellcheck disable=SC2086
  if ! ./build-fuzz/tests/fuzz/fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$crashes/" "$corpus" ${seeds[$target]} tests/fuzz_regressions/$target 2>out/fuzz/$target.log; then
    echo "fuzz: $target FOUND A PROBLEM: see out/fuzz/$target.log and $crashes/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" out/fuzz/$target.log | tr '\n' ' '; echo
done
exit $status
