#include "material_report.h"

#include <ImfStringAttribute.h>
#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "catalog.h"
#include "ciede2000.h"
#include "cheap_models.h"
#include "data_path.h"
#include "dataset.h"
#include "film_lut.h"
#include "film_shortcuts.h"
#include "gnuplot.h"
#include "image_compare.h"
#include "image_io.h"
#include "json_file.h"
#include "parallel.h"
#include "progress.h"
#include "recipe.h"
#include "renderer.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A PNG as a data: URI, so the HTML page carries its images (OpenSSL's base64).
std::string data_uri(const std::string& png) {
  const std::string bytes = read_bytes(png);
  std::string out(4 * ((bytes.size() + 2) / 3) + 1, '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()));
  out.resize(static_cast<size_t>(n));
  return "data:image/png;base64," + out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// R, G, B against θ: the exact LUT (solid), Schlick (dashed) and the F82-tint fit (dotted).
void plot_reflectance(const std::string& png, const nklut::Lut& lut, const json& models) {
  const nk::Vec3 f0{models["schlick"]["f0"][0], models["schlick"]["f0"][1], models["schlick"]["f0"][2]};
  nk::F82Tint f82{f0, {}, {}, {models["f82_tint"]["a"][0], models["f82_tint"]["a"][1], models["f82_tint"]["a"][2]}};
  std::string data[3];  // exact, schlick, f82 as "θ r g b" rows
  for (int i = 0; i <= 360; ++i) {
    const double deg = 0.25 * i, mu = i == 360 ? 0.0 : std::cos(deg * M_PI / 180);
    const nklut::Rgb e = nklut::lookup(lut, static_cast<float>(mu));
    const nk::Vec3 s = nk::schlick(f0, mu), t = nk::f82_tint(f82, mu);
    data[0] += fmt("%.2f", deg) + " " + fmt("%.6f", e.r) + " " + fmt("%.6f", e.g) + " " + fmt("%.6f", e.b) + "\n";
    data[1] += fmt("%.2f", deg) + " " + fmt("%.6f", s[0]) + " " + fmt("%.6f", s[1]) + " " + fmt("%.6f", s[2]) + "\n";
    data[2] += fmt("%.2f", deg) + " " + fmt("%.6f", t[0]) + " " + fmt("%.6f", t[1]) + " " + fmt("%.6f", t[2]) + "\n";
  }
  std::string s = "set terminal pngcairo size 720,420 font ',10'\nset output '" + png + "'\n";
  s += "set title '" + std::string(lut.meta.display_name) + ": reflectance against angle of incidence (linear " +
       lut.meta.color_space + ", " + lut.meta.illuminant +
       ")'\nset xlabel 'angle of incidence (degrees)'\nset ylabel 'reflectance'\nset xrange [0:90]\nset xtics 10\n"
       "set grid\nset key left bottom\n$exact << EOD\n" +
       data[0] + "EOD\n$schlick << EOD\n" + data[1] + "EOD\n$f82 << EOD\n" + data[2] + "EOD\n";
  const char* colour[3] = {"#d62728", "#2ca02c", "#1f77b4"};
  const char* name[3] = {"R", "G", "B"};
  s += "plot ";
  for (int c = 0; c < 3; ++c)
    s += std::string(c ? ", " : "") + "$exact using 1:" + std::to_string(c + 2) + " with lines lw 2.5 lc rgb '" +
         colour[c] + "' title '" + name[c] + " exact', $schlick using 1:" + std::to_string(c + 2) +
         " with lines dt 2 lw 1.2 lc rgb '" + colour[c] + "' title '" + name[c] +
         " Schlick', $f82 using 1:" + std::to_string(c + 2) + " with lines dt 3 lw 1.5 lc rgb '" + colour[c] +
         "' title '" + name[c] + " F82-tint'";
  nkr::run_gnuplot(s + "\n");
}

void plot_nk(const std::string& png, const std::string& title, const nk::Resampled& nk, const nk::WavelengthGrid& g) {
  std::string rows;
  for (int i = 0; i < g.size(); ++i)
    rows += fmt("%.1f", g.at(i)) + " " + fmt("%.6f", nk.n[i]) + " " + fmt("%.6f", nk.k[i]) + "\n";
  nkr::run_gnuplot("set terminal pngcairo size 720,320 font ',10'\nset output '" + png + "'\nset title '" + title +
                   ": n and k over the visible range'\nset xlabel 'wavelength (nm)'\nset ylabel 'n'\nset y2label "
                   "'k'\nset ytics nomirror\n"
                   "set y2tics\nset xrange [360:830]\nset grid\nset key top center\n$d << EOD\n" +
                   rows +
                   "EOD\nplot $d using 1:2 with lines lw 2 lc rgb '#9467bd' title 'n', $d using 1:3 axes x1y2 with "
                   "lines lw 2 lc rgb '#ff7f0e' title 'k'\n");
}

// One metal sphere in a uniform grey sky with a rectangular light above: no Russian roulette, so the LUT
// and the spectral render follow the same paths and differ only by the Fresnel values.
nkr::Scene swatch_scene(const nkr::MetalLibrary& metals, int metal) {
  nkr::Scene s;
  s.metals = metals;
  nkr::Material m;
  m.type = nkr::MaterialType::conductor, m.metal = metal, m.roughness = 0.08f;
  s.materials.push_back(m);
  nkr::Material lamp;
  lamp.albedo = {0, 0, 0}, lamp.emission = {12, 12, 12};
  s.materials.push_back(lamp);
  nkr::Material floor;
  floor.albedo = {0.5f, 0.5f, 0.5f};
  s.materials.push_back(floor);
  s.spheres.push_back({{0, 0, 0}, 1, 0});
  s.quads.emplace_back(nkr::V3{-1.5f, 3, -1.0f}, nkr::V3{2, 0, 0}, nkr::V3{0, 0, 2}, 1);  // u × v points down
  s.quads.emplace_back(nkr::V3{-8, -1, 8}, nkr::V3{16, 0, 0}, nkr::V3{0, 0, -16}, 2);
  s.environment = {0.45f, 0.47f, 0.52f};
  s.camera.position = {0, 0.8f, 4.2f}, s.camera.look_at = {0, 0, 0}, s.camera.vfov_deg = 32;
  s.collect_lights();
  return s;
}

// ΔE00 shown as white in the difference row: 1e-4, ten thousand times below a visible difference.
constexpr double kDeltaEWhite = 1e-4;

struct Swatch {
  nkr::Image lut, spectral, delta_e;
  double max_de = 0, p99_de = 0;
};

Swatch render_swatch(const nkr::MetalLibrary& lut_lib, const nkr::MetalLibrary& spectral_lib, int metal,
                     const ReportOptions& o, const nk::ColorSpace& space) {
  nkr::RenderSettings rs;
  rs.width = rs.height = o.swatch_size, rs.spp = o.swatch_spp, rs.threads = o.threads, rs.seed = 5;
  rs.integrator.max_depth = 4, rs.integrator.rr_depth = 1000;
  nkr::RenderStats stats;
  Swatch w;
  w.lut = nkr::render(swatch_scene(lut_lib, metal), rs, stats);
  w.spectral = nkr::render(swatch_scene(spectral_lib, metal), rs, stats);
  w.delta_e = {w.lut.width, w.lut.height, std::vector<float>(w.lut.rgb.size())};
  std::vector<double> de;
  for (int y = 0; y < w.lut.height; ++y)
    for (int x = 0; x < w.lut.width; ++x) {
      const nkr::V3 a = w.lut.at(x, y), b = w.spectral.at(x, y);
      const double d = nk::delta_e_rgb({a.x, a.y, a.z}, {b.x, b.y, b.z}, space);
      de.push_back(d);
      const float grey = static_cast<float>(std::min(1.0, d / kDeltaEWhite));
      float* p = &w.delta_e.rgb[(static_cast<size_t>(y) * w.lut.width + x) * 3];
      p[0] = p[1] = p[2] = grey * grey * grey;  // the PNG's sRGB curve would otherwise lift small values
    }
  std::sort(de.begin(), de.end());
  w.max_de = de.back(), w.p99_de = de[static_cast<size_t>(0.99 * (de.size() - 1))];
  return w;
}

}  // namespace

int run_report(const ReportOptions& o) {
  const json manifest = nk::read_json_file(o.manifest);
  const nkr::MetalLibrary lut_lib = nkr::load_manifest_metals(o.manifest);
  nkr::MetalLibrary spectral_lib = lut_lib;
  nkr::enable_spectral_fresnel(spectral_lib, o.data_dir);
  const json& settings = manifest["settings"];
  const nk::ColorSpace space = nk::color_space(settings["color_space"]["name"]);
  // Everything is rebuilt from the manifest's own recipe: its grid, its catalogs.
  const nk::Recipe recipe = nk::recipe_from_json(settings, o.manifest);
  const nk::WavelengthGrid& grid = recipe.grid;
  fs::create_directories(o.out);
  const auto roots = nk::data_search_path(o.data_dir);

  std::string rows, sections;
  std::vector<Swatch> swatches;
  nkr::Progress progress("report ");
  const int count = static_cast<int>(lut_lib.luts.size());
  for (int i = 0; i < count; ++i) {
    const nklut::Lut& lut = lut_lib.luts[i];
    const json& m = manifest["materials"][i];
    const std::string name = lut.meta.name;
    plot_reflectance(o.out + "/" + name + "_reflectance.png", lut, m["models"]);
    const nk::Resampled nk =
        nk::resample(nk::load_dataset(nk::resolve_catalog_file(recipe.catalog, lut.meta.source, roots)), grid,
                     recipe.interpolation, recipe.extrapolation);
    plot_nk(o.out + "/" + name + "_nk.png", lut.meta.display_name, nk, grid);
    swatches.push_back(render_swatch(lut_lib, spectral_lib, i, o, space));
    const Swatch& sw = swatches.back();
    auto err = [&](const char* model) {
      const json& e = m["models"][model]["error"];
      return fmt("%.2f", e["max_de00"].get<double>()) + " at " + fmt("%.1f", e["angle_of_max_deg"].get<double>()) +
             "&deg; (mean " + fmt("%.2f", e["mean_de00"].get<double>()) + ")";
    };
    auto rgb = [&](const json& v) {
      return fmt("%.3f", v[0].get<double>()) + ", " + fmt("%.3f", v[1].get<double>()) + ", " +
             fmt("%.3f", v[2].get<double>());
    };
    auto patch = [&](const json& v) {
      auto enc = [&](int c) { return static_cast<int>(std::lround(255 * nk::srgb_encode(v[c].get<float>()))); };
      return "<span class=patch style='background:rgb(" + std::to_string(enc(0)) + "," + std::to_string(enc(1)) + "," +
             std::to_string(enc(2)) + ")'></span>";
    };
    rows += "<tr><td><a href='#" + name + "'>" + html_escape(lut.meta.display_name) + "</a></td><td>" + patch(m["f0"]) +
            rgb(m["f0"]) + "</td><td>" + patch(m["f82"]) + rgb(m["f82"]) + "</td><td>" + err("schlick") + "</td><td>" +
            err("f82_tint") + "</td><td>" + err("rgb_projected_ior") + "</td><td>" + err("rgb_sampled_ior") +
            "</td><td>" + fmt("%.1e", sw.max_de) + " / " + fmt("%.1e", sw.p99_de) + "</td><td class=cite>" +
            html_escape(lut.meta.citation) + "</td></tr>\n";
    sections += "<h2 id='" + name + "'>" + html_escape(lut.meta.display_name) + "</h2><p class=cite>" +
                html_escape(lut.meta.citation) + " &mdash; " + html_escape(lut.meta.source) +
                "</p><p>F82-tint parameters: F0 = " + rgb(m["models"]["f82_tint"]["f0"]) +
                ", tint = " + rgb(m["models"]["f82_tint"]["tint"]) + " (a = " + rgb(m["models"]["f82_tint"]["a"]) +
                "). RGB-projected n = " + rgb(m["models"]["rgb_projected_ior"]["n"]) +
                ", k = " + rgb(m["models"]["rgb_projected_ior"]["k"]) + ".</p><img src='" +
                data_uri(o.out + "/" + name + "_reflectance.png") + "'><img src='" +
                data_uri(o.out + "/" + name + "_nk.png") + "'>\n";
    progress(i + 1, count);
  }
  progress.finish();

  // The swatch sheet: LUT, spectral and ΔE00 rows, one column per metal.
  std::vector<const nkr::Image*> lut_row, spectral_row, de_row;
  for (const auto& s : swatches)
    lut_row.push_back(&s.lut), spectral_row.push_back(&s.spectral), de_row.push_back(&s.delta_e);
  const nkr::Crop whole{0, 0, o.swatch_size, o.swatch_size};
  const nkr::Image a = nkr::crop_grid(lut_row, whole, 1, 4), b = nkr::crop_grid(spectral_row, whole, 1, 4),
                   c = nkr::crop_grid(de_row, whole, 1, 4);
  nkr::Image sheet{a.width, 3 * a.height + 8,
                   std::vector<float>(static_cast<size_t>(a.width) * (3 * a.height + 8) * 3, 0.0f)};
  for (int k = 0; k < 3; ++k) {
    const nkr::Image& src = k == 0 ? a : k == 1 ? b : c;
    std::copy(src.rgb.begin(), src.rgb.end(), sheet.rgb.begin() + static_cast<long>(k) * (a.height + 4) * a.width * 3);
  }
  const std::string raw = o.out + "/swatches_unlabelled.png", sheet_png = o.out + "/swatches.png";
  nk::write_png_srgb(raw, sheet.width, sheet.height, sheet.rgb);
  std::vector<std::string> labels;
  double worst_max = 0, worst_p99 = 0;
  for (size_t i = 0; i < swatches.size(); ++i) {
    labels.push_back(std::string(lut_lib.luts[i].meta.display_name) + "\nmax " + fmt("%.0e", swatches[i].max_de) +
                     "\np99 " + fmt("%.0e", swatches[i].p99_de));
    worst_max = std::max(worst_max, swatches[i].max_de), worst_p99 = std::max(worst_p99, swatches[i].p99_de);
  }
  nkr::label_image(raw, sheet_png, sheet.width, sheet.height, 64, static_cast<int>(swatches.size()), labels);
  fs::remove(raw);

  const std::string html =
      "<!doctype html><html><head><meta charset='utf-8'><title>nkc material report</title><style>"
      "body{font-family:sans-serif;margin:2em;max-width:1500px}table{border-collapse:collapse;font-size:13px}"
      "td,th{border:1px solid #ccc;padding:4px "
      "6px;vertical-align:top}th{background:#eee}.cite{color:#555;font-size:12px}"
      ".patch{display:inline-block;width:14px;height:14px;margin-right:4px;vertical-align:middle;border:1px solid "
      "#888}img{max-width:100%}"
      "</style></head><body><h1>nkc material report</h1><p>Manifest " +
      html_escape(o.manifest) + ": " + std::to_string(count) + " materials, " +
      std::to_string(settings["angles"].get<int>()) + " angles (" + settings["parametrisation"].get<std::string>() +
      "), illuminant " + settings["illuminant"]["name"].get<std::string>() + ", linear " +
      settings["color_space"]["name"].get<std::string>() + ", ambient index " +
      fmt("%g", settings["ambient_ior"].get<double>()) +
      ".</p>"
      "<p>Colour errors are CIEDE2000 against the exact spectral integral over &theta; = 0&ndash;90&deg;, through "
      "CIELAB with the space's white; "
      "&Delta;E<sub>00</sub> &lt; 1 is below what an observer notices side by side. Cheap models: Schlick with F0 from "
      "the LUT; the F82-tint model "
      "(Schlick minus a&middot;&mu;(1&minus;&mu;)<sup>6</sup>, a fitted at &mu; = 1/7); n and k reduced to RGB by "
      "projection of each spectrum, or "
      "sampled at 630, 532 and 465 nm, then Fresnel per channel.</p>"
      "<table><tr><th>metal</th><th>F0</th><th>F82</th><th>Schlick max "
      "&Delta;E<sub>00</sub></th><th>F82-tint</th><th>RGB-projected n, k</th>"
      "<th>3-wavelength n, k</th><th>swatch LUT vs spectral: max / p99 "
      "&Delta;E<sub>00</sub></th><th>citation</th></tr>\n" +
      rows + "</table><h2>Swatches</h2><p>Each metal (GGX &alpha; = 0.08) under the same light, " +
      std::to_string(o.swatch_spp) +
      " spp, same seed: top row with the LUT, middle with the full spectral Fresnel integral at every hit, bottom the "
      "per-pixel "
      "&Delta;E<sub>00</sub> between them (white = 1e-4, black = 0; a visible difference is 1). Largest difference "
      "over all swatches: max " +
      fmt("%.1e", worst_max) + ", 99th percentile " + fmt("%.1e", worst_p99) + ".</p><img src='" + data_uri(sheet_png) +
      "'>\n" + sections + "</body></html>\n";
  nk::write_text_atomically(o.out + "/index.html", html);
  std::printf(
      "nkc report: %d materials -> %s/index.html (plots, swatches.png); LUT vs spectral swatches: max dE00 %.2e, p99 "
      "%.2e\n",
      count, o.out.c_str(), worst_max, worst_p99);
  return 0;
}

// ---- nkc film-report ------------------------------------------------------------------------------------
// A subcommand of its own rather than a section of `nkc report`: it needs no swatch renders, and its 1 nm
// thickness sweep over five coatings would slow the report (and its test) for the bare metals.

namespace {

// A coated material of the manifest: its shipped film table and the exact spectrum it was compiled from.
struct Coated {
  std::string name, display;
  const nklut::FilmLut* lut;
  nk::FilmSpectrum spectrum;
};

std::vector<Coated> coated_materials(const nkr::MetalLibrary& lib, const nk::Recipe& r,
                                     const std::vector<std::string>& roots) {
  auto on_grid = [&](const std::string& d) {
    return nk::resample(nk::load_dataset(nk::resolve_catalog_file(r.catalog, d, roots)), r.grid, r.interpolation,
                        r.extrapolation);
  };
  std::vector<Coated> out;
  for (const nklut::Lut& l : lib.luts)
    if (l.film)
      out.push_back({l.meta.name, l.meta.display_name, l.film,
                     nk::film_spectrum(on_grid(l.meta.source), on_grid(l.film->film), r.grid, r.ambient_ior)});
  return out;
}

// The two angles of every comparison: normal incidence and 60°.
constexpr double kAngleDeg[2] = {0, 60};
double mu_of(int a) { return a == 0 ? 1.0 : 0.5; }

// ΔE00 shown as white in a ramp's difference band: the film LUT's own target.
constexpr double kRampDeltaEWhite = 0.5;
constexpr int kRampBands = 6;  // LUT, exact, ΔE00 at 0°, then at 60°

struct Ramp {
  std::vector<double> d;                   // ramp_width thicknesses over the LUT's range
  std::vector<nk::Vec3> band[kRampBands];  // LUT, exact, (ΔE00, ΔE00, ΔE00) per angle
  double worst = 0, worst_d = 0, worst_deg = 0;
};

Ramp thickness_ramp(const Coated& m, const nk::Colorimetry& c, int width, int threads) {
  Ramp r;
  const double lo = m.lut->d_min_nm, hi = m.lut->d_max_nm;
  for (int j = 0; j < width; ++j) r.d.push_back(j == width - 1 ? hi : lo + (hi - lo) * j / (width - 1));
  for (auto& b : r.band) b.resize(r.d.size());
  nk::parallel_for(r.d.size(), threads, [&](size_t j) {
    for (int a = 0; a < 2; ++a) {
      const nklut::Rgb l = nklut::lookup_film(*m.lut, static_cast<float>(mu_of(a)), static_cast<float>(r.d[j]));
      const nk::Vec3 lut{l.r, l.g, l.b}, exact = nk::film_rgb(m.spectrum, c, mu_of(a), r.d[j]);
      const double de = nk::delta_e_rgb(lut, exact, c.space);
      r.band[3 * a][j] = lut, r.band[3 * a + 1][j] = exact, r.band[3 * a + 2][j] = {de, de, de};
    }
  });
  for (int a = 0; a < 2; ++a)
    for (size_t j = 0; j < r.d.size(); ++j)
      if (r.band[3 * a + 2][j][0] > r.worst)
        r.worst = r.band[3 * a + 2][j][0], r.worst_d = r.d[j], r.worst_deg = kAngleDeg[a];
  return r;
}

int srgb8(double linear) {
  return static_cast<int>(std::lround(255 * nk::srgb_encode(static_cast<float>(std::clamp(linear, 0.0, 1.0)))));
}

// The ramps as one gnuplot figure: a panel per material, thickness along x, the six bands along y.
void plot_ramps(const std::string& png, const std::vector<Coated>& ms, const std::vector<Ramp>& ramps,
                const std::string& space) {
  const int h = 150;
  std::string s = "set encoding utf8\nset terminal pngcairo noenhanced size 1000," +
                  std::to_string(h * static_cast<int>(ms.size()) + 40) + " font ',9'\nset output '" + png +
                  "'\nset multiplot layout " + std::to_string(ms.size()) +
                  ",1 title 'Film thickness ramps: "
                  "the LUT (bilinear) beside the exact spectral integral, linear " +
                  space + " shown as sRGB; ΔE00 bands white at " + fmt("%.1f", kRampDeltaEWhite) +
                  "'\nset xlabel 'film thickness d (nm)' offset 0,0.8\nunset key\nset tics out\n"
                  "set ytics ('LUT 0°' 5, 'exact 0°' 4, 'ΔE00 0°' 3, 'LUT 60°' 2, 'exact 60°' 1, 'ΔE00 60°' 0)\nset "
                  "yrange [-0.5:5.5]\n"
                  "set lmargin 12\nset rmargin 3\n";
  for (size_t k = 0; k < ms.size(); ++k) {
    const Ramp& r = ramps[k];
    std::string data;
    for (int b = kRampBands - 1; b >= 0; --b) {
      const int y = kRampBands - 1 - b;
      for (size_t j = 0; j < r.d.size(); ++j) {
        const nk::Vec3& v = r.band[b][j];
        const bool de = b % 3 == 2;
        const int R = de ? static_cast<int>(std::lround(255 * std::min(1.0, v[0] / kRampDeltaEWhite))) : srgb8(v[0]);
        const int G = de ? R : srgb8(v[1]), B = de ? R : srgb8(v[2]);
        data += fmt("%.3f", r.d[j]) + " " + std::to_string(y) + " " + std::to_string(R) + " " + std::to_string(G) +
                " " + std::to_string(B) + "\n";
      }
      data += "\n";
    }
    const double half = 0.5 * (r.d[1] - r.d[0]);
    s += "$r" + std::to_string(k) + " << EOD\n" + data + "EOD\nset title '" + ms[k].display + " (" + ms[k].name +
         "): worst ΔE00 " + fmt("%.3f", r.worst) + " at d = " + fmt("%.1f", r.worst_d) + " nm, " +
         fmt("%.0f", r.worst_deg) + "°'\nset xrange [" + fmt("%g", r.d.front() - half) + ":" +
         fmt("%g", r.d.back() + half) + "]\nplot $r" + std::to_string(k) + " using 1:2:3:4:5 with rgbimage\n";
  }
  nkr::run_gnuplot(s + "unset multiplot\n");
}

// The same ramps, linear, in an EXR: one pixel row per band (6 per material, in catalog order), ΔE00 rows hold
// the value itself in all three channels.
void write_ramps_exr(const std::string& path, const std::vector<Coated>& ms, const std::vector<Ramp>& ramps,
                     const nk::ColorSpace& space, int width) {
  std::vector<float> px;
  std::string rows;
  for (size_t k = 0; k < ms.size(); ++k) {
    for (int b = 0; b < kRampBands; ++b)
      for (const nk::Vec3& v : ramps[k].band[b])
        px.insert(px.end(), {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])});
    rows += (k ? "; " : "") + ms[k].name + " d " + fmt("%g", ms[k].lut->d_min_nm) + "-" +
            fmt("%g", ms[k].lut->d_max_nm) + " nm";
  }
  Imf::Header h = nk::exr_header(width, kRampBands * static_cast<int>(ms.size()), space);
  h.insert("nkc_axes",
           Imf::StringAttribute(
               "column j: film thickness d = d_min + (d_max - d_min) j/(width-1) nm, per material's LUT range; "
               "row 6k+b: material k, band b = 0 LUT bilinear at 0 deg, 1 exact spectral at 0 deg, 2 CIEDE2000 "
               "between them (all channels), 3-5 the same at 60 deg"));
  h.insert("nkc_materials", Imf::StringAttribute(rows));
  nk::write_exr_rgb(path, h, px);
}

