#include "compensation_report.h"

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "atomic_file.h"
#include "cli_checks.h"
#include "compensation.h"
#include "data_path.h"
#include "json_file.h"
#include "parallel.h"
#include "recipe.h"

namespace nk {

namespace {

Vec3 vec3(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

struct MetalResult {
  std::string name;
  double rgb_error = 0;
  double f_avg_vs_manifest = 0;  // |F_avg recomputed − manifest rough.f_avg|, a check that the rebuild is the compile's
  std::vector<CompensationResult> per_r;
  std::string error;  // non-empty: this metal failed
};

// One metal's comparisons at every r; the F_avg check against the manifest says the rebuilt integral is the compiled
// one.
void compare_metal(const nlohmann::json& j, const Recipe& recipe, const std::vector<std::string>& roots,
                   const ColorSpace& space, const std::vector<double>& r_values, const CompensationOptions& co,
                   MetalResult& res) {
  const CompensationMetal metal = compensation_metal(recipe, j.at("source").get<std::string>(), roots, vec3(j.at("f0")),
                                                     vec3(j.at("models").at("f82_tint").at("a")));
  res.rgb_error = metal.rgb_error;
  if (j.contains("rough") && j["rough"].contains("f_avg")) {
    const Vec3 want = vec3(j["rough"]["f_avg"]), got = f_avg_rgb(metal);
    for (int ch = 0; ch < 3; ++ch)
      res.f_avg_vs_manifest = std::max(res.f_avg_vs_manifest, std::abs(got[ch] - want[ch]));
  }
  for (double r : r_values) {
    std::fprintf(stderr, "nkc compensation: %s r=%g\n", res.name.c_str(), r);
    res.per_r.push_back(compare_compensation(metal, r, space, co));
  }
}

std::string csv(const std::vector<MetalResult>& metals) {
  std::string s =
      "metal,r,alpha,method,normal_r,normal_g,normal_b,hemi_r,hemi_g,hemi_b,de00_normal,de00_hemi,"
      "se_normal_r,se_normal_g,se_normal_b,se_hemi_r,se_hemi_g,se_hemi_b\n";
  for (const auto& m : metals)
    for (const auto& c : m.per_r)
      for (size_t k = 0; k < c.rows.size(); ++k) {
        const CompensationRow& w = c.rows[k];
        const Vec3 zero{0, 0, 0}, &sn = k == 0 ? c.walk_se_normal : zero, &sh = k == 0 ? c.walk_se_hemispherical : zero;
        s += fmt::format(
            "{},{:.9g},{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.3g},{:.3g},{:.3g},{:.3g},{:"
            ".3g},{:.3g}\n",
            m.name, c.r, c.r * c.r, w.method, w.albedo_normal[0], w.albedo_normal[1], w.albedo_normal[2],
            w.albedo_hemispherical[0], w.albedo_hemispherical[1], w.albedo_hemispherical[2], w.de_normal,
            w.de_hemispherical, sn[0], sn[1], sn[2], sh[0], sh[1], sh[2]);
      }
  return s;
}

struct Stats {
  double sum_n = 0, sum_h = 0, worst_n = -1, worst_h = -1;
  std::string where_n, where_h;
  int count = 0;
};

std::vector<Stats> summarise(const std::vector<MetalResult>& metals) {
  std::vector<Stats> st(compensation_methods().size());
  for (const auto& m : metals)
    for (const auto& c : m.per_r)
      for (size_t k = 0; k < c.rows.size(); ++k) {
        Stats& s = st[k];
        const CompensationRow& w = c.rows[k];
        const std::string where = fmt::format("{} r={:g}", m.name, c.r);
        s.sum_n += w.de_normal, s.sum_h += w.de_hemispherical, ++s.count;
        if (w.de_normal > s.worst_n) s.worst_n = w.de_normal, s.where_n = where;
        if (w.de_hemispherical > s.worst_h) s.worst_h = w.de_hemispherical, s.where_h = where;
      }
  return st;
}

// The walk's row of the summary reports its noise floor (ΔE00 of a one-standard-error shift) instead.
Stats walk_noise(const std::vector<MetalResult>& metals) {
  Stats s;
  for (const auto& m : metals)
    for (const auto& c : m.per_r) {
      const std::string where = fmt::format("{} r={:g}", m.name, c.r);
      s.sum_n += c.walk_de_se_normal, s.sum_h += c.walk_de_se_hemispherical, ++s.count;
      if (c.walk_de_se_normal > s.worst_n) s.worst_n = c.walk_de_se_normal, s.where_n = where;
      if (c.walk_de_se_hemispherical > s.worst_h) s.worst_h = c.walk_de_se_hemispherical, s.where_h = where;
    }
  return s;
}

std::string summary_text(const std::vector<MetalResult>& metals) {
  const auto st = summarise(metals);
  const Stats noise = walk_noise(metals);
  std::string s = fmt::format("{:<22} {:>8} {:>8}  {:<18} {:>8} {:>8}  {}\n", "method", "mean", "worst", "(mu = 1, at)",
                              "mean", "worst", "(hemispherical, at)");
  auto line = [&](const std::string& name, const Stats& x) {
    s += fmt::format("{:<22} {:>8.3f} {:>8.3f}  {:<18} {:>8.3f} {:>8.3f}  {}\n", name, x.sum_n / x.count, x.worst_n,
                     x.where_n, x.sum_h / x.count, x.worst_h, x.where_h);
  };
  line("walk: 1 s.e. (noise)", noise);
  for (size_t k = 1; k < st.size(); ++k) line(compensation_methods()[k], st[k]);
  return s;
}

std::string markdown(const std::vector<MetalResult>& metals, const std::vector<std::string>& skipped,
                     const CompensationReportOptions& o, const std::string& space, double rgb_error) {
  const auto& methods = compensation_methods();
  std::string s = "# What each multiple-scattering shortcut costs (CIEDE2000)\n\n";
  s += fmt::format(
      "Rough GGX conductor (height-correlated Smith, alpha = r^2). Albedo at normal incidence (mu = 1) and "
      "hemispherical albedo "
      "2 int A(mu) mu dmu, each method against the spectral random walk of Heitz et al. 2016 ({} walks per estimate, "
      "seed {}; the same "
      "walks for every metal), as CIEDE2000 through CIELAB in linear {} (the LUTs' space). Single scattering E_F sums "
      "the metal's Fresnel at "
      "each quadrature node, from a 4096-entry table of the exact spectral integral (largest deviation {:.1e}); "
      "hemispherical integrals "
      "by Gauss-Legendre, order 64. Manifest: {}. Written by `nkc compensation`; the methods are described in "
      "lib/compensation/compensation.h.\n\n",
      o.walks, CompensationOptions{}.seed, space, rgb_error, std::filesystem::path(o.manifest).filename().string());
  if (!skipped.empty()) {
    s += "Not compared (thin-film materials, whose reflectance depends on the film's thickness):";
    for (const auto& n : skipped) s += " " + n;
    s += ".\n\n";
  }
  s += "## Summary over every metal and r\n\n```\n" + summary_text(metals) + "```\n\n";
  s += "The walk row gives its noise floor: the CIEDE2000 of a one-standard-error shift of its mean.\n\n";
  s += "## Per metal and r: ΔE00 at mu = 1 / hemispherical\n\n| metal | r | walk noise |";
  for (size_t k = 1; k < methods.size(); ++k) s += " " + methods[k] + " |";
  s += "\n|---|---|---|";
  for (size_t k = 1; k < methods.size(); ++k) s += "---|";
  s += "\n";
  for (const auto& m : metals)
    for (const auto& c : m.per_r) {
      s += fmt::format("| {} | {:g} | {:.2f} / {:.2f} |", m.name, c.r, c.walk_de_se_normal, c.walk_de_se_hemispherical);
      for (size_t k = 1; k < c.rows.size(); ++k)
        s += fmt::format(" {:.2f} / {:.2f} |", c.rows[k].de_normal, c.rows[k].de_hemispherical);
      s += "\n";
    }
  s += "\nAlbedo values (RGB) and the walk's standard errors: compensation.csv.\n";
  return s;
}

}  // namespace

int run_compensation(const CompensationReportOptions& o) {
  if (o.walks < 2) throw std::invalid_argument("nkc compensation: --walks must be at least 2");
  if (o.r_values.empty()) throw std::invalid_argument("nkc compensation: --roughness needs at least one value");
  for (double r : o.r_values)
    if (!(r >= 0 && r <= 1))
      throw std::invalid_argument(fmt::format("nkc compensation: roughness r = {} is outside [0, 1]", r));
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json manifest = read_json_file(o.manifest);
  const nlohmann::json& settings = manifest.at("settings");
  const Recipe recipe = recipe_from_json(settings, o.manifest);  // the manifest's own grid, illuminant, space, catalogs
  const ColorSpace space = color_space(recipe.space);
  const auto roots = data_search_path(o.data_dir);
  // Bare metals only: a thin-film material's reflectance depends on its film's thickness, and its manifest
  // entry's F0 and F82 fits are not those of a film-free surface.
  std::vector<const nlohmann::json*> materials;
  std::vector<std::string> skipped;
  for (const auto& j : manifest.at("materials")) {
    const std::string name = j.at("name").get<std::string>();
    if (j.contains("film") && !j["film"].is_null()) {
      skipped.push_back(name);
      std::fprintf(stderr, "nkc compensation: skipping %s (a thin-film material; this comparison is for bare metals)\n",
                   name.c_str());
    } else {
      materials.push_back(&j);
    }
  }

  std::vector<MetalResult> results(materials.size());
  CompensationOptions co;
  co.walks = o.walks;
  parallel_for(materials.size(), o.threads, [&](size_t i) {
    const nlohmann::json& j = *materials[i];
    MetalResult& res = results[i];
    res.name = j.at("name").get<std::string>();
    try {
      compare_metal(j, recipe, roots, space, o.r_values, co, res);
    } catch (const std::exception& e) {  // reported below, with every other metal's
      res.error = e.what();
    }
  });
  int failures = 0;
  for (const auto& m : results)
    if (!m.error.empty())
      std::fprintf(stderr, "nkc compensation: error: %s: %s\n", m.name.c_str(), m.error.c_str()), ++failures;
  if (failures) {
    std::fprintf(stderr, "nkc compensation: %d of %zu metals failed; nothing was written\n", failures, results.size());
    return 1;
  }

  double rgb_error = 0;
  for (const auto& m : results) {
    rgb_error = std::max(rgb_error, m.rgb_error);
    // The manifest stores float32: agreement to ~1e-6 says the rebuilt integral is the compiled one.
    if (m.f_avg_vs_manifest > 1e-4)
      std::fprintf(
          stderr,
          "nkc compensation: warning: %s: F_avg differs from the manifest's by %.2g (a different dataset or recipe?)\n",
          m.name.c_str(), m.f_avg_vs_manifest);
    for (const auto& c : m.per_r)
      if (c.walks_absorbed > 0)
        std::fprintf(stderr, "nkc compensation: note: %s r=%g: %d walks reached the bounce cap\n", m.name.c_str(), c.r,
                     c.walks_absorbed);
  }
  std::filesystem::create_directories(o.out);
  StagedWrites out;
  out.write_text(o.out + "/compensation.csv", csv(results));
  out.write_text(o.out + "/compensation.md", markdown(results, skipped, o, recipe.space, rgb_error));
  out.commit();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "CIEDE2000 against the spectral random walk, %zu metals x %zu roughness values, %d walks per estimate\n%s",
      results.size(), o.r_values.size(), o.walks, summary_text(results).c_str());
  std::printf("nkc compensation: %s/compensation.csv, %s/compensation.md in %.1f s\n", o.out.c_str(), o.out.c_str(), s);
  return 0;
}

CLI::App* add_compensation_command(CLI::App& app, CompensationReportOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("compensation",
                               "CIEDE2000 of each multiple-scattering shortcut against the spectral random walk");
  c->add_option("--manifest", o.manifest, "manifest.json written by nkc compile")->capture_default_str();
  c->add_option("--data-dir", o.data_dir, "root of the datasets");
  c->add_option("--roughness", o.r_values,
                "roughness values r = sqrt(alpha) (the rough tables' axis; GGX alpha = r^2), comma-separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(range(0.0, 1.0));
  c->add_option("--walks", o.walks, "random walks per estimate")->capture_default_str()->check(range(2, 1 << 30));
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_option("--threads", o.threads, "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str()
      ->check(threads());
  return c;
}

}  // namespace nk
