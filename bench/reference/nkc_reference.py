#!/usr/bin/env python3
"""An independent pure-Python reference for nkc's smooth LUTs (no numpy): the yardstick of issue #21's
"at least 50x the Python reference on the same work".

For every material of a catalog (bare entries only) it parses the dataset (FreeSnell .nk or
refractiveindex.info YAML 'tabulated nk'), resamples n, k linearly in wavelength onto 360-830 nm in 1 nm
steps, integrates the exact unpolarised Fresnel reflectance (Born & Wolf §1.5, complex arithmetic) against
the CIE 1931 2-degree observer under D65 at 1024 angles uniform in cos theta, carries XYZ to linear sRGB
(Bradford from the integrated white to D65, then the IEC 61966-2-1 primaries) and writes <name>.csv as nkc
does (theta_deg, cos_theta, r, g, b). Written from the formulas, not from nkc's code paths: what it shares
with nkc is the recipe (grid, observer, illuminant, space, angles).

Usage: nkc_reference.py CATALOG.json DATA_ROOT OUT_DIR [--check GENERATED_DIR]
--check compares every written LUT with nkc's CSV of the same name and prints the largest difference.
"""
import cmath
import json
import math
import os
import sys

HC_EV_NM = 1239.8419843320026  # CODATA 2018
GRID = [360.0 + i for i in range(471)]
ANGLES = 1024


def to_nm(unit, v):
    u = unit.lower()
    if u == "ev":
        return HC_EV_NM / v
    if u in ("um", "micron", "microns"):
        return v * 1e3
    if u == "nm":
        return v
    return 1e7 / v  # 1/cm


def parse_freesnell(path):
    rows, unit = [], None
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            fields = line.split(";")[0].split()
            if not fields:
                continue
            if unit is None:
                unit = fields[0]
                continue
            rows.append((to_nm(unit, float(fields[0])), float(fields[1]), float(fields[2])))
    return rows


def parse_yaml_nk(path):
    rows, in_data = [], False
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if s.startswith("data: |"):
                in_data = True
                continue
            if in_data:
                fields = s.split()
                if len(fields) != 3:
                    if rows:
                        break
                    continue
                try:
                    rows.append((float(fields[0]) * 1e3, float(fields[1]), float(fields[2])))
                except ValueError:
                    break
    return rows


def resample(rows):
    rows = sorted(set(rows))
    wl = [r[0] for r in rows]
    out_n, out_k, j = [], [], 0
    for x in GRID:
        while j + 2 < len(wl) and wl[j + 1] < x:
            j += 1
        t = (x - wl[j]) / (wl[j + 1] - wl[j])
        out_n.append(rows[j][1] + t * (rows[j + 1][1] - rows[j][1]))
        out_k.append(rows[j][2] + t * (rows[j + 1][2] - rows[j][2]))
    return out_n, out_k


def read_csv_columns(path):
    table = {}
    with open(path) as f:
        next(f)
        for line in f:
            v = [float(x) for x in line.strip().split(",")]
            table[v[0]] = v[1:]
    return [table[x] for x in GRID]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def inverse(m):
    (a, b, c), (d, e, f), (g, h, i) = m
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def xyz_of(x, y):
    return [x / y, 1.0, (1 - x - y) / y]


def xyz_to_srgb(white):
    prim = [xyz_of(0.64, 0.33), xyz_of(0.30, 0.60), xyz_of(0.15, 0.06)]
    p = [[prim[j][i] for j in range(3)] for i in range(3)]
    d65 = xyz_of(0.3127, 0.3290)
    s = matvec(inverse(p), d65)
    rgb_to_xyz = [[p[i][j] * s[j] for j in range(3)] for i in range(3)]
    brad = [[0.8951, 0.2664, -0.1614], [-0.7502, 1.7135, 0.0367], [0.0389, -0.0685, 1.0296]]
    src, dst = matvec(brad, white), matvec(brad, d65)
    scale = [[dst[0] / src[0], 0, 0], [0, dst[1] / src[1], 0], [0, 0, dst[2] / src[2]]]
    return matmul(inverse(rgb_to_xyz), matmul(inverse(brad), matmul(scale, brad)))


def fresnel(eta, cos_i):
    """Born & Wolf §1.5 / §14.2: unpolarised reflectance into eta = n + ik (ambient index 1)."""
    sin2 = max(0.0, 1 - cos_i * cos_i)
    cos_t = cmath.sqrt(1 - sin2 / (eta * eta))
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    if cos_i == 0:
        return 1.0
    return 0.5 * (abs(rs) ** 2 + abs(rp) ** 2)


def lut(n, k, weights, m):
    out = []
    etas = [complex(a, b) for a, b in zip(n, k)]
    for i in range(ANGLES):
        c = 1 - i / (ANGLES - 1)
        xyz = [0.0, 0.0, 0.0]
        for eta, w in zip(etas, weights):
            r = fresnel(eta, c)
            xyz[0] += r * w[0]
            xyz[1] += r * w[1]
            xyz[2] += r * w[2]
        out.append((c, matvec(m, xyz)))
    return out


def main(argv):
    if len(argv) not in (4, 6):
        sys.exit(__doc__)
    catalog, root, out = argv[1], argv[2], argv[3]
    check = argv[5] if len(argv) == 6 and argv[4] == "--check" else None
    obs = read_csv_columns(os.path.join(root, "cie/cie1931_2deg_xyz_1nm.csv"))
    d65 = [v[0] for v in read_csv_columns(os.path.join(root, "cie/cie_d65_1nm.csv"))]
    norm = sum(s * o[1] for s, o in zip(d65, obs))
    weights = [[s * o[c] / norm for c in range(3)] for s, o in zip(d65, obs)]
    white = [sum(w[c] for w in weights) for c in range(3)]
    m = xyz_to_srgb(white)
    os.makedirs(out, exist_ok=True)
    worst = 0.0
    for e in json.load(open(catalog))["materials"]:
        if "film" in e:
            continue
        path = os.path.join(root, e["dataset"])
        rows = parse_freesnell(path) if path.endswith(".nk") else parse_yaml_nk(path)
        table = lut(*resample(rows), weights, m)
        with open(os.path.join(out, e["name"] + ".csv"), "w") as f:
            f.write("theta_deg,cos_theta,r,g,b\n")
            for c, v in table:
                f.write("%.10g,%.10g,%.9g,%.9g,%.9g\n" % (math.degrees(math.acos(c)), c, v[0], v[1], v[2]))
        if check:
            with open(os.path.join(check, e["name"] + ".csv")) as f:
                next(f)
                for (c, v), line in zip(table, f):
                    ref = [float(x) for x in line.split(",")[2:]]
                    worst = max(worst, max(abs(a - b) for a, b in zip(v, ref)))
    if check:
        print("nkc_reference: largest |RGB difference| against %s: %.3g" % (check, worst))


if __name__ == "__main__":
    main(sys.argv)
