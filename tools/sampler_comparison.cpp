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
#include "delta_e_maps.h"
#include "gnuplot.h"
#include "image_io.h"
#include "progress.h"
#include "render_output.h"
#include "scene_file.h"
#include "sha256.h"
#include "spectral.h"

namespace {

using Method = std::string;  // an integrator's registered name, "@" and an env_scene_fraction when several

Method with_fraction(const std::string& integrator, float fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "@%g", fraction);
  return integrator + buf;
}
// The integrator settings a method names (its name, and its fraction, else the options' only one).
nkr::IntegratorSettings integrator_settings(const Method& m, const CompareOptions& o) {
  nkr::IntegratorSettings is;
  const size_t at = m.find('@');
  is.name = m.substr(0, at);
  is.env_scene_fraction = at == std::string::npos ? o.env_scene_fractions.front() : std::stof(m.substr(at + 1));
  is.vcm_radius_pixels = o.vcm_radius_pixels;
  return is;
}
using nlohmann::json;

bool is_spectral(const std::string& transport) {
  return transport == nkr::transport_names().name(nkr::Transport::spectral);
}

// The reference is cached under the SHA-256 of everything that shapes it: the scene, the size, the spp and
// seed, the integrator and scattering settings, the Fresnel mode, every metal's LUT (its dataset's hash
// and recipe) and, for spectral transport only (RGB's keys are unchanged), the transport.
std::string reference_key(const CompareOptions& o, const nkr::Scene& scene, const std::string& transport) {
  const nkr::RenderSettings defaults;
  std::string key = o.scene_file.empty() ? "default-scene" : nk::sha256_file(o.scene_file);
  key += ":" + std::to_string(o.width) + "x" + std::to_string(o.height) + ":spp " + std::to_string(o.reference_spp) +
         ":seed " + std::to_string(o.seed + 7919) + ":depth " + std::to_string(defaults.integrator.max_depth) + ":rr " +
         std::to_string(defaults.integrator.rr_depth) + ":ms " + nkr::to_string(scene.metals.multiscatter) + ":" +
         nkr::to_string(scene.metals.fresnel_mode);
  for (const auto& l : scene.metals.luts)
    key += std::string(":") + l.meta.name + " " + l.meta.sha256 + " " + std::to_string(l.meta.size) + " " +
           l.meta.illuminant + " " + l.meta.color_space;
  if (is_spectral(transport)) key += ":transport " + transport;
  return key;
}

nkr::Image reference(const CompareOptions& o, const nkr::Scene& scene, const std::string& transport) {
  const std::string path =
      o.out + "/reference_" + nk::sha256_text(reference_key(o, scene, transport)).substr(0, 16) + ".exr";
  if (std::filesystem::exists(path)) {
    nkr::Image img;
    img.rgb = nk::read_exr_rgb(path, img.width, img.height);
    if (img.width == o.width && img.height == o.height) {
      std::fprintf(stderr, "compare: %s reference from cache %s\n", transport.c_str(), path.c_str());
      return img;
    }
  }
  std::fprintf(stderr, "compare: rendering the %s-transport reference, %d spp (cached afterwards as %s)\n",
               transport.c_str(), o.reference_spp, path.c_str());
  nkr::RenderSettings rs;
  rs.width = o.width, rs.height = o.height, rs.spp = o.reference_spp, rs.threads = o.threads, rs.seed = o.seed + 7919;
  nkr::RenderStats stats;
  nkr::Progress bar("reference ");
  nkr::Image img = nkr::render(scene, rs, stats, std::ref(bar));
  bar.finish();
  nk::write_exr_rgb(path, render_header(rs.width, rs.height, render_record(scene, rs)), img.rgb);
  return img;
}

// One compared configuration: a transport, an integrator and a sampler. Keys are the sampler's name under the
// path tracer ("sobol") and "integrator:sampler" under the others ("bdpt:sobol"), prefixed "spectral:" in
// spectral transport ("spectral:sobol", "spectral:bdpt:sobol").
struct Entry {
  std::string key, sampler, transport;
  Method integrator;
  std::string without_transport() const { return is_spectral(transport) ? key.substr(transport.size() + 1) : key; }
};

// Random first (the baseline, and the measure of the reference's noise), then the others asked for.
std::vector<std::string> samplers(const CompareOptions& o) {
  std::vector<std::string> v{"random"};
  for (const auto& s : o.samplers)
    if (s != "random") v.push_back(s);
  return v;
}

