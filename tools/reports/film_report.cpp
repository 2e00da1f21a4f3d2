#include "film_report.h"

#include <ImfStringAttribute.h>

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

// ---- nkc film-report ------------------------------------------------------------------------------------
// A subcommand of its own rather than a section of `nkc report`: it needs no swatch renders, and its 1 nm
// thickness sweep over five coatings would slow the report (and its test) for the bare metals.

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A coated material of the manifest: its shipped film table and the exact spectrum it was compiled from.
struct Coated {
  std::string name, display;
  const nklut::FilmLut* lut;
  nk::FilmSpectrum spectrum;
};

std::vector<Coated> coated_materials(const nkr::MetalLibrary& lib, const nk::Recipe& r,
                                     const std::vector<std::string>& roots) {
  auto on_grid = [&](const std::string& d) { return nk::resample_dataset(r, d, roots); };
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
                  space + " shown as sRGB; ΔE00 bands white at " + fmt::format("{:.1f}", kRampDeltaEWhite) +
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
        data += fmt::format("{:.3f}", r.d[j]) + " " + std::to_string(y) + " " + std::to_string(R) + " " +
                std::to_string(G) + " " + std::to_string(B) + "\n";
      }
      data += "\n";
    }
    const double half = 0.5 * (r.d[1] - r.d[0]);
    s += "$r" + std::to_string(k) + " << EOD\n" + data + "EOD\nset title '" + ms[k].display + " (" + ms[k].name +
         "): worst ΔE00 " + fmt::format("{:.3f}", r.worst) + " at d = " + fmt::format("{:.1f}", r.worst_d) + " nm, " +
         fmt::format("{:.0f}", r.worst_deg) + "°'\nset xrange [" + fmt::format("{:g}", r.d.front() - half) + ":" +
         fmt::format("{:g}", r.d.back() + half) + "]\nplot $r" + std::to_string(k) + " using 1:2:3:4:5 with rgbimage\n";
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
    rows += (k ? "; " : "") + ms[k].name + " d " + fmt::format("{:g}", ms[k].lut->d_min_nm) + "-" +
            fmt::format("{:g}", ms[k].lut->d_max_nm) + " nm";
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
        data += fmt::format("{:.2f}", c.d[j]);
        for (int i = 0; i < 4; ++i)
          data += " " + fmt::format("{:.5g}", c.de[i].empty() ? 0.0 : std::max(c.de[i][j], 1e-3));
        data += "\n";
      }
      const std::string block = "$s" + std::to_string(k) + "_" + std::to_string(a);
      s += block + " << EOD\n" + data + "EOD\nset title '" + ms[k].display +
           ", θ = " + fmt::format("{:.0f}", kAngleDeg[a]) + "°'\nset xrange [0:" + fmt::format("{:g}", c.d.back()) +
           "]\nplot ";
      for (int i = 0; i < 4; ++i)
        if (!c.de[i].empty())
          s += (i ? ", " : "") + block + " using 1:" + std::to_string(i + 2) + " with lines lw 1.3 lc rgb '" +
               kMethodColour[i] + "' title '" + kMethods[i] + "'";
      s += ", 1 with lines dt 2 lw 1.5 lc rgb 'black' notitle\n";
    }
  nkr::run_gnuplot(s + "unset multiplot\n");
}

std::string first_exceeds(const nk::CurveSummary& s, double d_max) {
  return s.exceeds ? fmt::format("{:.1f}", s.first_exceeds_nm) : "never (≤ " + fmt::format("{:g}", d_max) + ")";
}

