#include "rgb_cost_report.h"

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "atomic_file.h"
#include "catalog.h"
#include "cli_checks.h"
#include "data_path.h"
#include "gnuplot.h"
#include "json_file.h"
#include "lut.h"
#include "numbers.h"
#include "recipe.h"
#include "rgb_cost.h"
#include "spectral_fresnel.h"

namespace nk {

namespace {

struct Study {
  std::vector<BounceCase> cases;
  std::vector<std::string> skipped;  // coated materials
  std::vector<Colorimetry> spaces;   // lib/color's, then the optimised one
  std::vector<CostSummary> summaries;
  std::vector<PrimaryFit> fits;  // minimising the mean, then the maximum
};

// 0 to 85° by `step`, and 45° (the figures) whatever the step.
std::vector<double> angle_grid(double step) {
  std::vector<double> a;
  for (int i = 0; i * step <= 85 + 1e-9; ++i) a.push_back(i * step);
  if (std::none_of(a.begin(), a.end(), [](double x) { return std::abs(x - 45) < 1e-9; }))
    a.insert(std::upper_bound(a.begin(), a.end(), 45.0), 45.0);
  return a;
}

// Every bare metal's R(λ, θ) on the recipe's grid, the media exactly as the LUT compile builds them.
void load_cases(const RgbCostOptions& o, const Recipe& recipe, const std::vector<std::string>& roots,
                const TristimulusWeights& w, Study& st) {
  const std::vector<double> angles = angle_grid(o.angle_step);
  for (const CatalogEntry& e : load_catalog(recipe.catalog).materials) {
    if (e.film) {  // a coated metal's colour depends on its film's thickness: not one spectrum per angle
      st.skipped.push_back(e.name);
      continue;
    }
    const std::vector<FresnelMedium> media =
        media_on_grid(resample_dataset(recipe, e.dataset, roots), recipe.ambient_ior);
    std::vector<std::vector<double>> spectra;
    for (double a : angles) {
      std::vector<double> r;
      for (const FresnelMedium& m : media) r.push_back(m.reflectance(std::cos(a * kPi / 180)));
      spectra.push_back(std::move(r));
    }
    for (auto& c : bounce_cases(e.name, angles, spectra, w, o.max_bounces)) st.cases.push_back(std::move(c));
  }
}

std::string csv(const Study& st) {
  std::string s = "space,metal,angle_deg,bounces,exact_r,exact_g,exact_b,product_r,product_g,product_b,de00\n";
  for (const Colorimetry& c : st.spaces)
    for (const BounceCase& b : st.cases)
      for (int n = 1; n <= static_cast<int>(b.xyz.size()); ++n) {
        const ProductCost p = product_cost(b, n, c);
        s += fmt::format("{},{},{:g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g}\n", c.space.name, b.metal,
                         b.angle_deg, n, p.exact[0], p.exact[1], p.exact[2], p.product[0], p.product[1], p.product[2],
                         p.de00);
      }
  return s;
}

std::string space_line(const ColorSpace& cs) {
  return fmt::format("{}: red ({:.4f}, {:.4f}), green ({:.4f}, {:.4f}), blue ({:.4f}, {:.4f}), white ({:.4f}, {:.4f})",
                     cs.name, cs.red.x, cs.red.y, cs.green.x, cs.green.y, cs.blue.x, cs.blue.y, cs.white.x, cs.white.y);
}

// Mean and worst ΔE00 over every metal and angle, per space and bounce count.
std::string summary_table(const Study& st) {
  const int bounces = static_cast<int>(st.summaries[0].mean.size());
  std::string s = "| space |";
  for (int n = 1; n <= bounces; ++n) s += fmt::format(" n = {} mean / max |", n);
  s += " n = 2..4 mean / max | worst case at n = 4 |\n|---|";
  for (int n = 0; n <= bounces; ++n) s += "---|";
  s += "---|\n";
  for (const CostSummary& c : st.summaries) {
    s += "| " + c.space + " |";
    for (int n = 0; n < bounces; ++n) s += fmt::format(" {:.2f} / {:.2f} |", c.mean[n], c.max[n]);
    s += fmt::format(" {:.2f} / {:.2f} | {} |\n", c.mean_2_to_4, c.max_2_to_4, c.worst[std::min(bounces, 4) - 1]);
  }
  return s;
}

// Per metal at one angle: ΔE00 at n = 2..N in each space.
std::string angle_table(const Study& st, double angle) {
  std::string s = "| metal |";
  for (const Colorimetry& c : st.spaces) s += " " + c.space.name + " |";
  s += "\n|---|";
  for (size_t k = 0; k < st.spaces.size(); ++k) s += "---|";
  s += "\n";
  for (const BounceCase& b : st.cases) {
    if (std::abs(b.angle_deg - angle) > 1e-9) continue;
    s += "| " + b.metal + " |";
    for (const Colorimetry& c : st.spaces) {
      std::string cell;
      for (int n = 2; n <= static_cast<int>(b.xyz.size()); ++n)
        cell += fmt::format("{}{:.1f}", n > 2 ? " / " : "", product_cost(b, n, c).de00);
      s += " " + cell + " |";
    }
    s += "\n";
  }
  return s;
}

// The most negative component of `from`'s pure red, green and blue expressed in `to`.
double lowest_primary(const std::string& from, const ColorSpace& to) {
  const Mat3 m = mul(inverse(display_matrix(to)), display_matrix(color_space(from)));
  double lowest = 0;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (m[i][j] < -1e-9) lowest = std::min(lowest, m[i][j]);  // not the rounding of a space into itself
  return lowest;
}

// Diffuse albedos of the shipped scenes (linear sRGB, as they are written) in each space: how many leave [0, 1].
std::string scene_gamut(const std::string& dir, const Study& st) {
  std::vector<Vec3> albedos;
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::directory_iterator(dir))
    if (f.path().extension() == ".json") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const nlohmann::json j = read_json_file(f.string());
    const nlohmann::json materials = j.value("materials", nlohmann::json::object());
    for (const auto& m : materials)
      if (m.contains("albedo"))
        albedos.push_back(
            {m["albedo"].at(0).get<double>(), m["albedo"].at(1).get<double>(), m["albedo"].at(2).get<double>()});
  }
  std::string s = fmt::format(
      "{} diffuse albedos in the {} scenes of {}/, written as linear sRGB, converted to each space (Bradford between "
      "the whites), and the most negative component of a saturated input, the pure primaries of sRGB and of "
      "Rec.2020:\n\n| space | albedos outside [0, 1] | their most negative component | sRGB primaries | Rec.2020 "
      "primaries |\n|---|---|---|---|---|\n",
      albedos.size(), files.size(), std::filesystem::path(dir).filename().string());
  for (const Colorimetry& c : st.spaces) {
    const Mat3 from_srgb = inverse(display_matrix(c.space));
    int outside = 0;
    double lowest = 0;
    for (const Vec3& a : albedos) {
      const Vec3 v = mul(from_srgb, a);
      bool out = false;
      for (double x : v) out |= x < -1e-6 || x > 1 + 1e-6, lowest = std::min(lowest, x);
      outside += out;
    }
    s += fmt::format("| {} | {} of {} | {:.3f} | {:.3f} | {:.3f} |\n", c.space.name, outside, albedos.size(), lowest,
                     lowest_primary("srgb", c.space), lowest_primary("rec2020", c.space));
  }
  return s;
}

