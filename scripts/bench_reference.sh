#!/usr/bin/env bash
# nkc against the independent Python reference (bench/reference/nkc_reference.py) on the same work in the same run:
# the twelve bare metals of bench/reference/catalog12.json, end to end. Prints both times and the ratio (issue #21).
# Usage: scripts/bench_reference.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target nkc -j"$(nproc)" >/dev/null
python3 bench/reference/compare.py "$build/nkc" bench/reference/catalog12.json "${NKC_DATA_DIR:-../shared/data}"
