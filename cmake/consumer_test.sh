#!/usr/bin/env bash
# The package as a user meets it: install this build into a temporary prefix, build examples/consumer against
# it with the Makefile and the Ninja generators, and check that
#   - the program's gold F0 (nklut::lookup at cos theta = 1 through the installed nk_lut.h) is generated/manifest.json's f0;
#   - a second build with nothing touched does not rerun nkc;
#   - touching a dataset the catalog names, or a CIE table, reruns it (and only once);
#   - nkc's cache recomputes nothing for a touched but unchanged dataset, and gold alone when au.nk is edited.
# The datasets and CIE tables are copied into the temporary folder, so they can be touched without touching
# the shared data. Exit 77 (a skip) when a generator or the data is missing.
# Usage: consumer_test.sh <nkc build dir> <nkc source dir> <data root>
set -euo pipefail
build=$1 src=$2 data=$3
for tool in make ninja python3; do
  command -v $tool >/dev/null || { echo "consumer_test: $tool not found (Debian: make, ninja-build, python3): skipped"; exit 77; }
done
[ -f "$data/nk/freesnell/au.nk" ] && [ -d "$data/cie" ] || { echo "consumer_test: no datasets at $data: skipped"; exit 77; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/nkc_consumer.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "consumer_test: FAILED: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/nkc include/nkc/nk_lut.h share/nkc/cie/catalog.json lib/cmake/nkc/nkcConfig.cmake lib/cmake/nkc/nkcTargets.cmake lib/cmake/nkc/nkc_add_luts.cmake; do
  [ -e "$tmp/prefix/$f" ] || fail "the install has no $f"
done
mkdir -p "$tmp/data/nk/freesnell"
cp -r "$data/cie" "$tmp/data/"
cp "$data/nk/freesnell/au.nk" "$data/nk/freesnell/cu.nk" "$tmp/data/nk/freesnell/"
chmod u+w "$tmp/data/nk/freesnell/au.nk"

expected=$(python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); print(*next(x["f0"] for x in m["materials"] if x["name"]=="gold"))' "$src/generated/manifest.json")

# build <dir> <log>: builds, and answers whether nkc ran (its COMMENT line is in the log).
ran_nkc() { cmake --build "$1" > "$2" 2>&1 || { cat "$2"; fail "build of $1"; }; grep -q "nkc: compiling" "$2"; }

for gen in "Unix Makefiles" Ninja; do
  b="$tmp/build-${gen// /_}"
  start=$(date +%s.%N)
  cmake -S "$src/examples/consumer" -B "$b" -G "$gen" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DNKC_DATA_DIR="$tmp/data" > "$tmp/configure.log" 2>&1 ||
    { cat "$tmp/configure.log"; fail "configure with $gen"; }
  ran_nkc "$b" "$tmp/1.log" || fail "$gen: the first build did not run nkc"
  out=$("$b/consumer") || fail "$gen: the consumer program failed"
  got=$(echo "$out" | sed -n 's/^gold F0 //p')
  python3 - "$got" "$expected" <<'PY' || fail "$gen: gold F0 '$got' is not generated/manifest.json's '$expected'"
import sys
got, want = [list(map(float, a.split())) for a in sys.argv[1:3]]
sys.exit(0 if len(got) == 3 and all(abs(a - b) <= 1e-6 for a, b in zip(got, want)) else 1)
PY
  grep -rqs -- "$tmp/prefix/bin/nkc" "$b" || fail "$gen: the build does not run the installed nkc"
  ran_nkc "$b" "$tmp/2.log" && fail "$gen: a build with nothing changed reran nkc"
  cache="$b/consumer_luts.nkc-cache"  # nkc's per-material cache; an entry rewritten is a new inode (rename)
  entries() { stat -c %i "$cache/gold.material" "$cache/copper.material" | tr '\n' ' '; }
  first=$(entries) || fail "$gen: no cache entries in $cache"
  sleep 1.1  # a coarse-timestamp file system must see the touch as newer (make compares mtimes)
  touch "$tmp/data/nk/freesnell/au.nk"
  ran_nkc "$b" "$tmp/3.log" || fail "$gen: touching au.nk did not rerun nkc"
  ran_nkc "$b" "$tmp/4.log" && fail "$gen: nkc reran after the rebuild with nothing changed"
  [ "$(entries)" = "$first" ] || fail "$gen: touching au.nk (same bytes) recomputed a material"
  sleep 1.1
  sed -i '1s/$/ /' "$tmp/data/nk/freesnell/au.nk"  # new bytes in gold's dataset: gold alone is recomputed
  ran_nkc "$b" "$tmp/4b.log" || fail "$gen: editing au.nk did not rerun nkc"
  read -r gold0 copper0 <<< "$first"
  read -r gold1 copper1 <<< "$(entries)"
  [ "$gold1" != "$gold0" ] && [ "$copper1" = "$copper0" ] ||
    fail "$gen: editing au.nk did not recompute gold alone (inodes gold $gold0 -> $gold1, copper $copper0 -> $copper1)"
  sleep 1.1
  touch "$tmp/data/cie/cie_d65_1nm.csv"
  ran_nkc "$b" "$tmp/5.log" || fail "$gen: touching the D65 table did not rerun nkc"
  ran_nkc "$b" "$tmp/6.log" && fail "$gen: nkc reran after the D65 rebuild with nothing changed"
  printf 'consumer_test: %s: built against the install, F0 checks, reruns exactly on a dataset or CIE change, recomputes gold alone after au.nk is edited (%.1f s)\n' \
    "$gen" "$(awk "BEGIN { print $(date +%s.%N) - $start }")"
done
echo "consumer_test: passed"