std::string markdown(const Study& st, const RgbCostOptions& o, const Recipe& r) {
  std::string s = "# What an RGB renderer pays even with exact LUTs (CIEDE2000)\n\n";
  s += fmt::format(
      "n bounces off the same metal at the same angle: the exact colour (the {}-weighted CIE integral of R(lambda, "
      "theta)^n, {} to {} nm by {} nm, through each space's own XYZ -> RGB) against the RGB product (the exact "
      "one-bounce RGB)^n. {} metals x {} angles (0 to 85 deg by {} deg, and 45); coated materials skipped:",
      r.illuminant, r.grid.start_nm, r.grid.end_nm, r.grid.step_nm, st.cases.size() / angle_grid(o.angle_step).size(),
      angle_grid(o.angle_step).size(), o.angle_step);
  for (const auto& n : st.skipped) s += " " + n;
  s += ". Written by `nkc rgb-cost`.\n\n";
  s += "## Every metal and angle\n\n" + summary_table(st) + "\n";
  s += "## Per metal at 45 deg: n = 2 / 3 / 4\n\n" + angle_table(st, 45) + "\n";
  s += "## The spaces\n\n";
  for (const Colorimetry& c : st.spaces) s += "- " + space_line(c.space) + "\n";
  for (const PrimaryFit& f : st.fits)
    s += fmt::format(
        "\n{}: the primaries that minimise the {} ΔE00 over n = 2..4, every metal and angle (Nelder-Mead from "
        "sRGB's, Rec.2020's and ACEScg's primaries, the white fixed; {} evaluations; the three starts reached "
        "{:.4f}, {:.4f} and {:.4f}).\n",
        f.space.name, f.space.name == "opt-mean" ? "mean" : "largest", f.evaluations, f.from_start.at(0),
        f.from_start.at(1), f.from_start.at(2));
  s += "\n## Renderer inputs in each space\n\n" + scene_gamut(o.scenes, st);
  return s;
}