// The shortcuts' numbers as CSV (every thickness) and Markdown (the compact table the README carries, per
// method "first d > 1 / mean / max", the long one and the ramps' worst ΔE00), printed as they are made.
std::pair<std::string, std::string> film_tables(const std::vector<Coated>& ms, const std::vector<Ramp>& ramps,
                                                const std::vector<std::array<Curves, 2>>& curves,
                                                const nk::Recipe& recipe, const FilmReportOptions& o) {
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
        csv += ms[k].name + "," + fmt::format("{:g}", kAngleDeg[a]) + "," + fmt::format("{:g}", cv.d[j]);
        for (int i = 0; i < 4; ++i)
          csv += "," + (cv.de[i].empty() ? std::string() : fmt::format("{:.6g}", cv.de[i][j]));
        csv += "\n";
      }
      compact += "| " + ms[k].name + " | " + fmt::format("{:.0f}", kAngleDeg[a]) + "° |";
      for (int i = 0; i < 4; ++i) {
        if (cv.de[i].empty()) {
          compact += " (exact: F0) |";
          continue;
        }
        const nk::CurveSummary s = nk::summarise_curve(cv.d, cv.de[i]);
        md += "| " + ms[k].name + " | " + fmt::format("{:.0f}", kAngleDeg[a]) + "° | " + kMethods[i] + " | " +
              fmt::format("{:.2f}", cv.de[i][0]) + " | " + first_exceeds(s, o.d_max_nm) + " | " +
              fmt::format("{:.0f}", 100 * s.fraction_above) + "% | " + fmt::format("{:.2f}", s.mean) + " | " +
              fmt::format("{:.1f}", s.max) + " (" + fmt::format("{:.0f}", s.d_of_max_nm) + ") |\n";
        compact += " " + (s.exceeds ? fmt::format("{:.0f}", s.first_exceeds_nm) : std::string("never")) + " / " +
                   fmt::format("{:.2f}", s.mean) + " / " + fmt::format("{:.1f}", s.max) + " |";
        std::printf("%-20s %4.0f° %-24s %7.2f %14s %5.0f%% %8.2f %8.1f (%5.0f)\n", ms[k].name.c_str(), kAngleDeg[a],
                    kMethods[i], cv.de[i][0], first_exceeds(s, o.d_max_nm).c_str(), 100 * s.fraction_above, s.mean,
                    s.max, s.d_of_max_nm);
      }
      compact += "\n";
    }
  md = "Per coating and angle, each method's ΔE00 against the exact integral over d = 0–" +
       fmt::format("{:g}", o.d_max_nm) + " nm every " + fmt::format("{:g}", o.d_step_nm) +
       " nm: first d (nm) with ΔE00 > 1 / mean / max.\n\n" + compact + "\n" + md;
  md +=
      "\n| material | LUT range (nm) | LUT size (μ × d) | ramp: worst ΔE00 LUT vs exact (at d, angle) "
      "|\n|---|---|---|---|\n";
  for (size_t k = 0; k < ms.size(); ++k) {
    const Ramp& r = ramps[k];
    md += "| " + ms[k].name + " | " + fmt::format("{:g}", ms[k].lut->d_min_nm) + "–" +
          fmt::format("{:g}", ms[k].lut->d_max_nm) + " | " + std::to_string(ms[k].lut->mu_count) + " × " +
          std::to_string(ms[k].lut->d_count) + " | " + fmt::format("{:.3f}", r.worst) + " (" +
          fmt::format("{:.1f}", r.worst_d) + " nm, " + fmt::format("{:.0f}", r.worst_deg) + "°) |\n";
    std::printf("ramp %-20s LUT vs exact over %g-%g nm at 0 and 60 deg: worst dE00 %.3f at d %.1f nm, %.0f deg\n",
                ms[k].name.c_str(), ms[k].lut->d_min_nm, ms[k].lut->d_max_nm, r.worst, r.worst_d, r.worst_deg);
  }
  return {csv, md};
}

}  // namespace

int run_film_report(const FilmReportOptions& o) {
  if (!(o.d_step_nm > 0 && o.d_max_nm > 0 && o.d_step_nm <= o.d_max_nm))
    throw std::invalid_argument("film-report: --d-step and --d-max must satisfy 0 < d-step <= d-max (nm), got " +
                                fmt::format("{:g}", o.d_step_nm) + " and " + fmt::format("{:g}", o.d_max_nm));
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

  const auto [csv, md] = film_tables(ms, ramps, curves, recipe, o);
  nk::write_text_atomically(o.out + "/film_shortcuts.csv", csv);
  nk::write_text_atomically(o.out + "/film_report.md", md);
  std::printf(
      "nkc film-report: %zu coated materials -> %s/ (film_ramps.png/.exr, film_shortcuts.png/.csv, film_report.md)\n",
      ms.size(), o.out.c_str());
  return 0;
}

CLI::App* add_film_report_command(CLI::App& app, FilmReportOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("film-report",
                               "coated metals: thickness ramps (LUT vs exact) and the cost of RGB thin-film shortcuts");
  c->add_option("--manifest", o.manifest, "manifest.json written by nkc compile")->capture_default_str();
  c->add_option("--data-dir", o.data_dir, "root of the datasets");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_option("--d-max", o.d_max_nm, "largest film thickness of the shortcut comparison, nm")
      ->capture_default_str()
      ->check(range(1.0, 100000.0));
  c->add_option("--d-step", o.d_step_nm, "thickness step of the shortcut comparison, nm (at most --d-max)")
      ->capture_default_str()
      ->check(range(0.001, 100000.0));
  c->add_option("--ramp-width", o.ramp_width, "samples along each thickness ramp")
      ->capture_default_str()
      ->check(range(2, 1 << 16));
  c->add_option("--threads", o.threads, "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str()
      ->check(threads());
  return c;
}