std::vector<Entry> entries(const CompareOptions& o) {
  std::vector<Entry> v;
  for (const auto& t : o.transports)
    for (const auto& integrator : o.integrators)
      for (float f : o.env_scene_fractions) {
        if (integrator == "path" && f != o.env_scene_fractions.front()) continue;  // the path tracer has none
        const bool one = integrator == "path" || o.env_scene_fractions.size() == 1;
        const Method m = one ? integrator : with_fraction(integrator, f);
        for (const auto& name : samplers(o))
          v.push_back({(is_spectral(t) ? t + ":" : "") + (m == "path" ? name : m + ":" + name), name, t, m});
      }
  return v;
}

// The file-name suffix and the table heading of an integrator in a transport: "" and "path" for RGB path
// tracing, "_bdpt_spectral" and "bdpt (spectral)" for BDPT in spectral transport.
std::string suffix(const Entry& en) {
  return (en.integrator == "path" ? "" : "_" + en.integrator) + (is_spectral(en.transport) ? "_" + en.transport : "");
}
std::string heading(const Entry& en) {
  return en.integrator + (is_spectral(en.transport) ? " (" + en.transport + ")" : "");
}

// Per transport: the scene as that transport renders it, its reference and the reference's noise (its MSE).
struct Transported {
  nkr::Scene scene;
  nkr::Image ref;
  double mse_ref = 0;
};
using Transports = std::map<std::string, Transported>;

// The zoomed crops of one integrator in one transport at the grid spp, and their labels.
struct Grid {
  std::string transport;
  std::vector<nkr::Image> images;
  std::vector<std::string> labels;
};

// What the renders gave: per spp and key, the figures of results.json; the grids' images and labels.
struct Results {
  json by_spp = json::object();
  std::map<std::string, Grid> grids;  // by suffix()
  json slopes, reference_distance = json::object();
};

// Of the squared error against the reference, the fraction orthogonal to the reference pixel's colour (to
// grey where it is black): chroma noise. Isotropic noise gives 2/3; a brightness error alone gives 0.
double off_colour_fraction(const nkr::Image& img, const nkr::Image& ref) {
  double along = 0, total = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    double e[3], r[3], rr = 0, er = 0;
    for (int c = 0; c < 3; ++c) e[c] = img.rgb[i + c] - ref.rgb[i + c], r[c] = ref.rgb[i + c], rr += r[c] * r[c];
    if (!(rr > 1e-12)) r[0] = r[1] = r[2] = 1, rr = 3;
    for (int c = 0; c < 3; ++c) er += e[c] * r[c], total += e[c] * e[c];
    along += er * er / rr;
  }
  return total > 0 ? 1 - along / total : 0;
}

// Renders every entry at every spp, writes each image and fills the raw figures (RMSE, relMSE, timings).
void render_all(const CompareOptions& o, const Transports& tr, const std::vector<Entry>& all, Results& res) {
  const std::string& base = all.front().key;
  std::printf("%-34s %5s %12s %12s %9s %9s %10s\n", "transport:integrator:sampler", "spp", "RMSE", "relMSE", "time s",
              "CPU s", "RMSE/base");
  for (int spp : o.spp) {
    double base_rmse = 0;
    for (const Entry& en : all) {
      const Transported& t = tr.at(en.transport);
      nkr::RenderSettings rs;
      rs.width = o.width, rs.height = o.height, rs.spp = spp, rs.threads = o.threads, rs.seed = o.seed,
      rs.sampler = en.sampler;
      rs.sampler_options = o.sampler_options;
      rs.integrator = integrator_settings(en.integrator, o);
      nkr::RenderStats stats;
      const nkr::Image img = nkr::render(t.scene, rs, stats);
      const double e = nkr::rmse(img, t.ref), rel = nkr::relative_mse(img, t.ref);
      if (en.key == base) base_rmse = e;
      res.by_spp[std::to_string(spp)][en.key] = {
          {"transport", en.transport},
          {"integrator", en.integrator},
          {"sampler", en.sampler},
          {"rmse", e},
          {"relmse", rel},
          {"off_colour_mse_fraction", off_colour_fraction(img, t.ref)},
          {"seconds", stats.seconds},
          {"cpu_seconds", stats.cpu_seconds},
          {"paths", stats.paths},
          {"paths_per_cpu_second", static_cast<double>(stats.paths) / stats.cpu_seconds},
          {"rmse_ratio_to_random", e / base_rmse}};
      std::printf("%-34s %5d %12.6f %12.6f %9.2f %9.2f %10.3f\n", en.key.c_str(), spp, e, rel, stats.seconds,
                  stats.cpu_seconds, e / base_rmse);
      write_render(o.out + "/" + en.sampler + suffix(en) + "_" + std::to_string(spp) + "spp", img,
                   render_record(t.scene, rs));
      if (spp == o.grid_spp) {
        Grid& g = res.grids[suffix(en)];
        g.transport = en.transport;
        g.images.push_back(img);
        g.labels.push_back(fmt::format("{}\n{:.4f} ({:.2f}x)", en.sampler, e, e / base_rmse));  // RMSE, ratio
      }
    }
  }
}

