#include "sampler_comparison.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "cli_checks.h"
#include "gnuplot.h"
#include "image_io.h"
#include "progress.h"
#include "render_output.h"
#include "scene_file.h"
#include "sha256.h"

namespace {

using Method = std::string;  // an integrator's registered name
using nlohmann::json;

// The reference is cached under the SHA-256 of everything that shapes it: the scene, the size, the spp and
// seed, the integrator and scattering settings, the Fresnel mode and every metal's LUT (its dataset's hash
// and recipe).
std::string reference_key(const CompareOptions& o, const nkr::Scene& scene) {
  const nkr::RenderSettings defaults;
  std::string key = o.scene_file.empty() ? "default-scene" : nk::sha256_file(o.scene_file);
  key += ":" + std::to_string(o.width) + "x" + std::to_string(o.height) + ":spp " + std::to_string(o.reference_spp) +
         ":seed " + std::to_string(o.seed + 7919) + ":depth " + std::to_string(defaults.integrator.max_depth) + ":rr " +
         std::to_string(defaults.integrator.rr_depth) + ":ms " + nkr::to_string(scene.metals.multiscatter) + ":" +
         nkr::to_string(scene.metals.fresnel_mode);
  for (const auto& l : scene.metals.luts)
    key += std::string(":") + l.meta.name + " " + l.meta.sha256 + " " + std::to_string(l.meta.size) + " " +
           l.meta.illuminant + " " + l.meta.color_space;
  return key;
}

nkr::Image reference(const CompareOptions& o, const nkr::Scene& scene) {
  const std::string path = o.out + "/reference_" + nk::sha256_text(reference_key(o, scene)).substr(0, 16) + ".exr";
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
  nk::write_exr_rgb(path, render_header(rs.width, rs.height, render_record(scene, rs)), img.rgb);
  return img;
}

// One compared configuration: an integrator and a sampler. Keys are the sampler's name under the path
// tracer ("sobol") and "integrator:sampler" under the others ("bdpt:sobol").
struct Entry {
  std::string key, sampler;
  Method integrator;
};

std::vector<Entry> entries(const CompareOptions& o) {
  std::vector<Entry> v;
  auto compared = [&](const std::string& name) {
    return name == "random" || o.samplers.empty() ||
           std::find(o.samplers.begin(), o.samplers.end(), name) != o.samplers.end();
  };
  for (auto m : o.integrators)
    for (const auto& name : nkr::sampler_names())
      if (compared(name)) v.push_back({m == "path" ? name : m + ":" + name, name, m});
  return v;
}

std::string suffix(Method m) { return m == "path" ? "" : "_" + m; }

// What the renders gave: per spp and key, the figures of results.json; the grid's images and labels.
struct Results {
  json by_spp = json::object();
  std::map<Method, std::vector<nkr::Image>> grid_images;
  std::map<Method, std::vector<std::string>> labels;
  double mse_ref = 0;  // the reference's own noise (estimated)
  json slopes;
};

// Renders every entry at every spp, writes each image and fills the raw figures (RMSE, relMSE, timings).
void render_all(const CompareOptions& o, const nkr::Scene& scene, const nkr::Image& ref, const std::vector<Entry>& all,
                Results& res) {
  const std::string& base = all.front().key;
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
      rs.integrator.vcm_radius_pixels = o.vcm_radius_pixels;
      nkr::RenderStats stats;
      const nkr::Image img = nkr::render(scene, rs, stats);
      const double e = nkr::rmse(img, ref), rel = nkr::relative_mse(img, ref);
      if (en.key == base) base_rmse = e;
      res.by_spp[std::to_string(spp)][en.key] = {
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
      write_render(o.out + "/" + en.sampler + suffix(en.integrator) + "_" + std::to_string(spp) + "spp", img,
                   render_record(scene, rs));
      if (spp == o.grid_spp) {
        res.grid_images[en.integrator].push_back(img);
        res.labels[en.integrator].push_back(
            fmt::format("{}\n{:.4f} ({:.2f}x)", en.sampler, e, e / base_rmse));  // RMSE, ratio to the baseline
      }
    }
  }
}