const char* kMethods[4] = {"three wavelengths", "Belcour-Barla, 2 orders", "Belcour-Barla, 3 orders", "F82-tint"};
const char* kMethodColour[4] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};

// ΔE00 of each shortcut against the exact integral, per thickness, at one angle; F82-tint only off normal
// incidence (at μ = 1 it is F0, the exact colour, by construction).
struct Curves {
  std::vector<double> d;
  std::vector<double> de[4];
};

Curves shortcut_curves(const Coated& m, const nk::Colorimetry& c, const nk::Mat3& bb, double mu,
                       const FilmReportOptions& o) {
  Curves k;
  const int n = static_cast<int>(std::lround(o.d_max_nm / o.d_step_nm)) + 1;
  for (int j = 0; j < n; ++j) k.d.push_back(std::min(o.d_max_nm, j * o.d_step_nm));
  const int methods = mu == 1 ? 3 : 4;
  for (int i = 0; i < methods; ++i) k.de[i].resize(k.d.size());
  const nk::RgbFilm rgb =
      nk::sample_film(m.spectrum, {nk::kRgbWavelengthsNm[0], nk::kRgbWavelengthsNm[1], nk::kRgbWavelengthsNm[2]});
  nk::parallel_for(k.d.size(), o.threads, [&](size_t j) {
    const double d = k.d[j];
    const nk::Vec3 exact = nk::film_rgb(m.spectrum, c, mu, d);
    const nk::Vec3 v[4] = {nk::three_wavelength_rgb(rgb, mu, d), nk::belcour_barla_rgb(rgb, bb, mu, d, 2),
                           nk::belcour_barla_rgb(rgb, bb, mu, d, 3),
                           methods == 4 ? nk::film_f82_tint(m.spectrum, c, mu, d) : exact};
    for (int i = 0; i < methods; ++i) k.de[i][j] = nk::delta_e_rgb(v[i], exact, c.space);
  });
  return k;
}