// The reference has noise of its own, which floors every error. It is independent of the compared
// renders, so E[(x − ref)²] = MSE(x) + MSE(ref); and random sampling's MSE falls as 1/spp, so the
// reference's is random sampling's (first integrator, same transport) at the lowest spp scaled by
// spp / reference_spp (exact when that integrator is the reference's own, the path tracer). Subtracting it
// gives the corrected RMSE, from which the slopes are fitted.
void correct_for_reference_noise(const CompareOptions& o, const std::vector<Entry>& all, Transports& tr, Results& res) {
  const std::string& base = all.front().key;
  json& r_at = res.by_spp;
  const std::string s0 = std::to_string(*std::min_element(o.spp.begin(), o.spp.end()));
  for (const Entry& en : all)  // the first entry of each transport is its random sampling, first integrator
    if (en.sampler == "random" && en.integrator == all.front().integrator)
      tr.at(en.transport).mse_ref =
          std::pow(r_at[s0][en.key]["rmse"].get<double>(), 2) * std::stoi(s0) / o.reference_spp;
  auto corrected = [&](const json& r, const std::string& t) {
    return std::sqrt(std::max(1e-30, std::pow(r["rmse"].get<double>(), 2) - tr.at(t).mse_ref));
  };
  std::vector<double> spps;
  std::map<std::string, std::vector<double>> errors;
  for (int spp : o.spp) {
    spps.push_back(spp);
    auto& at = r_at[std::to_string(spp)];
    const double base_c = corrected(at[base], all.front().transport);
    for (const Entry& en : all) {
      auto& r = at[en.key];
      const double c = corrected(r, en.transport);
      r["rmse_corrected"] = c;
      r["rmse_corrected_ratio_to_random"] = c / base_c;
      r["efficiency"] = 1 / (c * c * r["cpu_seconds"].get<double>());  // 1 / (MSE × CPU s), MSE corrected
      errors[en.key].push_back(c);
    }
  }
  if (spps.size() >= 2)
    for (const auto& [name, e] : errors) res.slopes[name] = nkr::loglog_slope(spps, e);
}

// Equal-time efficiency against the baseline at each spp, timed by the render threads' CPU seconds (the
// wall time on a shared machine measures the other processes too): one table per integrator and transport,
// printed and returned as Markdown. Counts the figures within the reference's noise in `below_noise`.
std::string efficiency_tables(const CompareOptions& o, const std::vector<Entry>& all, const Transports& tr,
                              Results& res, int& below_noise) {
  const Entry& base = all.front();
  std::string md = "Equal-time efficiency 1 / (MSE × CPU time) relative to " + base.key +
                   " (MSE corrected for the reference's noise; each transport against its own reference)\n";
  std::printf("equal-time efficiency, 1 / (MSE x CPU time), relative to %s:\n", base.key.c_str());
  std::vector<std::string> groups;  // headings in order
  for (const Entry& en : all)
    if (std::find(groups.begin(), groups.end(), heading(en)) == groups.end()) groups.push_back(heading(en));
  for (const auto& g : groups) {
    md += "\n" + g + ":\n\n| spp |";
    for (const auto& name : samplers(o)) md += " " + name + " |";
    md += "\n|---|";
    for (size_t k = 0; k < samplers(o).size(); ++k) md += "---|";
    md += "\n";
    for (int spp : o.spp) {
      auto& at = res.by_spp[std::to_string(spp)];
      const double b_rmse = at[base.key]["rmse"].get<double>(), b_cpu = at[base.key]["cpu_seconds"].get<double>();
      md += "| " + std::to_string(spp) + " |";
      std::printf("  %-18s %4d spp:", g.c_str(), spp);
      for (const Entry& en : all) {
        if (heading(en) != g) continue;
        auto& r = at[en.key];
        const double eff = relative_efficiency(r["rmse"].get<double>(), r["cpu_seconds"].get<double>(), b_rmse, b_cpu,
                                               tr.at(en.transport).mse_ref, tr.at(base.transport).mse_ref);
        r["efficiency_ratio_to_random"] = eff;
        r["cpu_time_ratio_to_random"] = r["cpu_seconds"].get<double>() / b_cpu;
        below_noise += std::isnan(eff);
        md += fmt::format(" {} (MSE {:.3f}, time {:.2f}) |", std::isnan(eff) ? "n/a" : fmt::format("{:.2f}", eff),
                          std::pow(r["rmse_corrected_ratio_to_random"].get<double>(), 2),
                          r["cpu_time_ratio_to_random"].get<double>());
        std::printf(" %s %.2f", en.sampler.c_str(), eff);
      }
      md += "\n";
      std::printf("\n");
    }
  }
  return md;
}

