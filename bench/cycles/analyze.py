# Reads the renders of scripts/cycles_compare.sh (EXRs through Blender's image loader; pure Python, Debian's Blender
# has no numpy) and writes the efficiency table, results.json and the side-by-side picture.
#
#   blender -b --factory-startup --python bench/cycles/analyze.py -- OUT_DIR
#
# OUT_DIR holds times.tsv (renderer, name, spp, seed, cpu_s, wall_s; names ref_a/ref_b/one/s<spp>) and the EXRs
# <renderer>_<name>.exr. Per renderer: MSE of each render against the mean of its own two reference halves, minus
# the reference's own MSE, estimated as mean((a - b)^2) / 4 (docs/studies/integrators.md); CPU seconds minus the
# 1-spp render's; efficiency 1 / (MSE x CPU s).
import json
import math
import struct
import sys
import zlib

import bpy


def load(path):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = img.pixels[:]  # RGBA, bottom row first, linear floats
    bpy.data.images.remove(img)
    rgb = [px[i + c] for i in range(0, len(px), 4) for c in range(3)]
    return w, h, rgb


def mse(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)


def srgb8(v):
    v = max(0.0, min(1.0, v))
    return int(255 * (12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055) + 0.5)


def write_png(path, w, h, rows):  # rows: top first, each a list of 3w floats (linear)
    raw = b"".join(b"\x00" + bytes(srgb8(v) for v in row) for row in rows)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def rows_of(w, h, rgb):  # Blender's bottom-first pixels to top-first rows
    return [rgb[(h - 1 - y) * 3 * w:(h - y) * 3 * w] for y in range(h)]


def side_by_side(path, w, h, images, gap=4):
    rows = []
    for y in range(h):
        row = []
        for k, img in enumerate(images):
            if k:
                row += [1.0] * 3 * gap
            row += img[(h - 1 - y) * 3 * w:(h - y) * 3 * w]
        rows.append(row)
    write_png(path, len(rows[0]) // 3, h, rows)


def channel_means(rgb):
    n = len(rgb) // 3
    return [sum(rgb[c::3]) / n for c in range(3)]


def main():
    out = sys.argv[sys.argv.index("--") + 1]
    times = {}
    with open(out + "/times.tsv") as f:
        next(f)
        for line in f:
            r, name, spp, seed, cpu, wall = line.split()
            times[(r, name)] = (int(spp), int(seed), float(cpu), float(wall))
    results, refs = {}, {}
    for r in ("nkrender", "cycles"):
        w, h, a = load("%s/%s_ref_a.exr" % (out, r))
        _, _, b = load("%s/%s_ref_b.exr" % (out, r))
        ref = [(x + y) / 2 for x, y in zip(a, b)]
        refs[r] = ref
        ref_mse = mse(a, b) / 4
        one = times[(r, "one")][2]
        rows = []
        for (rr, name), (spp, seed, cpu, wall) in sorted(times.items(), key=lambda kv: kv[1][0]):
            if rr != r or not name.startswith("s"):
                continue
            _, _, img = load("%s/%s_%s.exr" % (out, r, name))
            e = mse(img, ref) - ref_mse
            t = cpu - one
            rows.append({"spp": spp, "seed": seed, "cpu_s": cpu, "render_cpu_s": t, "wall_s": wall, "mse": e,
                         "mse_uncorrected": e + ref_mse, "efficiency": 1 / (e * t) if e > 0 and t > 0 else None})
        ref_spp = times[(r, "ref_a")][0] + times[(r, "ref_b")][0]
        results[r] = {"reference_spp": ref_spp, "reference_mse": ref_mse, "one_spp_cpu_s": one, "renders": rows,
                      "reference_cpu_s": times[(r, "ref_a")][2] + times[(r, "ref_b")][2] - 2 * one,
                      "mean": channel_means(ref)}
    nk, cy = refs["nkrender"], refs["cycles"]
    mean_nk, mean_cy = results["nkrender"]["mean"], results["cycles"]["mean"]
    diff = {"mean_relative": [cy_c / nk_c - 1 for nk_c, cy_c in zip(mean_nk, mean_cy)],
            # The per-pixel RMS difference of the two references, minus both references' noise, over the RMS
            # of nkrender's reference, per channel.
            "rms_relative": []}
    for c in range(3):
        d2 = sum((x - y) ** 2 for x, y in zip(nk[c::3], cy[c::3])) / (len(nk) // 3)
        noise = 3 * (results["nkrender"]["reference_mse"] + results["cycles"]["reference_mse"])  # per channel
        s2 = sum(x * x for x in nk[c::3]) / (len(nk) // 3)
        diff["rms_relative"].append(math.sqrt(max(d2 - noise, 0) / s2))
    results["reference_difference"] = diff
    # Equal-spp efficiency ratio nkrender / Cycles at each spp both ran.
    by_spp = {r: {row["spp"]: row for row in results[r]["renders"]} for r in ("nkrender", "cycles")}
    table = ["| spp | nkrender MSE | nkrender CPU s | nkrender efficiency | Cycles MSE | Cycles CPU s | "
             "Cycles efficiency | ratio |", "|---|---|---|---|---|---|---|---|"]
    ratios = []
    for spp in sorted(set(by_spp["nkrender"]) | set(by_spp["cycles"])):
        n, c = by_spp["nkrender"].get(spp), by_spp["cycles"].get(spp)
        cell = lambda x: ("%.3g | %.2f | %.3g" % (x["mse"], x["render_cpu_s"], x["efficiency"] or float("nan"))
                          if x else "| |")
        ratio = n["efficiency"] / c["efficiency"] if n and c and n["efficiency"] and c["efficiency"] else None
        if ratio:
            ratios.append(ratio)
        table.append("| %d | %s | %s | %s |" % (spp, cell(n), cell(c), "%.2f" % ratio if ratio else ""))
    results["efficiency_ratio_nkrender_over_cycles"] = ratios
    with open(out + "/results.json", "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
    with open(out + "/table.md", "w") as f:
        f.write("\n".join(table) + "\n\n")
        f.write("reference means (R, G, B): nkrender %s, Cycles %s; Cycles / nkrender - 1: %s; "
                "per-pixel RMS difference over nkrender's RMS (noise removed): %s\n" %
                tuple(" ".join("%.4f" % v for v in x)
                      for x in (mean_nk, mean_cy, diff["mean_relative"], diff["rms_relative"])))
        f.write("reference MSE (own noise): nkrender %.3g, Cycles %.3g\n" %
                (results["nkrender"]["reference_mse"], results["cycles"]["reference_mse"]))
    print("\n".join(table))
    # The picture: nkrender's reference | Cycles' reference | 4 x |difference|.
    d = [4 * abs(x - y) for x, y in zip(nk, cy)]
    side_by_side(out + "/side_by_side.png", w, h, [nk, cy, d])


main()
