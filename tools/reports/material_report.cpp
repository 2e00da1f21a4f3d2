#include "material_report.h"

#include <ImfStringAttribute.h>
#include <openssl/evp.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "catalog.h"
#include "cli_checks.h"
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
#include "spectral_fresnel.h"
#include "renderer.h"
#include "numbers.h"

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

// "r, g, b" of a JSON triple, three decimals.
std::string rgb_text(const json& v) {
  return fmt::format("{:.3f}, {:.3f}, {:.3f}", v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

// R, G, B against θ: the exact LUT (solid), Schlick (dashed) and the F82-tint fit (dotted).
void plot_reflectance(const std::string& png, const nklut::Lut& lut, const json& models) {
  const nk::Vec3 f0{models["schlick"]["f0"][0], models["schlick"]["f0"][1], models["schlick"]["f0"][2]};
  nk::F82Tint f82{f0, {}, {}, {models["f82_tint"]["a"][0], models["f82_tint"]["a"][1], models["f82_tint"]["a"][2]}};
  std::string data[3];  // exact, schlick, f82 as "θ r g b" rows
  for (int i = 0; i <= 360; ++i) {
    const double deg = 0.25 * i, mu = i == 360 ? 0.0 : std::cos(deg * nk::kPi / 180);
    const nklut::Rgb e = nklut::lookup(lut, static_cast<float>(mu));
    const nk::Vec3 s = nk::schlick(f0, mu), t = nk::f82_tint(f82, mu);
    data[0] += fmt::format("{:.2f}", deg) + " " + fmt::format("{:.6f}", e.r) + " " + fmt::format("{:.6f}", e.g) + " " +
               fmt::format("{:.6f}", e.b) + "\n";
    data[1] += fmt::format("{:.2f}", deg) + " " + fmt::format("{:.6f}", s[0]) + " " + fmt::format("{:.6f}", s[1]) +
               " " + fmt::format("{:.6f}", s[2]) + "\n";
    data[2] += fmt::format("{:.2f}", deg) + " " + fmt::format("{:.6f}", t[0]) + " " + fmt::format("{:.6f}", t[1]) +
               " " + fmt::format("{:.6f}", t[2]) + "\n";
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
    rows += fmt::format("{:.1f}", g.at(i)) + " " + fmt::format("{:.6f}", nk.n[i]) + " " +
            fmt::format("{:.6f}", nk.k[i]) + "\n";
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

// The summary table's row of one metal: its F0, F82, the cheap models' errors and its swatch's.
std::string material_row(const nklut::Lut& lut, const json& m, const Swatch& sw) {
  const std::string name = lut.meta.name;
  auto err = [&](const char* model) {
    const json& e = m["models"][model]["error"];
    return fmt::format("{:.2f} at {:.1f}&deg; (mean {:.2f})", e["max_de00"].get<double>(),
                       e["angle_of_max_deg"].get<double>(), e["mean_de00"].get<double>());
  };
  auto patch = [&](const json& v) {
    auto enc = [&](int c) { return static_cast<int>(std::lround(255 * nk::srgb_encode(v[c].get<float>()))); };
    return fmt::format("<span class=patch style='background:rgb({},{},{})'></span>", enc(0), enc(1), enc(2));
  };
  return "<tr><td><a href='#" + name + "'>" + html_escape(lut.meta.display_name) + "</a></td><td>" + patch(m["f0"]) +
         rgb_text(m["f0"]) + "</td><td>" + patch(m["f82"]) + rgb_text(m["f82"]) + "</td><td>" + err("schlick") +
         "</td><td>" + err("f82_tint") + "</td><td>" + err("rgb_projected_ior") + "</td><td>" + err("rgb_sampled_ior") +
         "</td><td>" + fmt::format("{:.1e} / {:.1e}", sw.max_de, sw.p99_de) + "</td><td class=cite>" +
         html_escape(lut.meta.citation) + "</td></tr>\n";
}

// One metal's section: its citation, the models' parameters and its two plots (embedded).
std::string material_section(const nklut::Lut& lut, const json& m, const std::string& out) {
  const std::string name = lut.meta.name;
  const json& models = m["models"];
  return "<h2 id='" + name + "'>" + html_escape(lut.meta.display_name) + "</h2><p class=cite>" +
         html_escape(lut.meta.citation) + " &mdash; " + html_escape(lut.meta.source) +
         "</p><p>F82-tint parameters: F0 = " + rgb_text(models["f82_tint"]["f0"]) +
         ", tint = " + rgb_text(models["f82_tint"]["tint"]) + " (a = " + rgb_text(models["f82_tint"]["a"]) +
         "). RGB-projected n = " + rgb_text(models["rgb_projected_ior"]["n"]) +
         ", k = " + rgb_text(models["rgb_projected_ior"]["k"]) + ".</p><img src='" +
         data_uri(out + "/" + name + "_reflectance.png") + "'><img src='" + data_uri(out + "/" + name + "_nk.png") +
         "'>\n";
}

// The swatch sheet: LUT, spectral and ΔE00 rows, one column per metal, labelled with each metal's ΔE00;
// returns the worst max and p99 over the metals.
std::pair<double, double> write_swatch_sheet(const std::string& sheet_png, const std::vector<Swatch>& swatches,
                                             const nkr::MetalLibrary& lib, int size) {
  std::vector<const nkr::Image*> lut_row, spectral_row, de_row;
  for (const auto& s : swatches)
    lut_row.push_back(&s.lut), spectral_row.push_back(&s.spectral), de_row.push_back(&s.delta_e);
  const nkr::Crop whole{0, 0, size, size};
  const nkr::Image a = nkr::crop_grid(lut_row, whole, 1, 4), b = nkr::crop_grid(spectral_row, whole, 1, 4),
                   c = nkr::crop_grid(de_row, whole, 1, 4);
  nkr::Image sheet{a.width, 3 * a.height + 8,
                   std::vector<float>(static_cast<size_t>(a.width) * (3 * a.height + 8) * 3, 0.0f)};
  for (int k = 0; k < 3; ++k) {
    const nkr::Image& src = k == 0 ? a : k == 1 ? b : c;
    std::copy(src.rgb.begin(), src.rgb.end(), sheet.rgb.begin() + static_cast<long>(k) * (a.height + 4) * a.width * 3);
  }
  const std::string raw = sheet_png.substr(0, sheet_png.size() - 4) + "_unlabelled.png";
  nk::write_png_srgb(raw, sheet.width, sheet.height, sheet.rgb);
  std::vector<std::string> labels;
  double worst_max = 0, worst_p99 = 0;
  for (size_t i = 0; i < swatches.size(); ++i) {
    labels.push_back(fmt::format("{}\nmax {:.0e}\np99 {:.0e}", lib.luts[i].meta.display_name, swatches[i].max_de,
                                 swatches[i].p99_de));
    worst_max = std::max(worst_max, swatches[i].max_de), worst_p99 = std::max(worst_p99, swatches[i].p99_de);
  }
  nkr::label_image(raw, sheet_png, sheet.width, sheet.height, 64, static_cast<int>(swatches.size()), labels);
  fs::remove(raw);
  return {worst_max, worst_p99};
}

constexpr const char* kReportStyle =
    "body{font-family:sans-serif;margin:2em;max-width:1500px}table{border-collapse:collapse;font-size:13px}"
    "td,th{border:1px solid #ccc;padding:4px "
    "6px;vertical-align:top}th{background:#eee}.cite{color:#555;font-size:12px}"
    ".patch{display:inline-block;width:14px;height:14px;margin-right:4px;vertical-align:middle;border:1px solid "
    "#888}img{max-width:100%}";

// The page around the rows and sections (a text template).
std::string report_html(const ReportOptions& o, const json& settings, int count, const std::string& rows,
                        const std::string& sections, std::pair<double, double> worst, const std::string& sheet_png) {
  return std::string("<!doctype html><html><head><meta charset='utf-8'><title>nkc material report</title><style>") +
         kReportStyle + "</style></head><body><h1>nkc material report</h1><p>Manifest " + html_escape(o.manifest) +
         ": " + std::to_string(count) + " materials, " + std::to_string(settings["angles"].get<int>()) + " angles (" +
         settings["parametrisation"].get<std::string>() + "), illuminant " +
         settings["illuminant"]["name"].get<std::string>() + ", linear " +
         settings["color_space"]["name"].get<std::string>() + ", ambient index " +
         fmt::format("{:g}", settings["ambient_ior"].get<double>()) +
         ".</p>"
         "<p>Colour errors are CIEDE2000 against the exact spectral integral over &theta; = 0&ndash;90&deg;, through "
         "CIELAB with the space's white; "
         "&Delta;E<sub>00</sub> &lt; 1 is below what an observer notices side by side. Cheap models: Schlick with F0 "
         "from the LUT; the F82-tint model "
         "(Schlick minus a&middot;&mu;(1&minus;&mu;)<sup>6</sup>, a fitted at &mu; = 1/7); n and k reduced to RGB by "
         "projection of each spectrum, or "
         "sampled at 630, 532 and 465 nm, then Fresnel per channel.</p>"
         "<table><tr><th>metal</th><th>F0</th><th>F82</th><th>Schlick max "
         "&Delta;E<sub>00</sub></th><th>F82-tint</th><th>RGB-projected n, k</th>"
         "<th>3-wavelength n, k</th><th>swatch LUT vs spectral: max / p99 "
         "&Delta;E<sub>00</sub></th><th>citation</th></tr>\n" +
         rows + "</table><h2>Swatches</h2><p>Each metal (GGX &alpha; = 0.08) under the same light, " +
         std::to_string(o.swatch_spp) +
         " spp, same seed: top row with the LUT, middle with the full spectral Fresnel integral at every hit, bottom "
         "the per-pixel "
         "&Delta;E<sub>00</sub> between them (white = 1e-4, black = 0; a visible difference is 1). Largest difference "
         "over all swatches: max " +
         fmt::format("{:.1e}", worst.first) + ", 99th percentile " + fmt::format("{:.1e}", worst.second) +
         ".</p><img src='" + data_uri(sheet_png) + "'>\n" + sections + "</body></html>\n";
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
    plot_nk(o.out + "/" + name + "_nk.png", lut.meta.display_name, nk::resample_dataset(recipe, lut.meta.source, roots),
            recipe.grid);
    swatches.push_back(render_swatch(lut_lib, spectral_lib, i, o, space));
    rows += material_row(lut, m, swatches.back());
    sections += material_section(lut, m, o.out);
    progress(i + 1, count);
  }
  progress.finish();
  const std::string sheet_png = o.out + "/swatches.png";
  const auto worst = write_swatch_sheet(sheet_png, swatches, lut_lib, o.swatch_size);
  nk::write_text_atomically(o.out + "/index.html", report_html(o, settings, count, rows, sections, worst, sheet_png));
  std::printf(
      "nkc report: %d materials -> %s/index.html (plots, swatches.png); LUT vs spectral swatches: max dE00 %.2e, p99 "
      "%.2e\n",
      count, o.out.c_str(), worst.first, worst.second);
  return 0;
}

CLI::App* add_report_command(CLI::App& app, ReportOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("report",
                               "plots, swatches and model errors of every compiled material -> out/report/index.html");
  c->add_option("--manifest", o.manifest, "manifest.json written by nkc compile")->capture_default_str();
  c->add_option("--data-dir", o.data_dir, "root of the datasets (for n, k and the spectral swatches)");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_option("--swatch-size", o.swatch_size, "swatch size in pixels")->capture_default_str()->check(range(16, 2048));
  c->add_option("--swatch-spp", o.swatch_spp, "samples per pixel of the swatches")
      ->capture_default_str()
      ->check(range(1, 1 << 16));
  c->add_option("--threads", o.threads, "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str()
      ->check(threads());
  return c;
}