// Each configuration in every later transport against the same configuration in the first: CPU time per path,
// MSE (each against its own reference, corrected) and efficiency, and how much of each MSE is off-colour.
std::string transport_table(const CompareOptions& o, const std::vector<Entry>& all, Results& res) {
  if (o.transports.size() < 2) return "";
  const std::string& first = o.transports.front();
  std::string md = "\nEach transport against " + first +
                   " transport, same integrator and sampler (ratios: this transport / " + first +
                   "; MSE against each one's own reference):\n\n| configuration | spp | CPU time per path | MSE | "
                   "efficiency | off-colour share of MSE (" +
                   first + ", this) |\n|---|---|---|---|---|---|\n";
  std::printf("against %s transport (time per path, MSE, efficiency ratios; off-colour MSE shares):\n", first.c_str());
  for (int spp : o.spp) {
    auto& at = res.by_spp[std::to_string(spp)];
    for (const Entry& en : all) {
      if (en.transport == first) continue;
      const json& a = at[en.without_transport()];
      json& b = at[en.key];
      auto per_path = [](const json& r) { return r["cpu_seconds"].get<double>() / r["paths"].get<double>(); };
      const double time = per_path(b) / per_path(a),
                   mse = std::pow(b["rmse_corrected"].get<double>() / a["rmse_corrected"].get<double>(), 2),
                   eff = b["efficiency"].get<double>() / a["efficiency"].get<double>();
      b["vs_" + first] = {{"cpu_time_per_path_ratio", time}, {"mse_ratio", mse}, {"efficiency_ratio", eff}};
      md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.2f}, {:.2f} |\n", en.key, spp, time, mse, eff,
                        a["off_colour_mse_fraction"].get<double>(), b["off_colour_mse_fraction"].get<double>());
      std::printf("  %-26s %4d spp: time/path %.3f, MSE %.3f, efficiency %.3f; off-colour %.2f, %.2f\n", en.key.c_str(),
                  spp, time, mse, eff, a["off_colour_mse_fraction"].get<double>(),
                  b["off_colour_mse_fraction"].get<double>());
    }
  }
  return md;
}