// The reference has noise of its own, which floors every error. It is independent of the compared
// renders, so E[(x − ref)²] = MSE(x) + MSE(ref); and random sampling's MSE falls as 1/spp, so the
// reference's is the baseline's at the lowest spp scaled by spp / reference_spp (exact when the baseline is
// the reference's own integrator, the path tracer). Subtracting it gives the corrected RMSE, from which the
// slopes are fitted.
void correct_for_reference_noise(const CompareOptions& o, const std::vector<Entry>& all, Results& res) {
  const std::string& base = all.front().key;
  json& r_at = res.by_spp;
  const int s0 = *std::min_element(o.spp.begin(), o.spp.end());
  res.mse_ref = std::pow(r_at[std::to_string(s0)][base]["rmse"].get<double>(), 2) * s0 / o.reference_spp;
  std::vector<double> spps;
  std::map<std::string, std::vector<double>> corrected;
  for (int spp : o.spp) {
    spps.push_back(spp);
    const double base_c =
        std::sqrt(std::max(1e-30, std::pow(r_at[std::to_string(spp)][base]["rmse"].get<double>(), 2) - res.mse_ref));
    for (const Entry& en : all) {
      auto& r = r_at[std::to_string(spp)][en.key];
      const double c = std::sqrt(std::max(1e-30, r["rmse"].get<double>() * r["rmse"].get<double>() - res.mse_ref));
      r["rmse_corrected"] = c;
      r["rmse_corrected_ratio_to_random"] = c / base_c;
      corrected[en.key].push_back(c);
    }
  }
  if (spps.size() >= 2)
    for (const auto& [name, errors] : corrected) res.slopes[name] = nkr::loglog_slope(spps, errors);
}

// Equal-time efficiency against the baseline at each spp, timed by the render threads' CPU seconds (the
// wall time on a shared machine measures the other processes too): one table per integrator, printed and
// returned as Markdown. Counts the figures within the reference's noise in `below_noise`.
std::string efficiency_tables(const CompareOptions& o, const std::vector<Entry>& all, Results& res, int& below_noise) {
  const std::string& base = all.front().key;
  std::string md =
      "Equal-time efficiency 1 / (MSE × CPU time) relative to " + base + " (MSE corrected for the reference's noise)\n";
  std::printf("equal-time efficiency, 1 / (MSE x CPU time), relative to %s:\n", base.c_str());
  for (auto m : o.integrators) {
    md += "\n" + m + ":\n\n| spp |";
    int columns = 0;
    for (const Entry& en : all)
      if (en.integrator == m) md += " " + en.sampler + " |", ++columns;  // the samplers compared (--samplers)
    md += "\n|---|";
    for (int k = 0; k < columns; ++k) md += "---|";
    md += "\n";
    for (int spp : o.spp) {
      auto& at = res.by_spp[std::to_string(spp)];
      const double b_rmse = at[base]["rmse"].get<double>(), b_cpu = at[base]["cpu_seconds"].get<double>();
      md += "| " + std::to_string(spp) + " |";
      std::printf("  %4d spp:", spp);
      for (const Entry& en : all) {
        if (en.integrator != m) continue;
        auto& r = at[en.key];
        const double eff =
            relative_efficiency(r["rmse"].get<double>(), r["cpu_seconds"].get<double>(), b_rmse, b_cpu, res.mse_ref);
        r["efficiency_ratio_to_random"] = eff;
        r["cpu_time_ratio_to_random"] = r["cpu_seconds"].get<double>() / b_cpu;
        below_noise += std::isnan(eff);
        md += fmt::format(" {} (MSE {:.3f}, time {:.2f}) |", std::isnan(eff) ? "n/a" : fmt::format("{:.2f}", eff),
                          std::pow(r["rmse_corrected_ratio_to_random"].get<double>(), 2),
                          r["cpu_time_ratio_to_random"].get<double>());
        std::printf(" %s %.2f", en.key.c_str(), eff);
      }
      md += "\n";
      std::printf("\n");
    }
  }
  return md;
}

void write_efficiency(const CompareOptions& o, const std::vector<Entry>& all, Results& res) {
  int below_noise = 0;
  std::string md = efficiency_tables(o, all, res, below_noise);
  md += "\nEach cell: efficiency (MSE ratio, CPU-time ratio), both relative to " + all.front().key + "; " +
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
  std::printf("reference noise (estimated RMSE): %.6f; corrected RMSE (RMSE² − reference MSE):\n",
              std::sqrt(res.mse_ref));
  for (int spp : o.spp) {
    std::printf("  %4d spp:", spp);
    for (const Entry& en : all)
      std::printf(" %s %.5f (%.3f)", en.key.c_str(),
                  res.by_spp[std::to_string(spp)][en.key]["rmse_corrected"].get<double>(),
                  res.by_spp[std::to_string(spp)][en.key]["rmse_corrected_ratio_to_random"].get<double>());
    std::printf("\n");
  }
}

