#include "sampler_comparison.h"

#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "gnuplot.h"
#include "atomic_file.h"
#include "color_space.h"
#include "image_io.h"
#include "progress.h"
#include "sha256.h"

namespace {

// An EXR header that says what the image is: linear RGB in the metals' space (chromaticities), and the render's
// settings, as `nkrender` writes them.
Imf::Header render_header(const nkr::Scene& scene, const nkr::RenderSettings& rs) {
  const nk::ColorSpace cs = nk::color_space(scene.metals.color_space());
  Imf::Header h = nk::exr_header(rs.width, rs.height, cs);
  h.insert("nkrender_color_space", Imf::StringAttribute(cs.name + " (linear)"));
  h.insert("nkrender_spp", Imf::IntAttribute(rs.spp));
  h.insert("nkrender_sampler", Imf::StringAttribute(rs.sampler));
  h.insert("nkrender_capitulum_randomisation",
           Imf::StringAttribute(nkr::capitulum_randomisation_name(rs.sampler_options.capitulum)));
  h.insert("nkrender_integrator", Imf::StringAttribute(rs.integrator.name));
  h.insert("nkrender_seed", Imf::StringAttribute(std::to_string(rs.seed)));
  return h;
}

void write_pair(const std::string& base, const nkr::Image& img, const Imf::Header& h) {
  nk::write_exr_rgb(base + ".exr", h, img.rgb);
  nk::write_png_srgb(base + ".png", img.width, img.height, img.rgb);
}

// The reference is cached under the SHA-256 of everything that shapes it: the scene, the size, the spp and
// seed, the integrator and scattering settings, and every metal's LUT (its dataset's hash and recipe).
nkr::Image reference(const CompareOptions& o, const nkr::Scene& scene) {
  const nkr::RenderSettings defaults;
  std::string key = o.scene_file.empty() ? "default-scene" : nk::sha256_file(o.scene_file);
  key += ":" + std::to_string(o.width) + "x" + std::to_string(o.height) + ":spp " + std::to_string(o.reference_spp) +
         ":seed " + std::to_string(o.seed + 7919) + ":depth " + std::to_string(defaults.integrator.max_depth) + ":rr " +
         std::to_string(defaults.integrator.rr_depth) + ":ms " + nkr::to_string(scene.metals.multiscatter) +
         (scene.metals.spectral ? ":spectral" : ":lut");
  for (const auto& l : scene.metals.luts)
    key += std::string(":") + l.meta.name + " " + l.meta.sha256 + " " + std::to_string(l.meta.size) + " " +
           l.meta.illuminant + " " + l.meta.color_space;
  const std::string path = o.out + "/reference_" + nk::sha256_text(key).substr(0, 16) + ".exr";
  if (std::filesystem::exists(path)) {
    nkr::Image img;
    img.rgb = nk::read_exr_rgb(path, img.width, img.height);
    if (img.width == o.width && img.height == o.height) {
      std::fprintf(stderr, "compare: reference from cache %s\n", path.c_str());
      return img;
    }
  }
  std::fprintf(stderr, "compare: rendering the reference, %d spp (cached afterwards as %s)\n", o.reference_spp,
               path.c_str());
  nkr::RenderSettings rs;
  rs.width = o.width, rs.height = o.height, rs.spp = o.reference_spp, rs.threads = o.threads, rs.seed = o.seed + 7919;
  nkr::RenderStats stats;
  nkr::Progress bar("reference ");
  nkr::Image img = nkr::render(scene, rs, stats, std::ref(bar));
  bar.finish();
  nk::write_exr_rgb(path, render_header(scene, rs), img.rgb);
  return img;
}

}  // namespace

namespace {

// One compared configuration: an integrator and a sampler. Keys are the sampler's name under the path
// tracer ("sobol") and "integrator:sampler" under the others ("bdpt:sobol").
struct Entry {
  std::string key, sampler;
  std::string integrator;
};

std::vector<Entry> entries(const CompareOptions& o) {
  std::vector<Entry> v;
  for (auto m : o.integrators)
    for (const auto& name : nkr::sampler_names()) v.push_back({m == "path" ? name : m + ":" + name, name, m});
  return v;
}

std::string suffix(const std::string& m) { return m == "path" ? "" : "_" + m; }

}  // namespace