void plot_shortcuts(const std::string& png, const std::vector<Coated>& ms,
                    const std::vector<std::array<Curves, 2>>& curves, const std::string& space) {
  std::string s = "set encoding utf8\nset terminal pngcairo noenhanced size 1200," +
                  std::to_string(230 * static_cast<int>(ms.size()) + 40) + " font ',9'\nset output '" + png +
                  "'\nset multiplot layout " + std::to_string(ms.size()) +
                  ",2 title 'RGB shortcuts against the exact spectral integral: CIEDE2000 (linear " + space +
                  ") against film thickness; dashed: ΔE00 = 1'\nset logscale y\nset yrange [0.01:100]\nset format y "
                  "'%g'\nset grid\n"
                  "set xlabel 'film thickness d (nm)' offset 0,0.8\nset ylabel 'ΔE00'\nset key bottom right horizontal "
                  "opaque font ',8'\n";
  for (size_t k = 0; k < ms.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      const Curves& c = curves[k][a];
      std::string data;
      for (size_t j = 0; j < c.d.size(); ++j) {
        data += fmt("%.2f", c.d[j]);
        for (int i = 0; i < 4; ++i) data += " " + fmt("%.5g", c.de[i].empty() ? 0.0 : std::max(c.de[i][j], 1e-3));
        data += "\n";
      }
      const std::string block = "$s" + std::to_string(k) + "_" + std::to_string(a);
      s += block + " << EOD\n" + data + "EOD\nset title '" + ms[k].display + ", θ = " + fmt("%.0f", kAngleDeg[a]) +
           "°'\nset xrange [0:" + fmt("%g", c.d.back()) + "]\nplot ";
      for (int i = 0; i < 4; ++i)
        if (!c.de[i].empty())
          s += (i ? ", " : "") + block + " using 1:" + std::to_string(i + 2) + " with lines lw 1.3 lc rgb '" +
               kMethodColour[i] + "' title '" + kMethods[i] + "'";
      s += ", 1 with lines dt 2 lw 1.5 lc rgb 'black' notitle\n";
    }
  nkr::run_gnuplot(s + "unset multiplot\n");
}