// Per integrator, the crops of the grid spp's renders beside the reference's, labelled by gnuplot if it can.
void write_grids(const CompareOptions& o, const nkr::Scene& scene, const nkr::Image& ref, Results& res) {
  const nk::ColorSpace cs = nk::color_space(scene.metals.color_space());
  for (auto& [m, images] : res.grid_images) {
    std::vector<const nkr::Image*> row;
    for (const auto& img : images) row.push_back(&img);
    row.push_back(&ref);
    res.labels[m].push_back("reference\n" + std::to_string(o.reference_spp) + " spp");
    const nkr::Image grid = nkr::crop_grid(row, o.crop, o.zoom, 4);
    const std::string name = o.out + "/grid_" + std::to_string(o.grid_spp) + "spp" + suffix(m);
    const std::string raw = name + "_unlabelled.png";
    nk::write_png_srgb(raw, grid.width, grid.height, nk::display_rgb(grid.rgb, cs));
    try {
      nkr::label_image(raw, name + ".png", grid.width, grid.height, 44, static_cast<int>(row.size()), res.labels[m]);
      std::filesystem::remove(raw);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "compare: grid left unlabelled (%s): %s\n", raw.c_str(), e.what());
    }
  }
}

json results_doc(const CompareOptions& o, const nkr::Scene& scene, const std::string& base, const Results& res) {
  std::vector<std::string> integrators;
  for (const auto& m : o.integrators) integrators.push_back(m);
  return {{"scene", o.scene_file.empty() ? "built-in Cornell box" : o.scene_file},
          {"width", o.width},
          {"height", o.height},
          {"reference_spp", o.reference_spp},
          {"seed", o.seed},
          {"integrators", integrators},
          {"baseline", base},
          {"reference_integrator", "path"},
          {"fresnel", nkr::to_string(scene.metals.fresnel_mode)},
          {"multiscatter", nkr::to_string(scene.metals.multiscatter)},
          {"crop", {o.crop.x, o.crop.y, o.crop.w, o.crop.h}},
          {"results", res.by_spp},
          {"reference_rmse_estimate", std::sqrt(res.mse_ref)},
          {"rmse_slope_vs_spp", res.slopes},
          {"capitulum_randomisation", nkr::capitulum_randomisation_name(o.sampler_options.capitulum)},
          {"structured_dimensions", {{"2d", o.sampler_options.structured_2d}, {"1d", o.sampler_options.structured_1d}}},
          {"efficiency",
           "efficiency_ratio_to_random = (MSE_baseline × CPU s_baseline) / (MSE × CPU s), MSE corrected for the "
           "reference's noise; the baseline is random sampling with the first integrator"}};
}

}  // namespace

int run_compare(const CompareOptions& o, const nkr::Scene& scene) {
  if (o.integrators.empty()) throw std::invalid_argument("compare: no integrator to compare");
  std::filesystem::create_directories(o.out);
  const nkr::Image ref = reference(o, scene);
  const std::vector<Entry> all = entries(o);
  const std::string base = all.front().key;  // random sampling with the first integrator: every ratio's baseline
  Results res;
  render_all(o, scene, ref, all, res);
  correct_for_reference_noise(o, all, res);
  write_efficiency(o, all, res);
  write_grids(o, scene, ref, res);
  nk::write_text_atomically(o.out + "/results.json", results_doc(o, scene, base, res).dump(2) + "\n");
  std::printf("RMSE slope against spp (log-log; -0.5 is plain Monte Carlo):");
  for (const auto& [name, s] : res.slopes.items()) std::printf(" %s %.3f", name.c_str(), s.get<double>());
  std::printf("\ncompare: wrote %s/results.json, %s/efficiency.md, %s/grid_%dspp.png and the full images\n",
              o.out.c_str(), o.out.c_str(), o.out.c_str(), o.grid_spp);
  return 0;
}