// The first transport's reference against each other's: RGB transport's bias where spectral is the truth, as
// transport-maps measures it (ΔE00 relative to the space's white at Y = 1), and as an RMSE beside the
// references' own noise. Writes delta_e_references_<transport>.exr/png.
std::string reference_distance(const CompareOptions& o, const Transports& tr, Results& res) {
  std::string md;
  const std::string& first = o.transports.front();
  const Transported& a = tr.at(first);
  const nk::ColorSpace space = nk::color_space(a.scene.metals.color_space());
  const std::vector<unsigned char> mask = metal_mask(a.scene, o.width, o.height);
  for (const auto& t : o.transports) {
    if (t == first) continue;
    const Transported& b = tr.at(t);
    const std::vector<float> map = delta_e_map(a.ref, b.ref, space, 1);
    const DeltaEStats all = delta_e_stats(map), metal = delta_e_stats(map, mask);
    const std::string name = o.out + "/delta_e_references_" + t;
    write_map_exr(name + ".exr", o.width, o.height, map,
                  "CIEDE2000 colour difference (ΔE00) per pixel of the " + first + "-transport reference against the " +
                      t + "-transport reference, " + std::to_string(o.reference_spp) + " spp each",
                  lab_white(space, 1));
    write_map_png(name + ".png", o.width, o.height, map, 3);
    const double rmse = nkr::rmse(a.ref, b.ref);
    res.reference_distance[t] = {{"from", first},
                                 {"rmse", rmse},
                                 {"references_noise_rmse", std::sqrt(a.mse_ref + b.mse_ref)},
                                 {"all_pixels", to_json(all)},
                                 {"metal_pixels", to_json(metal)}};
    md += fmt::format(
        "\nThe {} reference against the {} one ({}'s bias): ΔE00 mean {:.3f}, > 1 on {}, > 2 on {}, 99th percentile "
        "{:.2f} (metal pixels: mean {:.3f}, > 1 on {}); RMSE {:.5f}, of which the two references' noise is about "
        "{:.5f}.\n",
        first, t, first, all.mean, percent(all.above1), percent(all.above2), all.p99, metal.mean, percent(metal.above1),
        rmse, std::sqrt(a.mse_ref + b.mse_ref));
  }
  std::printf("%s", md.c_str());
  return md;
}

void write_efficiency(const CompareOptions& o, const std::vector<Entry>& all, Transports& tr, Results& res) {
  int below_noise = 0;
  std::string md = efficiency_tables(o, all, tr, res, below_noise);
  md += "\nEach cell: efficiency (MSE ratio, CPU-time ratio), both relative to " + all.front().key + "; " +
        std::to_string(o.width) + " × " + std::to_string(o.height) + ", reference " + std::to_string(o.reference_spp) +
        " spp (path traced, one per transport); scene: " +
        (o.scene_file.empty() ? std::string("built-in Cornell box") : o.scene_file) + ".\n";
  if (below_noise > 0) {
    md += "n/a: the error is within the reference's own noise; render a longer reference (--reference-spp).\n";
    std::fprintf(stderr,
                 "compare: %d efficiency figure(s) n/a: errors within the reference's noise (raise --reference-spp)\n",
                 below_noise);
  }
  md += transport_table(o, all, res) + reference_distance(o, tr, res);
  nk::write_text_atomically(o.out + "/efficiency.md", md);
  for (const auto& t : o.transports)
    std::printf("%s reference noise (estimated RMSE): %.6f\n", t.c_str(), std::sqrt(tr.at(t).mse_ref));
  std::printf("corrected RMSE (RMSE² − reference MSE):\n");
  for (int spp : o.spp) {
    std::printf("  %4d spp:", spp);
    for (const Entry& en : all)
      std::printf(" %s %.5f (%.3f)", en.key.c_str(),
                  res.by_spp[std::to_string(spp)][en.key]["rmse_corrected"].get<double>(),
                  res.by_spp[std::to_string(spp)][en.key]["rmse_corrected_ratio_to_random"].get<double>());
    std::printf("\n");
  }
}

// Per integrator and transport, the crops of the grid spp's renders beside their reference's, labelled by
// gnuplot if it can.
void write_grids(const CompareOptions& o, const Transports& tr, Results& res) {
  for (auto& [sfx, g] : res.grids) {
    const Transported& t = tr.at(g.transport);
    const nk::ColorSpace cs = nk::color_space(t.scene.metals.color_space());
    std::vector<const nkr::Image*> row;
    for (const auto& img : g.images) row.push_back(&img);
    row.push_back(&t.ref);
    g.labels.push_back("reference\n" + std::to_string(o.reference_spp) + " spp");
    const nkr::Image grid = nkr::crop_grid(row, o.crop, o.zoom, 4);
    const std::string name = o.out + "/grid_" + std::to_string(o.grid_spp) + "spp" + sfx;
    const std::string raw = name + "_unlabelled.png";
    nk::write_png_srgb(raw, grid.width, grid.height, nk::display_rgb(grid.rgb, cs));
    try {
      nkr::label_image(raw, name + ".png", grid.width, grid.height, 44, static_cast<int>(row.size()), g.labels);
      std::filesystem::remove(raw);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "compare: grid left unlabelled (%s): %s\n", raw.c_str(), e.what());
    }
  }
}

