#!/usr/bin/env bash
# Sets up (apt packages, build; the build recompiles the LUT catalog) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
(cd build && ctest --output-on-failure -j"$(nproc)")
# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer (any report fails the test).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DNK_SANITIZE=ON -DNKC_REGENERATE=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$(nproc)")
# The build regenerated generated/ from the catalog: it must equal what is committed, byte for byte.
if git rev-parse --git-dir >/dev/null 2>&1 && ! git diff --quiet -- generated/; then
  echo "test: generated/ differs from the committed files (see git diff generated/): commit the compiler's new output" >&2
  git diff --stat -- generated/ >&2
  exit 1
fi
echo "test: all tests passed"
