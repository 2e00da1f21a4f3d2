#include "fresnel_maps.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <fmt/format.h>

#include "image_io.h"
#include "atomic_file.h"
#include "cli_checks.h"
#include "render_output.h"
#include "scene_file.h"
#include "text_format.h"

namespace fs = std::filesystem;

std::vector<std::string> compared_models() {
  std::vector<std::string> v;
  for (const auto& m : nkr::fresnel_mode_names().names())
    if (m != nkr::to_string(nkr::FresnelMode::spectral)) v.push_back(m);
  return v;
}

namespace {

// What the option checks cannot see: the model list and the noise seed (the ranges are checked by CLI11).
void validate(const FresnelMapsOptions& o) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  const std::vector<std::string> known = compared_models();
  const std::string expected =
      nk::join(std::vector<std::string>(known.begin(), known.end() - 1)) + " or " + known.back();
  if (o.models.empty()) fail("--models: expected at least one of " + expected);
  for (size_t i = 0; i < o.models.size(); ++i) {
    const std::string& m = o.models[i];
    if (m == nkr::to_string(nkr::FresnelMode::spectral))
      fail("--models: 'spectral' is the reference every model is compared with; list only " + nk::join(known));
    if (std::find(known.begin(), known.end(), m) == known.end())
      fail("--models: unknown model '" + m + "' (expected " + expected + ")");
    if (std::find(o.models.begin(), o.models.begin() + i, m) != o.models.begin() + i)
      fail("--models: '" + m + "' is listed twice");
  }
  if (o.noise_floor && o.noise_seed == o.seed)
    fail("--noise-seed: must differ from --seed (" + std::to_string(o.seed) + ") to measure the noise floor");
}

struct Compared {
  Compared(std::string n, std::string l) : name(std::move(n)), label(std::move(l)) {}
  std::string name, label;  // label: what the row of the table calls it
  nkr::Image img;
  double seconds = 0;
  std::vector<float> map;  // ΔE00 against the spectral render
  DeltaEStats all, metal;
  // The same comparison at the noise seed (both renders there): how much of the map is noise.
  nkr::Image again;
  DeltaEStats repeat;
  double map_change = 0;  // mean over pixels of |ΔE00 at the seed − ΔE00 at the noise seed|
};

// What every render of a run shares: the options, the metal pixels and the space (from the first scene).
struct Run {
  const FresnelMapsOptions& o;
  const std::atomic<bool>* cancel;
  std::string scene_name;
  nk::ColorSpace space;
  std::vector<unsigned char> mask;
};

// The scene with its metals' Fresnel replaced by `model`, as `nkrender --fresnel <model>` would render it.
nkr::Scene load_scene(const FresnelMapsOptions& o, const std::string& model) {
  nkr::MetalLibrary m = nkr::make_metals(o.manifest, nkr::fresnel_mode_names().parse(model),
                                         nkr::multiscatter_names().parse(o.multiscatter), o.data_dir);
  return o.scene_file.empty() ? nkr::default_scene(std::move(m)) : nkr::load_scene_file(o.scene_file, std::move(m), o.data_dir);
}

// Renders `model` at `seed` into <out>/<file>.exr/png; false if Ctrl-C stopped it (written as .partial).
bool render(Run& run, const std::string& model, uint64_t seed, const std::string& file, Compared& c) {
  const FresnelMapsOptions& o = run.o;
  if (run.cancel && run.cancel->load()) return false;
  const nkr::Scene scene = load_scene(o, model);
  if (run.mask.empty()) {
    if (!has_metal(scene))
      throw std::runtime_error(run.scene_name +
                               ": the scene has no metal (no material {\"metal\": ...}); fresnel-maps compares the "
                               "Fresnel models of metals");
    run.space = nk::color_space(scene.metals.color_space());
    run.mask = metal_mask(scene, o.width, o.height);
  }
  nkr::RenderSettings rs;
  rs.width = o.width, rs.height = o.height, rs.spp = o.spp, rs.seed = seed, rs.threads = o.threads,
  rs.sampler = o.sampler;
  rs.integrator.max_depth = o.max_depth;
  return render_to_files(scene, rs, o.out, file, o.quiet, run.cancel, "fresnel-maps", c.img, c.seconds);
}

// The spectral reference, every model, and (with the noise floor) all of them again at the noise seed; false
// if Ctrl-C stopped it. rows: the noise floor first (if asked), then the models in --models order.
bool render_all(Run& run, Compared& spectral, std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  if (!render(run, "spectral", o.seed, "spectral", spectral)) return false;
  for (const auto& m : o.models) {
    rows.push_back(Compared{m, m});
    if (!render(run, m, o.seed, m, rows.back())) return false;
  }
  if (!o.noise_floor) return true;
  const std::string at_noise = "_seed" + std::to_string(o.noise_seed);
  rows.insert(rows.begin(),
              Compared{"noise_floor", "spectral, seed " + std::to_string(o.noise_seed) + " (noise floor)"});
  if (!render(run, "spectral", o.noise_seed, "spectral" + at_noise, rows.front())) return false;
  for (auto& r : rows) {
    if (r.name == "noise_floor") continue;
    Compared again{r.name, r.label};
    if (!render(run, r.name, o.noise_seed, r.name + at_noise, again)) return false;
    r.again = std::move(again.img);
  }
  return true;
}

