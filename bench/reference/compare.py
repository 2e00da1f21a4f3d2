#!/usr/bin/env python3
"""Times nkc and the Python reference on the same work in the same run, end to end (process start to last byte
written): nkc compile of a catalog (its default outputs: LUTs, rough tables, every writer; the best of --runs) and
nkc_reference.py's smooth LUTs of the same catalog (once, checked against nkc's CSVs). Prints the ratio.
Usage: compare.py NKC CATALOG DATA_ROOT [--runs N]"""
import os
import subprocess
import sys
import tempfile
import time


def timed(cmd):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    return time.perf_counter() - t0, r.stdout


def main(argv):
    if len(argv) not in (4, 6):
        sys.exit(__doc__)
    nkc, catalog, data = argv[1:4]
    runs = int(argv[5]) if len(argv) == 6 else 5
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as out:
        # --no-cache: every run computes (a cached run reads the last one's results: no numerical work).
        fast = min(timed([nkc, "compile", "--no-cache", "--catalog", catalog, "--out", out + "/nkc"])[0]
                   for _ in range(runs))
        slow, check = timed([sys.executable, here + "/nkc_reference.py", catalog, data, out + "/py", "--check",
                             out + "/nkc"])
    print(check.strip())
    print("compare: nkc %.3f s (best of %d), Python reference %.2f s: nkc is %.0fx faster (goal: at least 50x)" %
          (fast, runs, slow, slow / fast))


if __name__ == "__main__":
    main(sys.argv)