std::string first_exceeds(const nk::CurveSummary& s, double d_max) {
  return s.exceeds ? fmt("%.1f", s.first_exceeds_nm) : "never (≤ " + fmt("%g", d_max) + ")";
}

}  // namespace

int run_film_report(const FilmReportOptions& o) {
  if (!(o.d_step_nm > 0 && o.d_max_nm > 0 && o.d_step_nm <= o.d_max_nm))
    throw std::invalid_argument("film-report: --d-step and --d-max must satisfy 0 < d-step <= d-max (nm), got " +
                                fmt("%g", o.d_step_nm) + " and " + fmt("%g", o.d_max_nm));
  if (o.ramp_width < 2)
    throw std::invalid_argument("film-report: --ramp-width must be at least 2, got " + std::to_string(o.ramp_width));
  const json manifest = nk::read_json_file(o.manifest);
  const nkr::MetalLibrary lib = nkr::load_manifest_metals(o.manifest);
  const nk::Recipe recipe = nk::recipe_from_json(manifest["settings"], o.manifest);
  const auto roots = nk::data_search_path(o.data_dir);
  const nk::Colorimetry c =
      nk::load_colorimetry(recipe.cie_catalog, roots, recipe.grid, recipe.illuminant, nk::color_space(recipe.space));
  if (c.observer.name != recipe.observer)
    throw std::runtime_error(recipe.cie_catalog + ": observer is '" + c.observer.name +
                             "' but the manifest was compiled with '" + recipe.observer + "'");
  const std::vector<Coated> ms = coated_materials(lib, recipe, roots);
  if (ms.empty())
    throw std::runtime_error(o.manifest +
                             ": materials: no coated material (an entry with a \"film\" table) to report on");
  fs::create_directories(o.out);

  std::vector<Ramp> ramps;
  for (const Coated& m : ms) ramps.push_back(thickness_ramp(m, c, o.ramp_width, o.threads));
  plot_ramps(o.out + "/film_ramps.png", ms, ramps, recipe.space);
  write_ramps_exr(o.out + "/film_ramps.exr", ms, ramps, c.space, o.ramp_width);

  const nk::Mat3 bb = nk::bb_xyz_to_rgb(c.space);
  std::vector<std::array<Curves, 2>> curves;
  for (const Coated& m : ms) curves.push_back({shortcut_curves(m, c, bb, 1.0, o), shortcut_curves(m, c, bb, 0.5, o)});
  plot_shortcuts(o.out + "/film_shortcuts.png", ms, curves, recipe.space);

  std::string csv =
      "# CIEDE2000 of each RGB shortcut against the exact spectral integral (linear " + recipe.space + ", " +
      recipe.illuminant +
      ", through CIELAB with the space's white)\n# d_nm: film thickness in nm; angle_deg: angle of incidence; f82_tint "
      "empty at 0 deg "
      "(exact there by "
      "construction)\nmaterial,angle_deg,d_nm,three_wavelengths,belcour_barla_2,belcour_barla_3,f82_tint\n";
  // The long table (every number) and the compact one the README carries: per method "first d > 1 / mean / max".
  std::string md =
      "| material | angle | method | ΔE00 at d = 0 | first d with ΔE00 > 1 (nm) | share of d with ΔE00 > 1 | mean ΔE00 "
      "| max ΔE00 (at d nm) |\n|---|---|---|---|---|---|---|---|\n";
  std::string compact =
      "| coating | θ | three wavelengths | Belcour–Barla, 2 orders | Belcour–Barla, 3 orders | F82-tint "
      "|\n|---|---|---|---|---|---|\n";
  std::printf("%-20s %5s %-24s %7s %14s %6s %8s %16s\n", "material", "angle", "method", "at d=0", "first >1 (nm)", ">1",
              "mean", "max (at d nm)");
  for (size_t k = 0; k < ms.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      const Curves& cv = curves[k][a];
      for (size_t j = 0; j < cv.d.size(); ++j) {
        csv += ms[k].name + "," + fmt("%g", kAngleDeg[a]) + "," + fmt("%g", cv.d[j]);
        for (int i = 0; i < 4; ++i) csv += "," + (cv.de[i].empty() ? std::string() : fmt("%.6g", cv.de[i][j]));
        csv += "\n";
      }
      compact += "| " + ms[k].name + " | " + fmt("%.0f", kAngleDeg[a]) + "° |";
      for (int i = 0; i < 4; ++i) {
        if (cv.de[i].empty()) {
          compact += " (exact: F0) |";
          continue;
        }
        const nk::CurveSummary s = nk::summarise_curve(cv.d, cv.de[i]);
        md += "| " + ms[k].name + " | " + fmt("%.0f", kAngleDeg[a]) + "° | " + kMethods[i] + " | " +
              fmt("%.2f", cv.de[i][0]) + " | " + first_exceeds(s, o.d_max_nm) + " | " +
              fmt("%.0f", 100 * s.fraction_above) + "% | " + fmt("%.2f", s.mean) + " | " + fmt("%.1f", s.max) + " (" +
              fmt("%.0f", s.d_of_max_nm) + ") |\n";
        compact += " " + (s.exceeds ? fmt("%.0f", s.first_exceeds_nm) : std::string("never")) + " / " +
                   fmt("%.2f", s.mean) + " / " + fmt("%.1f", s.max) + " |";
        std::printf("%-20s %4.0f° %-24s %7.2f %14s %5.0f%% %8.2f %8.1f (%5.0f)\n", ms[k].name.c_str(), kAngleDeg[a],
                    kMethods[i], cv.de[i][0], first_exceeds(s, o.d_max_nm).c_str(), 100 * s.fraction_above, s.mean,
                    s.max, s.d_of_max_nm);
      }
      compact += "\n";
    }
  md = "Per coating and angle, each method's ΔE00 against the exact integral over d = 0–" + fmt("%g", o.d_max_nm) +
       " nm every " + fmt("%g", o.d_step_nm) + " nm: first d (nm) with ΔE00 > 1 / mean / max.\n\n" + compact + "\n" +
       md;
  md +=
      "\n| material | LUT range (nm) | LUT size (μ × d) | ramp: worst ΔE00 LUT vs exact (at d, angle) "
      "|\n|---|---|---|---|\n";
  for (size_t k = 0; k < ms.size(); ++k) {
    const Ramp& r = ramps[k];
    md += "| " + ms[k].name + " | " + fmt("%g", ms[k].lut->d_min_nm) + "–" + fmt("%g", ms[k].lut->d_max_nm) + " | " +
          std::to_string(ms[k].lut->mu_count) + " × " + std::to_string(ms[k].lut->d_count) + " | " +
          fmt("%.3f", r.worst) + " (" + fmt("%.1f", r.worst_d) + " nm, " + fmt("%.0f", r.worst_deg) + "°) |\n";
    std::printf("ramp %-20s LUT vs exact over %g-%g nm at 0 and 60 deg: worst dE00 %.3f at d %.1f nm, %.0f deg\n",
                ms[k].name.c_str(), ms[k].lut->d_min_nm, ms[k].lut->d_max_nm, r.worst, r.worst_d, r.worst_deg);
  }
  nk::write_text_atomically(o.out + "/film_shortcuts.csv", csv);
  nk::write_text_atomically(o.out + "/film_report.md", md);
  std::printf(
      "nkc film-report: %zu coated materials -> %s/ (film_ramps.png/.exr, film_shortcuts.png/.csv, film_report.md)\n",
      ms.size(), o.out.c_str());
  return 0;
}