void plot(const Study& st, const std::string& png, const std::string& dat) {
  std::string d;
  const int bounces = static_cast<int>(st.summaries[0].mean.size());
  for (const CostSummary& c : st.summaries) {
    d += "# " + c.space + "\n";
    for (int n = 2; n <= bounces; ++n) d += fmt::format("{} {:.6g} {:.6g}\n", n, c.mean[n - 1], c.max[n - 1]);
    d += "\n\n";
  }
  write_text_atomically(dat, d);
  std::string s = "set terminal pngcairo size 900,560 font ',11'\nset output '" + png +
                  "'\nset xlabel 'bounces n (n = 1 is exact)'\nset ylabel 'CIEDE2000, (exact 1-bounce RGB)^n against "
                  "the exact n-bounce colour'\nset key top left\nset grid\nset logscale y\nset xtics 1\n"
                  "set yrange [0.05:*]\n" +
                  fmt::format("set xrange [1.9:{}.1]\n", bounces) +
                  "set title 'RGB transport cost, every bare metal of the catalog, 0-85 deg: mean (solid), max "
                  "(dashed)'\nplot ";
  for (size_t k = 0; k < st.summaries.size(); ++k) {
    const std::string name = st.summaries[k].space;
    s += fmt::format(
        "{}'{}' index {} using 1:2 with linespoints lw 2 lc {} title '{} mean', '{}' index {} using 1:3 "
        "with linespoints dt 2 lc {} title '{} max'",
        k ? ", " : "", dat, k, k + 1, name, dat, k, k + 1, name);
  }
  nkr::run_gnuplot(s + "\n");
}

}  // namespace

int run_rgb_cost(const RgbCostOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (!std::filesystem::is_directory(o.scenes))
    throw std::invalid_argument("nkc rgb-cost: --scenes " + o.scenes + ": not a folder");
  const Recipe recipe = recipe_from_json(read_json_file(o.manifest).at("settings"), o.manifest);
  const auto roots = data_search_path(o.data_dir);
  const Colorimetry base =
      load_colorimetry(recipe.cie_catalog, roots, recipe.grid, recipe.illuminant, color_space(recipe.space));
  Study st;
  load_cases(o, recipe, roots, base.weights, st);
  if (st.cases.empty()) throw std::runtime_error(recipe.catalog + ": no bare metals to compare");
  for (const std::string& name : color_space_names())
    st.spaces.push_back(make_colorimetry(base.observer, base.illuminant, color_space(name)));
  if (o.evaluations > 0 && o.max_bounces >= 2)
    for (const PrimaryNorm norm : {PrimaryNorm::mean, PrimaryNorm::max}) {
      // White: the illuminant's own space white (D65 for the shipped recipe), as sRGB's and Rec.2020's.
      PrimaryFit f =
          optimise_primaries(st.cases, base.observer, base.illuminant, base.space.white, norm, o.evaluations);
      f.space.name = norm == PrimaryNorm::mean ? "opt-mean" : "opt-max";
      st.spaces.push_back(make_colorimetry(base.observer, base.illuminant, f.space));
      st.fits.push_back(f);
    }
  for (const Colorimetry& c : st.spaces) st.summaries.push_back(summarise_cost(st.cases, c));
  std::filesystem::create_directories(o.out);
  const std::string md = markdown(st, o, recipe);
  StagedWrites out;
  out.write_text(o.out + "/rgb_cost.csv", csv(st));
  out.write_text(o.out + "/rgb_cost.md", md);
  out.commit();
  if (o.max_bounces >= 2) plot(st, o.out + "/rgb_cost.png", o.out + "/rgb_cost_plot.dat");
  std::printf("%s", md.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nnkc rgb-cost: %s/rgb_cost.csv, .md, .png in %.1f s\n", o.out.c_str(), s);
  return 0;
}

CLI::App* add_rgb_cost_command(CLI::App& app, RgbCostOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("rgb-cost",
                               "CIEDE2000 of the RGB product of exact one-bounce colours against the exact n-bounce "
                               "colour, per metal, angle and space");
  c->add_option("--manifest", o.manifest, "manifest.json written by nkc compile (its recipe and catalogs)")
      ->capture_default_str();
  c->add_option("--data-dir", o.data_dir, "root of the datasets");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_option("--angle-step", o.angle_step, "angle step in degrees, from 0 to 85")
      ->capture_default_str()
      ->check(range(0.1, 85.0));
  c->add_option("--max-bounces", o.max_bounces, "largest bounce count")->capture_default_str()->check(range(1, 16));
  c->add_option("--evaluations", o.evaluations, "the primaries search's budget of evaluations (0: no search)")
      ->capture_default_str()
      ->check(range(0, 1000000));
  c->add_option("--scenes", o.scenes, "folder of scenes whose diffuse albedos are measured in each space")
      ->capture_default_str();
  return c;
}

}  // namespace nk
