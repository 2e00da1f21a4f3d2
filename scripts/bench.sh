#!/usr/bin/env bash
# Sets up, builds the benchmarks and runs them all: prints the table and writes bench/results.json; then times nkc
# against the Python reference (scripts/bench_reference.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
cmake --build build --target bench -j"$(nproc)"
./build/nk_bench --benchmark_out=bench/results.json --benchmark_out_format=json "$@"
echo "bench: results in bench/results.json"
scripts/bench_reference.sh build  # nkc against the Python reference on the 12-metal catalog, in the same run
