#include "transport_maps.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "atomic_file.h"
#include "cli_checks.h"
#include "image_io.h"
#include "scene_file.h"
#include "spectral.h"

namespace fs = std::filesystem;

namespace {

// One render and, for the compared ones, its ΔE00 map against spectral transport at the seed.
struct Rendered {
  Rendered(std::string f, std::string l) : file(std::move(f)), label(std::move(l)) {}
  std::string file, label;
  nkr::Image img;
  double seconds = 0;
  std::vector<float> map;
  DeltaEStats all, metal;
};

// The scene as `nkrender --transport T` renders it: the metals' LUTs as compiled (or --materials), Fresnel lut.
nkr::Scene load_scene(const TransportMapsOptions& o, bool spectral) {
  nkr::MetalLibrary m =
      nkr::make_metals(o.manifest, nkr::FresnelMode::lut, nkr::multiscatter_names().parse(o.multiscatter), o.data_dir);
  nkr::Scene s =
      o.scene_file.empty() ? nkr::default_scene(std::move(m)) : nkr::load_scene_file(o.scene_file, std::move(m), o.data_dir);
  if (spectral) nkr::enable_spectral_transport(s, o.data_dir);
  return s;
}

nkr::RenderSettings settings(const TransportMapsOptions& o, uint64_t seed) {
  nkr::RenderSettings rs;
  rs.width = o.width, rs.height = o.height, rs.spp = o.spp, rs.seed = seed, rs.threads = o.threads,
  rs.sampler = o.sampler;
  rs.integrator.max_depth = o.max_depth;
  return rs;
}

// The map of `r` against `ref`, written as delta_e_<name>.exr/png, and its statistics.
nlohmann::json compare(const TransportMapsOptions& o, const nk::ColorSpace& space,
                       const std::vector<unsigned char>& mask, const std::string& name, Rendered& r,
                       const Rendered& ref) {
  r.map = delta_e_map(r.img, ref.img, space, o.white_y);
  r.all = delta_e_stats(r.map), r.metal = delta_e_stats(r.map, mask);
  const std::string what = "CIEDE2000 colour difference (ΔE00, kL = kC = kH = 1, unitless) per pixel of the " +
                           r.label + " render against the spectral-transport render, seed " + std::to_string(o.seed) +
                           ", " + std::to_string(o.spp) + " spp";
  const std::string white = lab_white(space, o.white_y);
  write_map_exr(o.out + "/delta_e_" + name + ".exr", o.width, o.height, r.map, what, white);
  write_map_png(o.out + "/delta_e_" + name + ".png", o.width, o.height, r.map, o.scale_max);
  return {
      {"label", r.label}, {"seconds", r.seconds}, {"all_pixels", to_json(r.all)}, {"metal_pixels", to_json(r.metal)}};
}

// The grid: the two renders above (spectral, RGB), their maps below (the noise floor under spectral).
void write_grid(const TransportMapsOptions& o, const nk::ColorSpace& space, const Rendered& spectral,
                const Rendered& rgb, const Rendered& noise) {
  const int w = o.width, h = o.height, gap = 4, band = 34;
  Canvas grid(2 * w + gap, 2 * (band + h) + kLegend + 8);
  auto column = [&](const Rendered& top, const Rendered& bottom, int k, const std::string& caption) {
    const int x = k * (w + gap);
    grid.paste(x, band, w, h, nk::display_rgb(top.img.rgb, space));
    grid.texts.push_back({x + w / 2.0, 12, top.file + " transport\n" + fixed(top.seconds, 1) + " s", true});
    grid.paste_map(x, 2 * band + h, w, h, bottom.map, o.scale_max);
    grid.texts.push_back({x + w / 2.0, band + h + 12.0,
                          caption + "\n> 1: " + percent(bottom.all.above1) + ", > 2: " + percent(bottom.all.above2),
                          true});
  };
  column(spectral, noise, 0, "noise floor (seed " + std::to_string(o.noise_seed) + ")");
  column(rgb, rgb, 1, "RGB vs spectral");
  grid.scale_bar(grid.img.width / 4, 3 * grid.img.width / 4, 2 * (band + h) + 8, o.scale_max);
  grid.write(o.out + "/grid.png");
}

std::string results_md(const TransportMapsOptions& o, const std::string& scene, const nk::ColorSpace& space,
                       const std::vector<unsigned char>& mask, const Rendered& spectral,
                       const std::vector<const Rendered*>& rows) {
  std::string md = "| " + scene + ", " + std::to_string(o.width) + "x" + std::to_string(o.height) + ", " +
                   std::to_string(o.spp) +
                   " spp | render | ΔE00 > 1 | > 2 | mean | 99th pct | metal pixels: > 1 | > 2 | mean | 99th pct "
                   "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  md += "| spectral transport (reference) | " + fixed(spectral.seconds, 1) + " s | | | | | | | | |\n";
  for (const Rendered* r : rows)
    md += "| " + r->label + " | " + fixed(r->seconds, 1) + " s | " + percent(r->all.above1) + " | " +
          percent(r->all.above2) + " | " + fixed(r->all.mean, 3) + " | " + fixed(r->all.p99, 2) + " | " +
          percent(r->metal.above1) + " | " + percent(r->metal.above2) + " | " + fixed(r->metal.mean, 3) + " | " +
          fixed(r->metal.p99, 2) + " |\n";
  md += "\nΔE00 per pixel against the spectral-transport render at seed " + std::to_string(o.seed) +
        ", CIELAB relative to the " + lab_white(space, o.white_y) + ". Metal pixels: the " +
        std::to_string(std::count(mask.begin(), mask.end(), 1)) + " pixels whose centre sees a metal directly.\n";
  return md;
}

int run(const TransportMapsOptions& o, const std::atomic<bool>* cancel) {
  if (o.noise_seed == o.seed)
    throw std::invalid_argument("--noise-seed: must differ from --seed (" + std::to_string(o.seed) +
                                ") to measure the noise floor");
  const std::string scene_name = o.scene_file.empty() ? "built-in Cornell box" : o.scene_file;
  const nkr::Scene rgb_scene = load_scene(o, false), spectral_scene = load_scene(o, true);  // errors before any file
  fs::create_directories(o.out);
  const nk::ColorSpace space = nk::color_space(rgb_scene.metals.color_space());
  const std::vector<unsigned char> mask = metal_mask(rgb_scene, o.width, o.height);
  const std::string at_noise = "spectral_seed" + std::to_string(o.noise_seed);
  Rendered spectral{"spectral", "spectral transport"}, rgb{"rgb", "RGB transport (" + space.name + " LUTs)"},
      noise{at_noise, "spectral transport, seed " + std::to_string(o.noise_seed) + " (noise floor)"};
  auto go = [&](const nkr::Scene& s, uint64_t seed, Rendered& r) {
    return render_to_files(s, settings(o, seed), o.out, r.file, o.quiet, cancel, "transport-maps", r.img, r.seconds);
  };
  if (!go(spectral_scene, o.seed, spectral) || !go(rgb_scene, o.seed, rgb) || !go(spectral_scene, o.noise_seed, noise))
    return 130;
  nlohmann::json maps = nlohmann::json::object();
  maps["rgb"] = compare(o, space, mask, "rgb", rgb, spectral);
  maps["noise_floor"] = compare(o, space, mask, "noise_floor", noise, spectral);
  write_grid(o, space, spectral, rgb, noise);
  const std::string md = results_md(o, scene_name, space, mask, spectral, {&noise, &rgb});
  const nlohmann::json doc = {{"scene", scene_name},
                              {"width", o.width},
                              {"height", o.height},
                              {"spp", o.spp},
                              {"seed", o.seed},
                              {"noise_seed", o.noise_seed},
                              {"sampler", o.sampler},
                              {"max_depth", o.max_depth},
                              {"multiscatter", o.multiscatter},
                              {"color_space", space.name},
                              {"lab_white", lab_white(space, o.white_y)},
                              {"white_y", o.white_y},
                              {"spectral_seconds", spectral.seconds},
                              {"percentile", "nearest rank"},
                              {"maps", maps}};
  nk::write_text_atomically(o.out + "/results.json", doc.dump(2) + "\n");
  nk::write_text_atomically(o.out + "/results.md", md);
  std::printf("%s\ntransport-maps: wrote %s/grid.png, results.json, results.md, the renders and the ΔE00 maps\n",
              md.c_str(), o.out.c_str());
  return 0;
}

}  // namespace

