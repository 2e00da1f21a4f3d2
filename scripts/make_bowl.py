#!/usr/bin/env python3
"""Writes scenes/bowl.obj: a hemispherical bowl (inner radius 1, wall 0.06) opening up (+y), its lowest point
at the origin, with smooth vertex normals and every face wound counter-clockwise about its normals: the gold bowl of scenes/interreflections.json. Run from the
repository root: scripts/make_bowl.py > scenes/bowl.obj"""
import math

SEG_U, SEG_V, INNER, OUTER = 64, 16, 1.0, 1.06
v, vn, f = [], [], []


def shell(radius, inward):
    # Rings from the bottom pole (phi = 0) to the rim (phi = pi/2), centre at (0, OUTER, 0).
    base = len(v)
    v.append((0.0, OUTER - radius, 0.0)), vn.append((0.0, 1.0 if inward else -1.0, 0.0))
    for j in range(1, SEG_V + 1):
        phi = math.pi / 2 * j / SEG_V
        for i in range(SEG_U):
            t = 2 * math.pi * i / SEG_U
            d = (math.sin(phi) * math.cos(t), -math.cos(phi), math.sin(phi) * math.sin(t))
            v.append((radius * d[0], OUTER + radius * d[1], radius * d[2]))
            vn.append(tuple(-c if inward else c for c in d))
    ring = lambda j, i: base + 1 + (j - 1) * SEG_U + i % SEG_U  # 0-based index of ring j >= 1
    for i in range(SEG_U):  # the cap round the pole, then quads as two triangles
        tri = (base, ring(1, i), ring(1, i + 1))
        f.append(tri[::-1] if inward else tri)
    for j in range(1, SEG_V):
        for i in range(SEG_U):
            a, b, c, d = ring(j, i), ring(j, i + 1), ring(j + 1, i + 1), ring(j + 1, i)
            for tri in ((a, d, c), (a, c, b)):
                f.append(tri[::-1] if inward else tri)
    return lambda i: ring(SEG_V, i)


inner, outer = shell(INNER, True), shell(OUTER, False)
up = len(vn)
vn.append((0.0, 1.0, 0.0))
print("# scripts/make_bowl.py: a hemispherical bowl, inner radius %g, outer %g, %d x %d segments" % (INNER, OUTER, SEG_U, SEG_V))
for p in v:
    print("v %.5f %.5f %.5f" % p)
for n in vn:
    print("vn %.5f %.5f %.5f" % n)
for tri in f:
    print("f " + " ".join("%d//%d" % (k + 1, k + 1) for k in tri))
for i in range(SEG_U):  # the flat rim between the two shells, facing up
    a, b, c, d = inner(i), inner(i + 1), outer(i + 1), outer(i)
    print("f " + " ".join("%d//%d" % (k + 1, up + 1) for k in (a, c, d)))
    print("f " + " ".join("%d//%d" % (k + 1, up + 1) for k in (a, b, c)))