json results_doc(const CompareOptions& o, const nkr::Scene& scene, const std::string& base, const Transports& tr,
                 const Results& res) {
  json noise = json::object();
  for (const auto& [t, x] : tr) noise[t] = std::sqrt(x.mse_ref);
  return {{"scene", o.scene_file.empty() ? "built-in Cornell box" : o.scene_file},
          {"width", o.width},
          {"height", o.height},
          {"reference_spp", o.reference_spp},
          {"seed", o.seed},
          {"integrators", o.integrators},
          {"env_scene_fractions", o.env_scene_fractions},
          {"samplers", samplers(o)},
          {"transports", o.transports},
          {"baseline", base},
          {"reference_integrator", "path"},
          {"fresnel", nkr::to_string(scene.metals.fresnel_mode)},
          {"multiscatter", nkr::to_string(scene.metals.multiscatter)},
          {"crop", {o.crop.x, o.crop.y, o.crop.w, o.crop.h}},
          {"results", res.by_spp},
          {"reference_rmse_estimate", noise[o.transports.front()]},
          {"reference_rmse_estimates", noise},
          {"reference_distance", res.reference_distance},
          {"rmse_slope_vs_spp", res.slopes},
          {"capitulum_randomisation", nkr::capitulum_randomisation_name(o.sampler_options.capitulum)},
          {"structured_dimensions", {{"2d", o.sampler_options.structured_2d}, {"1d", o.sampler_options.structured_1d}}},
          {"efficiency",
           "efficiency = 1 / (MSE × CPU s), MSE against the reference of the render's own transport, corrected for "
           "that reference's noise; efficiency_ratio_to_random = efficiency / the baseline's (random sampling with "
           "the first integrator in the first transport)"}};
}

// Lists given twice would give two configurations one key.
void check_no_repeats(const std::vector<std::string>& v, const std::string& option) {
  for (size_t i = 0; i < v.size(); ++i)
    if (std::find(v.begin(), v.begin() + i, v[i]) != v.begin() + i)
      throw std::invalid_argument(option + ": '" + v[i] + "' is listed twice");
}

}  // namespace

int run_compare(const CompareOptions& o, const nkr::Scene& scene) {
  if (o.integrators.empty()) throw std::invalid_argument("compare: no integrator to compare");
  if (o.transports.empty()) throw std::invalid_argument("compare: no transport to compare");
  check_no_repeats(o.transports, "--transport");
  check_no_repeats(o.samplers, "--sampler");
  Transports tr;
  for (const auto& t : o.transports) {  // errors (a missing dataset) before any file is written
    tr[t].scene = scene;
    if (is_spectral(t)) nkr::enable_spectral_transport(tr[t].scene, o.data_dir);
  }
  std::filesystem::create_directories(o.out);
  for (auto& [t, x] : tr) x.ref = reference(o, x.scene, t);
  const std::vector<Entry> all = entries(o);
  const std::string base = all.front().key;  // random sampling, first integrator, first transport: the baseline
  Results res;
  render_all(o, tr, all, res);
  correct_for_reference_noise(o, all, tr, res);
  write_efficiency(o, all, tr, res);
  write_grids(o, tr, res);
  nk::write_text_atomically(o.out + "/results.json", results_doc(o, scene, base, tr, res).dump(2) + "\n");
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
  cmd->add_option("--transport", co.transports,
                  "light transports of the compared renders, comma-separated: rgb, spectral (each configuration in "
                  "each, against a reference of its own transport; the distance between the references is RGB's bias)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(one_of(nkr::transport_names()));
  cmd->add_option("--sampler", co.samplers,
                  "samplers of the compared renders, comma-separated (random is always rendered: the baseline)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::sampler_names()));
  cmd->add_option("--vcm-radius-pixels", co.vcm_radius_pixels, "vcm, vm: the merge radius in pixel footprints")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--env-scene-fraction", co.env_scene_fractions,
                  "under an environment map, the fraction of light subpaths started on the whole scene's disk "
                  "(the rest aim at metal and glass), comma-separated: several render each integrator but path "
                  "with each, as bdpt@0.5 ...")
      ->delimiter(',')
      ->capture_default_str()
      ->check(fraction());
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
  cmd->add_option("--data-dir", co.data_dir, "dataset root for --fresnel spectral and --transport spectral");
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
                                              nkr::multiscatter_names().parse(c.multiscatter), co.data_dir);
  const nkr::Scene scene = co.scene_file.empty() ? nkr::default_scene(std::move(metals))
                                                 : nkr::load_scene_file(co.scene_file, std::move(metals));
  return run_compare(co, scene);
}
