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


def mse(a, b, keep=None):  # keep: per-pixel flags, the pixels counted (all when None)
    if keep is None:
        return sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)
    s = sum((a[i] - b[i]) ** 2 for i in range(len(a)) if keep[i // 3])
    return s / (3 * sum(keep))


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
    # The pixels that do not see the lamp (radiance 12; directly or in the mirror or glass): both renderers'
    # references below 2, for a second MSE, since the lamp's edges weigh heavily in the whole image's.
    halves = [load("%s/%s_ref_%s.exr" % (out, r, x))[2] for r in ("nkrender", "cycles") for x in "ab"]
    means = [[(x + y) / 2 for x, y in zip(halves[k], halves[k + 1])] for k in (0, 2)]
    off_lamp = [all(max(m[3 * i:3 * i + 3]) < 2 for m in means) for i in range(len(halves[0]) // 3)]
    for r in ("nkrender", "cycles"):
        w, h, _ = load("%s/%s_ref_a.exr" % (out, r))
        a, b = halves[0:2] if r == "nkrender" else halves[2:4]
        ref = [(x + y) / 2 for x, y in zip(a, b)]
        refs[r] = ref
        ref_mse, ref_mse_off = mse(a, b) / 4, mse(a, b, off_lamp) / 4
        one = times[(r, "one")][2]
        rows = []
        for (rr, name), (spp, seed, cpu, wall) in sorted(times.items(), key=lambda kv: kv[1][0]):
            if rr != r or not name.startswith("s"):
                continue
            _, _, img = load("%s/%s_%s.exr" % (out, r, name))
            e = mse(img, ref) - ref_mse
            e_off = mse(img, ref, off_lamp) - ref_mse_off
            t = (cpu - one) * spp / (spp - 1)  # N samples' cost without the start-up, scene and BVH
            eff = lambda m: 1 / (m * t) if m > 0 and t > 0 else None
            rows.append({"spp": spp, "seed": seed, "cpu_s": cpu, "render_cpu_s": t, "wall_s": wall, "mse": e,
                         "mse_uncorrected": e + ref_mse, "efficiency": eff(e), "mse_off_lamp": e_off,
                         "efficiency_off_lamp": eff(e_off)})
        ref_spp = times[(r, "ref_a")][0] + times[(r, "ref_b")][0]
        results[r] = {"reference_spp": ref_spp, "reference_mse": ref_mse, "reference_mse_off_lamp": ref_mse_off,
                      "one_spp_cpu_s": one, "renders": rows,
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
        noise = sum(mse(halves[k][c::3], halves[k + 1][c::3]) / 4 for k in (0, 2))  # both references' noise, this channel
        s2 = sum(x * x for x in nk[c::3]) / (len(nk) // 3)
        diff["rms_relative"].append(math.sqrt(max(d2 - noise, 0) / s2))
    results["reference_difference"] = diff
    # Equal-spp efficiency ratio nkrender / Cycles at each spp both ran.
    by_spp = {r: {row["spp"]: row for row in results[r]["renders"]} for r in ("nkrender", "cycles")}
    table = ["| spp | nkrender MSE | nkrender CPU s | nkrender efficiency | Cycles MSE | Cycles CPU s | "
             "Cycles efficiency | ratio | ratio off the lamp |", "|---|---|---|---|---|---|---|---|---|"]
    ratios = []
    for spp in sorted(set(by_spp["nkrender"]) | set(by_spp["cycles"])):
        n, c = by_spp["nkrender"].get(spp), by_spp["cycles"].get(spp)
        cell = lambda x: ("%.3g | %.2f | %.3g" % (x["mse"], x["render_cpu_s"], x["efficiency"] or float("nan"))
                          if x else " | | ")
        ratio = n["efficiency"] / c["efficiency"] if n and c and n["efficiency"] and c["efficiency"] else None
        off = (n["efficiency_off_lamp"] / c["efficiency_off_lamp"]
               if n and c and n["efficiency_off_lamp"] and c["efficiency_off_lamp"] else None)
        if ratio:
            ratios.append(ratio)
        table.append("| %d | %s | %s | %s | %s |" % (spp, cell(n), cell(c), "%.2f" % ratio if ratio else "",
                                                     "%.2f" % off if off else ""))
    results["efficiency_ratio_nkrender_over_cycles"] = ratios
    # Efficiency should not depend on the spp (MSE ~ 1 / spp): each renderer's geometric mean over its sample counts.
    gmean = lambda xs: math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")
    g = {(r, k): gmean([row[k] for row in results[r]["renders"] if row[k]])
         for r in ("nkrender", "cycles") for k in ("efficiency", "efficiency_off_lamp")}
    results["geometric_mean_efficiency"] = {"%s %s" % rk: v for rk, v in g.items()}
    results["off_lamp_pixels"] = sum(off_lamp)
    with open(out + "/results.json", "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
    with open(out + "/table.md", "w") as f:
        f.write("\n".join(table) + "\n\n")
        f.write("geometric mean efficiency over the sample counts: nkrender %.3g, Cycles %.3g, ratio %.2f; off the lamp "
                "%.3g, %.3g, ratio %.2f\n" % (g[("nkrender", "efficiency")], g[("cycles", "efficiency")],
                                             g[("nkrender", "efficiency")] / g[("cycles", "efficiency")],
                                             g[("nkrender", "efficiency_off_lamp")], g[("cycles", "efficiency_off_lamp")],
                                             g[("nkrender", "efficiency_off_lamp")] / g[("cycles", "efficiency_off_lamp")]))
        f.write("reference means (R, G, B): nkrender %s, Cycles %s; Cycles / nkrender - 1: %s; "
                "per-pixel RMS difference over nkrender's RMS (noise removed): %s\n" %
                tuple(" ".join("%.4f" % v for v in x)
                      for x in (mean_nk, mean_cy, diff["mean_relative"], diff["rms_relative"])))
        f.write("reference MSE (own noise): nkrender %.3g, Cycles %.3g; off the lamp (%d of %d pixels): %.3g, %.3g\n" %
                (results["nkrender"]["reference_mse"], results["cycles"]["reference_mse"], sum(off_lamp),
                 len(off_lamp), results["nkrender"]["reference_mse_off_lamp"],
                 results["cycles"]["reference_mse_off_lamp"]))
    print("\n".join(table))
    # The picture: nkrender's reference | Cycles' reference | 4 x |difference|.
    d = [4 * abs(x - y) for x, y in zip(nk, cy)]
    side_by_side(out + "/side_by_side.png", w, h, [nk, cy, d])
    # Near equal time: Cycles' cheapest render beside nkrender's render of the nearest CPU time.
    c0 = min(results["cycles"]["renders"], key=lambda row: row["spp"])
    n0 = min(results["nkrender"]["renders"], key=lambda row: abs(row["render_cpu_s"] - c0["render_cpu_s"]))
    results["equal_time_picture"] = {"nkrender_spp": n0["spp"], "nkrender_cpu_s": n0["render_cpu_s"],
                                     "cycles_spp": c0["spp"], "cycles_cpu_s": c0["render_cpu_s"]}
    side_by_side(out + "/equal_time.png", w, h,
                 [load("%s/nkrender_s%d.exr" % (out, n0["spp"]))[2], load("%s/cycles_s%d.exr" % (out, c0["spp"]))[2]])
    with open(out + "/results.json", "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
    print("equal_time.png: nkrender %d spp (%.1f CPU s) | Cycles %d spp (%.1f CPU s)" %
          (n0["spp"], n0["render_cpu_s"], c0["spp"], c0["render_cpu_s"]))


main()
