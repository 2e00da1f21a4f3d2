#!/usr/bin/env python3
"""No library of the project depends on itself through any chain of links (executables aside).

Usage: check_library_cycles.py CMAKE SOURCE_DIR. Configures SOURCE_DIR afresh in a scratch folder with
`cmake --graphviz` (the build-time LUT compile off: only the target graph matters), reads the link graph
from the .dot file and fails, naming the cycle, if any target reaches itself. It also checks that the graph
it read is the project's (nkcore, nk_gpu, nk_outputs present, nk_outputs -> nk_gpu -> nkcore), so that a
parse that found nothing cannot pass.
"""
import re
import subprocess
import sys
import tempfile


def read_graph(dot_text):
    """The libraries (every node but executables, which graphviz draws as eggs) and the links between them."""
    nodes = re.findall(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)",\s*shape\s*=\s*(\w+)', dot_text)
    names = {n: label for n, label, shape in nodes if shape != "egg"}
    edges = {}
    for a, b in re.findall(r'"(node\d+)"\s*->\s*"(node\d+)"', dot_text):
        if a in names and b in names:
            edges.setdefault(names[a], set()).add(names[b])
    return set(names.values()), edges


def find_cycle(edges):
    """A list of targets forming a cycle (first == last), or None (depth-first search, three colours)."""
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(edges):
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def main():
    cmake, source = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="nkc_cycles_") as build:
        r = subprocess.run([cmake, "-S", source, "-B", build, "-DNKC_REGENERATE=OFF", "--graphviz=" + build + "/deps.dot"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("cmake configure failed:\n" + r.stdout + r.stderr)
        with open(build + "/deps.dot") as f:
            nodes, edges = read_graph(f.read())
    for t in ("nkcore", "nk_gpu", "nk_outputs"):
        if t not in nodes:
            sys.exit(f"target {t} not in the graph: the .dot file was not read right")
    if "nk_gpu" not in edges.get("nk_outputs", ()) or "nkcore" not in edges.get("nk_gpu", ()):
        sys.exit("expected links nk_outputs -> nk_gpu -> nkcore are missing: the .dot file was not read right")
    if find_cycle({"a": {"b"}, "b": {"a"}}) is None:
        sys.exit("the cycle search misses a two-library cycle")
    cycle = find_cycle(edges)
    if cycle:
        sys.exit("library cycle: " + " -> ".join(cycle))
    print(f"no cycles among {len(nodes)} targets and {sum(len(v) for v in edges.values())} links")


if __name__ == "__main__":
    main()