int run_compare(const CompareOptions& o, const nkr::Scene& scene) {
  if (o.integrators.empty()) throw std::invalid_argument("compare: no integrator to compare");
  std::filesystem::create_directories(o.out);
  const nkr::Image ref = reference(o, scene);
  const std::vector<Entry> all = entries(o);
  const std::string base = all.front().key;  // random sampling with the first integrator: every ratio's baseline
  nlohmann::json results = nlohmann::json::object();
  std::map<std::string, std::vector<nkr::Image>> grid_images;
  std::map<std::string, std::vector<std::string>> labels;
  std::printf("%-26s %5s %12s %12s %9s %9s %10s\n", "integrator:sampler", "spp", "RMSE", "relMSE", "time s", "CPU s",
              "RMSE/base");
  for (int spp : o.spp) {
    double base_rmse = 0;
    for (const Entry& en : all) {
      nkr::RenderSettings rs;
      rs.width = o.width, rs.height = o.height, rs.spp = spp, rs.threads = o.threads, rs.seed = o.seed,
      rs.sampler = en.sampler;
      rs.sampler_options = o.sampler_options;
      rs.integrator.name = en.integrator;
      nkr::RenderStats stats;
      const nkr::Image img = nkr::render(scene, rs, stats);
      const double e = nkr::rmse(img, ref), rel = nkr::relative_mse(img, ref);
      if (en.key == base) base_rmse = e;
      results[std::to_string(spp)][en.key] = {
          {"integrator", en.integrator},
          {"sampler", en.sampler},
          {"rmse", e},
          {"relmse", rel},
          {"seconds", stats.seconds},
          {"cpu_seconds", stats.cpu_seconds},
          {"paths_per_cpu_second", static_cast<double>(stats.paths) / stats.cpu_seconds},
          {"rmse_ratio_to_random", e / base_rmse}};
      std::printf("%-26s %5d %12.6f %12.6f %9.2f %9.2f %10.3f\n", en.key.c_str(), spp, e, rel, stats.seconds,
                  stats.cpu_seconds, e / base_rmse);
      std::string file = en.sampler + suffix(en.integrator) + "_" + std::to_string(spp) + "spp";
      write_pair(o.out + "/" + file, img, render_header(scene, rs));
      if (spp == o.grid_spp) {
        grid_images[en.integrator].push_back(img);
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s\n%.4f (%.2fx)", en.sampler.c_str(), e,
                      e / base_rmse);  // RMSE, ratio to the baseline
        labels[en.integrator].push_back(buf);
      }
    }
  }
  // The reference has noise of its own, which floors every error. It is independent of the compared
  // renders, so E[(x − ref)²] = MSE(x) + MSE(ref); and random sampling's MSE falls as 1/spp, so the
  // reference's is the baseline's at the lowest spp scaled by spp / reference_spp (exact when the baseline is
  // the reference's own integrator, the path tracer). Subtracting it gives the corrected RMSE, from which the
  // slopes are fitted.
  const int s0 = *std::min_element(o.spp.begin(), o.spp.end());
  const double mse_ref = std::pow(results[std::to_string(s0)][base]["rmse"].get<double>(), 2) * s0 / o.reference_spp;
  nlohmann::json slopes;
  std::vector<double> spps;
  std::map<std::string, std::vector<double>> corrected;
  for (int spp : o.spp) {
    spps.push_back(spp);
    const double base_c =
        std::sqrt(std::max(1e-30, std::pow(results[std::to_string(spp)][base]["rmse"].get<double>(), 2) - mse_ref));
    for (const Entry& en : all) {
      auto& r = results[std::to_string(spp)][en.key];
      const double c = std::sqrt(std::max(1e-30, r["rmse"].get<double>() * r["rmse"].get<double>() - mse_ref));
      r["rmse_corrected"] = c;
      r["rmse_corrected_ratio_to_random"] = c / base_c;
      corrected[en.key].push_back(c);
    }
  }
  if (spps.size() >= 2)
    for (const auto& [name, errors] : corrected) slopes[name] = nkr::loglog_slope(spps, errors);
  // Equal-time efficiency against the baseline at each spp, timed by the render threads' CPU seconds (the
  // wall time on a shared machine measures the other processes too). One table per integrator.
  std::string md =
      "Equal-time efficiency 1 / (MSE × CPU time) relative to " + base + " (MSE corrected for the reference's noise)\n";
  std::printf("equal-time efficiency, 1 / (MSE x CPU time), relative to %s:\n", base.c_str());
  int below_noise = 0;
  for (auto m : o.integrators) {
    md += "\n" + m + ":\n\n| spp |";
    for (const auto& name : nkr::sampler_names()) md += " " + name + " |";
    md += "\n|---|";
    for (size_t k = 0; k < nkr::sampler_names().size(); ++k) md += "---|";
    md += "\n";
    for (int spp : o.spp) {
      auto& at = results[std::to_string(spp)];
      const double b_rmse = at[base]["rmse"].get<double>(), b_cpu = at[base]["cpu_seconds"].get<double>();
      md += "| " + std::to_string(spp) + " |";
      std::printf("  %4d spp:", spp);
      for (const Entry& en : all) {
        if (en.integrator != m) continue;
        auto& r = at[en.key];
        const double eff =
            relative_efficiency(r["rmse"].get<double>(), r["cpu_seconds"].get<double>(), b_rmse, b_cpu, mse_ref);
        r["efficiency_ratio_to_random"] = eff;
        r["cpu_time_ratio_to_random"] = r["cpu_seconds"].get<double>() / b_cpu;
        char figure[32] = "n/a", cell[96];
        if (std::isnan(eff))
          ++below_noise;
        else
          std::snprintf(figure, sizeof figure, "%.2f", eff);
        std::snprintf(cell, sizeof cell, " %s (MSE %.3f, time %.2f) |", figure,
                      std::pow(r["rmse_corrected_ratio_to_random"].get<double>(), 2),
                      r["cpu_time_ratio_to_random"].get<double>());
        md += cell;
        std::printf(" %s %.2f", en.key.c_str(), eff);
      }
      md += "\n";
      std::printf("\n");
    }
  }
  md += "\nEach cell: efficiency (MSE ratio, CPU-time ratio), both relative to " + base + "; " +
        std::to_string(o.width) + " × " + std::to_string(o.height) + ", reference " + std::to_string(o.reference_spp) +
        " spp (path traced); scene: " + (o.scene_file.empty() ? std::string("built-in Cornell box") : o.scene_file) +
        ".\n";
  if (below_noise > 0) {
    md += "n/a: the error is within the reference's own noise; render a longer reference (--reference-spp).\n";
    std::fprintf(stderr,
                 "compare: %d efficiency figure(s) n/a: errors within the reference's noise (raise --reference-spp)\n",
                 below_noise);
  }
  nk::write_text_atomically(o.out + "/efficiency.md", md);
  std::printf("reference noise (estimated RMSE): %.6f; corrected RMSE (RMSE² − reference MSE):\n", std::sqrt(mse_ref));
  for (int spp : o.spp) {
    std::printf("  %4d spp:", spp);
    for (const Entry& en : all)
      std::printf(" %s %.5f (%.3f)", en.key.c_str(),
                  results[std::to_string(spp)][en.key]["rmse_corrected"].get<double>(),
                  results[std::to_string(spp)][en.key]["rmse_corrected_ratio_to_random"].get<double>());
    std::printf("\n");
  }

  for (auto& [m, images] : grid_images) {
    std::vector<const nkr::Image*> row;
    for (const auto& img : images) row.push_back(&img);
    row.push_back(&ref);
    labels[m].push_back("reference\n" + std::to_string(o.reference_spp) + " spp");
    const nkr::Image grid = nkr::crop_grid(row, o.crop, o.zoom, 4);
    const std::string name = o.out + "/grid_" + std::to_string(o.grid_spp) + "spp" + suffix(m);
    const std::string raw = name + "_unlabelled.png";
    nk::write_png_srgb(raw, grid.width, grid.height, grid.rgb);
    try {
      nkr::label_image(raw, name + ".png", grid.width, grid.height, 44, static_cast<int>(row.size()), labels[m]);
      std::filesystem::remove(raw);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "compare: grid left unlabelled (%s): %s\n", raw.c_str(), e.what());
    }
  }
  const nlohmann::json doc = {
      {"scene", o.scene_file.empty() ? "built-in Cornell box" : o.scene_file},
      {"width", o.width},
      {"height", o.height},
      {"reference_spp", o.reference_spp},
      {"seed", o.seed},
      {"integrators",
       [&] {
         std::vector<std::string> v;
         for (auto m : o.integrators) v.push_back(m);
         return v;
       }()},
      {"baseline", base},
      {"reference_integrator", "path"},
      {"crop", {o.crop.x, o.crop.y, o.crop.w, o.crop.h}},
      {"results", results},
      {"reference_rmse_estimate", std::sqrt(mse_ref)},
      {"rmse_slope_vs_spp", slopes},
      {"capitulum_randomisation", nkr::capitulum_randomisation_name(o.sampler_options.capitulum)},
      {"structured_dimensions", {{"2d", o.sampler_options.structured_2d}, {"1d", o.sampler_options.structured_1d}}},
      {"efficiency",
       "efficiency_ratio_to_random = (MSE_baseline × CPU s_baseline) / (MSE × CPU s), MSE corrected for the "
       "reference's noise; the baseline is random sampling with the first integrator"}};
  nk::write_text_atomically(o.out + "/results.json", doc.dump(2) + "\n");
  std::printf("RMSE slope against spp (log-log; -0.5 is plain Monte Carlo):");
  for (const auto& [name, s] : slopes.items()) std::printf(" %s %.3f", name.c_str(), s.get<double>());
  std::printf("\ncompare: wrote %s/results.json, %s/efficiency.md, %s/grid_%dspp.png and the full images\n",
              o.out.c_str(), o.out.c_str(), o.out.c_str(), o.grid_spp);
  return 0;
}