// Each row's ΔE00 map against spectral (written as EXR and PNG) and its statistics; returns results.json's
// "models".
nlohmann::json delta_e_maps(const Run& run, const Compared& spectral, std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  const std::string white = lab_white(run.space, run.o.white_y);
  nlohmann::json models = nlohmann::json::object();
  for (auto& r : rows) {
    r.map = delta_e_map(r.img, spectral.img, run.space, o.white_y);
    r.all = delta_e_stats(r.map), r.metal = delta_e_stats(r.map, run.mask);
    const std::string what = "CIEDE2000 colour difference (ΔE00, kL = kC = kH = 1, unitless) per pixel of the " +
                             r.label + " render against the spectral render, seed " + std::to_string(o.seed) + ", " +
                             std::to_string(o.spp) + " spp";
    write_map_exr(o.out + "/delta_e_" + r.name + ".exr", o.width, o.height, r.map, what, white);
    write_map_png(o.out + "/delta_e_" + r.name + ".png", o.width, o.height, r.map, o.scale_max);
    models[r.name] = {
        {"label", r.label}, {"seconds", r.seconds}, {"all_pixels", to_json(r.all)}, {"metal_pixels", to_json(r.metal)}};
    if (!r.again.rgb.empty()) {
      const std::vector<float> again = delta_e_map(r.again, rows.front().img, run.space, o.white_y);
      r.repeat = delta_e_stats(again);
      for (size_t i = 0; i < again.size(); ++i) r.map_change += std::abs(again[i] - r.map[i]) / again.size();
      models[r.name]["at_noise_seed"] = {{"all_pixels", to_json(r.repeat)}, {"mean_abs_map_change", r.map_change}};
    }
  }
  return models;
}

// The grid: renders above (spectral first), their ΔE00 maps below (the noise floor under spectral), one scale bar.
void write_grid(const Run& run, const Compared& spectral, const std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  const int w = o.width, h = o.height, gap = 4, band = 34, n = static_cast<int>(o.models.size()) + 1;
  Canvas grid(n * w + (n - 1) * gap, 2 * (band + h) + kLegend + 8);
  auto column = [&](const Compared& c, int k) {
    const int x = k * (w + gap);
    if (c.name != "noise_floor") {
      grid.paste(x, band, w, h, nk::display_rgb(c.img.rgb, run.space));
      grid.texts.push_back({x + w / 2.0, 12, c.label + "\n" + fixed(c.seconds, 1) + " s", true});
    }
    if (c.name != "spectral") {
      grid.paste_map(x, 2 * band + h, w, h, c.map, o.scale_max);
      grid.texts.push_back({x + w / 2.0, band + h + 12.0,
                            (c.name == "noise_floor" ? "noise floor: spectral, seed " + std::to_string(o.noise_seed)
                                                     : c.name + " vs spectral") +
                                "\n> 1: " + percent(c.all.above1) + ",  > 2: " + percent(c.all.above2) + ",  mean " +
                                fixed(c.all.mean, 2),
                            true});
    }
  };
  column(spectral, 0);
  for (const auto& r : rows)
    column(r, r.name == "noise_floor"
                  ? 0
                  : 1 + static_cast<int>(std::find(o.models.begin(), o.models.end(), r.name) - o.models.begin()));
  grid.scale_bar(grid.img.width / 3, 2 * grid.img.width / 3, 2 * (band + h) + 8, o.scale_max);
  grid.write(o.out + "/grid.png");
}

std::string results_md(const Run& run, const Compared& spectral, const std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  std::string md =
      "| " + run.scene_name + ", " + std::to_string(o.width) + "x" + std::to_string(o.height) + ", " +
      std::to_string(o.spp) +
      " spp | render | ΔE00 > 1 | > 2 | mean | 99th pct | metal pixels: > 1 | > 2 | mean | 99th pct | at seed " +
      std::to_string(o.noise_seed) +
      ": > 1 | > 2 | mean abs change |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  md += "| spectral (reference) | " + fixed(spectral.seconds, 1) + " s | | | | | | | | | | | |\n";
  for (const auto& r : rows)
    md += "| " + r.label + " | " + fixed(r.seconds, 1) + " s | " + percent(r.all.above1) + " | " +
          percent(r.all.above2) + " | " + fixed(r.all.mean, 3) + " | " + fixed(r.all.p99, 2) + " | " +
          percent(r.metal.above1) + " | " + percent(r.metal.above2) + " | " + fixed(r.metal.mean, 3) + " | " +
          fixed(r.metal.p99, 2) + " | " +
          (r.again.rgb.empty()
               ? std::string(" |  |  |")
               : percent(r.repeat.above1) + " | " + percent(r.repeat.above2) + " | " + fixed(r.map_change, 3) + " |") +
          "\n";
  md += "\nΔE00 per pixel against the spectral render, CIELAB relative to the " + lab_white(run.space, run.o.white_y) +
        ". Metal pixels: the " + std::to_string(std::count(run.mask.begin(), run.mask.end(), 1)) +
        " pixels whose centre sees a metal directly. At seed " + std::to_string(o.noise_seed) +
        ": the same comparison with both renders at the noise seed; the mean abs change is the mean over pixels of the "
        "change in ΔE00 between the two maps, the noise in a same-seed comparison.\n";
  return md;
}