int run_transport_maps(const TransportMapsOptions& o, const std::atomic<bool>* cancel) {
  try {
    return run(o, cancel);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkrender transport-maps: error: %s\n", e.what());
    return 1;
  }
}

CLI::App* add_transport_maps_command(CLI::App& app, TransportMapsOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("transport-maps",
                               "render one scene in RGB and in spectral transport and write the per-pixel CIEDE2000 "
                               "map of RGB against spectral; writes out/transport_maps/");
  c->add_option("scene", o.scene_file, "scene file; omitted: the built-in Cornell box");
  c->add_option("--spp", o.spp, "samples per pixel of every render")->capture_default_str()->check(range(1, 1 << 20));
  c->add_option("--width", o.width, "image width")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--height", o.height, "image height")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--seed", o.seed, "seed of the RGB and the first spectral render")->capture_default_str();
  c->add_option("--noise-seed", o.noise_seed, "seed of the second spectral render, the noise floor")
      ->capture_default_str();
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
  c->add_option("--materials", o.manifest,
                "metals from an nkc manifest.json instead of the compiled-in LUTs (their space: e.g. rec2020, "
                "acescg)");
  c->add_option("--data-dir", o.data_dir, "dataset root for spectral transport");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_flag("-q,--quiet", o.quiet, "no progress bars");
  return c;
}