CLI::App* add_compare_command(CLI::App& app, CompareCommand& c) {
  using namespace nk::cli;
  CompareOptions& co = c.options;
  auto* cmd = app.add_subcommand(
      "compare", "render one scene with every sampler at the same spp against a cached reference; writes out/compare/");
  cmd->add_option("scene", co.scene_file, "scene file; omitted: the built-in Cornell box");
  cmd->add_option("--spp", co.spp, "sample counts to compare (the error-versus-spp slope is fitted over them)")
      ->capture_default_str()
      ->delimiter(',')
      ->check(range(1, 1 << 20));
  cmd->add_option("--grid-spp", co.grid_spp, "the spp shown in the grid image")
      ->capture_default_str()
      ->check(range(1, 1 << 20));
  cmd->add_option("--reference-spp", co.reference_spp, "spp of the reference (random sampler, another seed; cached)")
      ->capture_default_str()
      ->check(range(1, 1 << 24));
  cmd->add_option("--width", co.width, "image width")->capture_default_str()->check(range(1, 1 << 14));
  cmd->add_option("--height", co.height, "image height")->capture_default_str()->check(range(1, 1 << 14));
  cmd->add_option("--crop", c.crop, "x,y,w,h of the zoomed crop in the grid (inside the image)")
      ->delimiter(',')
      ->expected(4)
      ->check(range(0, 1 << 14));
  cmd->add_option("--zoom", co.zoom, "magnification of the crop")->capture_default_str()->check(range(1, 64));
  cmd->add_option("--seed", co.seed, "seed of the compared renders")->capture_default_str();
  cmd->add_option("--threads", co.threads, "worker threads (0: all cores)")->capture_default_str()->check(threads());
  cmd->add_option("--integrator", c.integrators,
                  "integrators of the compared renders, comma-separated: path, bdpt, path+light (each with every "
                  "sampler, all relative to random sampling with the first; the reference is path traced)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::integrator_names()));
  cmd->add_option("--samplers", co.samplers,
                  "samplers compared, comma-separated (random, the baseline, always; default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(nkr::sampler_names()));
  cmd->add_option("--vcm-radius-pixels", co.vcm_radius_pixels, "vcm, vm: the merge radius in pixel footprints")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--capitulum-random", c.randomise,
                  "the capitulum's randomisation per pixel (capitulum and capitulum-sobol)")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::capitulum_randomisation_names()));
  cmd->add_option("--fresnel", c.fresnel, "conductor Fresnel of every render and the reference (as nkrender's)")
      ->capture_default_str()
      ->check(one_of(nkr::fresnel_mode_names()));
  cmd->add_option("--multiscatter", c.multiscatter, "rough conductors (as nkrender's)")
      ->capture_default_str()
      ->check(one_of(nkr::multiscatter_names()));
  cmd->add_option("--materials", c.manifest, "metals from an nkc manifest.json instead of the compiled-in LUTs");
  cmd->add_option("--data-dir", c.data_dir, "dataset root for --fresnel spectral");
  cmd->add_option("--out", co.out, "output folder")->capture_default_str();
  cmd->add_option("--structured-2d", co.sampler_options.structured_2d,
                  "2D dimensions drawn from the sampler's sets (pixel, lens, then light and BSDF per bounce); later "
                  "ones are PCG32")
      ->capture_default_str()
      ->check(range(0u, std::numeric_limits<uint32_t>::max()));  // 4294967295: all structured
  cmd->add_option("--structured-1d", co.sampler_options.structured_1d,
                  "1D dimensions drawn from the sampler's sets (light choice, BSDF choice, roulette per bounce)")
      ->capture_default_str()
      ->check(range(0u, std::numeric_limits<uint32_t>::max()));  // 4294967295: all structured
  return cmd;
}

int run_compare_command(CompareCommand c) {
  CompareOptions& co = c.options;
  if (c.crop.size() == 4) {  // the default crop is the default scene's, clamped to a smaller image
    co.crop = {c.crop[0], c.crop[1], c.crop[2], c.crop[3]};
    if (co.crop.w < 1 || co.crop.h < 1 || co.crop.x + co.crop.w > co.width || co.crop.y + co.crop.h > co.height)
      throw std::invalid_argument(
          fmt::format("--crop: expected x,y,w,h with w, h >= 1 inside the {}x{} image, got {},{},{},{}", co.width,
                      co.height, co.crop.x, co.crop.y, co.crop.w, co.crop.h));
  }
  co.sampler_options.capitulum = nkr::parse_capitulum_randomisation(c.randomise);
  co.integrators = c.integrators;
  if (std::find(co.spp.begin(), co.spp.end(), co.grid_spp) == co.spp.end()) co.spp.push_back(co.grid_spp);
  nkr::MetalLibrary metals = nkr::make_metals(c.manifest, nkr::fresnel_mode_names().parse(c.fresnel),
                                              nkr::multiscatter_names().parse(c.multiscatter), c.data_dir);
  const nkr::Scene scene = co.scene_file.empty() ? nkr::default_scene(std::move(metals))
                                                 : nkr::load_scene_file(co.scene_file, std::move(metals));
  return run_compare(co, scene);
}