int run(const FresnelMapsOptions& o, const std::atomic<bool>* cancel) {
  validate(o);
  fs::create_directories(o.out);
  Run run{o, cancel, o.scene_file.empty() ? "built-in Cornell box" : o.scene_file, {}, {}};
  Compared spectral{"spectral", "spectral (reference)"};
  std::vector<Compared> rows;
  if (!render_all(run, spectral, rows)) return 130;
  const nlohmann::json models = delta_e_maps(run, spectral, rows);
  write_grid(run, spectral, rows);
  const std::string md = results_md(run, spectral, rows);
  const nlohmann::json doc = {{"scene", run.scene_name},
                              {"width", o.width},
                              {"height", o.height},
                              {"spp", o.spp},
                              {"seed", o.seed},
                              {"sampler", o.sampler},
                              {"max_depth", o.max_depth},
                              {"multiscatter", o.multiscatter},
                              {"color_space", run.space.name},
                              {"lab_white", lab_white(run.space, run.o.white_y)},
                              {"white_y", o.white_y},
                              {"spectral_seconds", spectral.seconds},
                              {"noise_seed", o.noise_floor ? nlohmann::json(o.noise_seed) : nlohmann::json(nullptr)},
                              {"percentile", "nearest rank"},
                              {"models", models}};
  nk::write_text_atomically(o.out + "/results.json", doc.dump(2) + "\n");
  nk::write_text_atomically(o.out + "/results.md", md);
  std::printf("%s\nfresnel-maps: wrote %s/grid.png, results.json, results.md, the renders and the ΔE00 maps\n",
              md.c_str(), o.out.c_str());
  return 0;
}

}  // namespace

int run_fresnel_maps(const FresnelMapsOptions& o, const std::atomic<bool>* cancel) {
  try {
    return run(o, cancel);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkrender fresnel-maps: error: %s\n", e.what());
    return 1;
  }
}

CLI::App* add_fresnel_maps_command(CLI::App& app, FresnelMapsOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("fresnel-maps",
                               "render one scene with each Fresnel model and write per-pixel CIEDE2000 maps against "
                               "spectral; writes out/fresnel_maps/");
  c->add_option("scene", o.scene_file, "scene file; omitted: the built-in Cornell box");
  c->add_option("--models", o.models, "models compared with spectral: " + nk::join(compared_models()))
      ->capture_default_str()
      ->delimiter(',');
  c->add_option("--spp", o.spp, "samples per pixel of every render")->capture_default_str()->check(range(1, 1 << 20));
  c->add_option("--width", o.width, "image width")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--height", o.height, "image height")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--seed", o.seed, "seed of every render")->capture_default_str();
  c->add_option("--noise-seed", o.noise_seed, "seed of the second spectral render, the noise floor")
      ->capture_default_str();
  c->add_flag("!--no-noise-floor", o.noise_floor, "skip the second spectral render");
  c->add_option("--white-y", o.white_y,
                "CIELAB reference white: the space's white chromaticity at this Y of the linear render")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--scale-max", o.scale_max, "ΔE00 at the top of the false-colour scale")
      ->capture_default_str()
      ->check(range(0.01, 1000.0));
  c->add_option("--threads", o.threads, "worker threads (0: all cores)")->capture_default_str()->check(threads());
  c->add_option("--max-depth", o.max_depth, "maximum bounces")->capture_default_str()->check(range(0, 1000));
  c->add_option("--sampler", o.sampler, "sampling strategy")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::sampler_names()));
  c->add_option("--multiscatter", o.multiscatter, "rough conductors (as nkrender's)")
      ->capture_default_str()
      ->check(one_of(nkr::multiscatter_names()));
  c->add_option("--materials", o.manifest, "metals from an nkc manifest.json instead of the compiled-in LUTs");
  c->add_option("--data-dir", o.data_dir, "dataset root for the spectral renders");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_flag("-q,--quiet", o.quiet, "no progress bars");
  return c;
}
