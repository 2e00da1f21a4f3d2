// nkrender: a small path tracer that renders measured metals through nkc's LUTs. See docs/nkrender.md.
// The main command renders one scene; `compare` (sampler_comparison.h), `fresnel-maps` (fresnel_maps.h) and
// `transport-maps` (transport_maps.h) are registered by their own functions.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli_checks.h"
#include "fresnel_maps.h"
#include "progress.h"
#include "render_output.h"
#include "renderer.h"
#include "sampler_comparison.h"
#include "scene_file.h"
#include "spectral.h"
#include "transport_maps.h"

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

// nkrender's default sampler: the most efficient one measured on the shipped scenes (docs/nkrender.md,
// "Defaults"); the library's RenderSettings keeps random, which its tests and studies are written against.
constexpr const char* kDefaultSampler = "sobol";

struct RenderOptions {
  std::string scene_file, out = "out/render", manifest, data_dir;
  nkr::RenderSettings rs = [] {
    nkr::RenderSettings r;
    r.sampler = kDefaultSampler;
    return r;
  }();
  std::string integrator = nkr::IntegratorSettings{}.name;
  std::string randomise = nkr::capitulum_randomisation_name(nkr::SamplerOptions{}.capitulum);
  std::string fresnel = nkr::to_string(nkr::FresnelMode::lut);
  std::string multiscatter = nkr::to_string(nkr::MetalLibrary{}.multiscatter);
  std::string transport = nkr::transport_names().name(nkr::Transport::rgb);
  double time = 0;  // > 0: --time
  bool quiet = false;
};

void add_render_options(CLI::App& app, RenderOptions& o) {
  using namespace nk::cli;
  app.add_option("scene", o.scene_file, "scene file (JSON); omitted: the built-in Cornell box");
  app.add_option("-o,--output", o.out,
                 "output path, with or without .exr/.png: writes both .exr (linear) and .png (sRGB)")
      ->capture_default_str();
  CLI::Option* spp =
      app.add_option("--spp", o.rs.spp, "samples per pixel")->capture_default_str()->check(range(1, 1 << 20));
  app.add_option("--time", o.time,
                 "render for this many seconds of wall time instead of --spp: passes of growing spp, the last one "
                 "finished written, its spp in the EXR (nkrender_spp). The spp reached depends on the machine and "
                 "its load, so the image is not deterministic; it equals a --spp render of the spp reached")
      ->check(range(0.01, 31536000.0))
      ->excludes(spp);
  app.add_option("--width", o.rs.width, "image width")->capture_default_str()->check(range(1, 1 << 14));
  app.add_option("--height", o.rs.height, "image height")->capture_default_str()->check(range(1, 1 << 14));
  app.add_option("--seed", o.rs.seed, "random seed; the image is a function of the seed only")->capture_default_str();
  app.add_option("--threads", o.rs.threads, "worker threads (0: all cores)")->capture_default_str()->check(threads());
  app.add_option("--max-depth", o.rs.integrator.max_depth, "maximum bounces")
      ->capture_default_str()
      ->check(range(0, 1000));
  app.add_option("--integrator", o.integrator,
                 "path (path tracing with next-event estimation), bdpt (bidirectional: converges on caustics), "
                 "path+light (only the path-tracing and light-tracing strategies of bdpt: cheaper, caustics too), "
                 "vcm (vertex connection and merging: also caustics seen in mirrors; spp is its iterations), vm "
                 "(vcm's merging only) or bpt (vcm's connections only)")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::integrator_names()));
  app.add_option("--vcm-radius", o.rs.integrator.vcm_radius,
                 "vcm, vm: the first iteration's merge radius in scene units (0: --vcm-radius-pixels)")
      ->capture_default_str()
      ->check(non_negative());
  app.add_option("--vcm-radius-pixels", o.rs.integrator.vcm_radius_pixels,
                 "vcm, vm: with --vcm-radius 0, the first radius in pixel footprints at the first hit")
      ->capture_default_str()
      ->check(positive());
  app.add_option("--vcm-alpha", o.rs.integrator.vcm_alpha,
                 "vcm, vm: the merge radius shrinks as iteration^((alpha - 1) / 2); spp is the iteration count")
      ->capture_default_str()
      ->check(fraction());
  app.add_option("--env-scene-fraction", o.rs.integrator.env_scene_fraction,
                 "bdpt, path+light, vcm, vm, bpt under an environment map: the fraction of its light subpaths "
                 "started on a disk covering the whole scene; the rest on disks covering its metal and glass "
                 "shapes (1: all on the scene's, as pbrt-v3: measured best on the shipped scenes; 0.3-0.5 where a "
                 "small glass or metal object casts a caustic on a wide diffuse surface)")
      ->capture_default_str()
      ->check(fraction());
  app.add_option("--sampler", o.rs.sampler,
                 "sampling strategy; the default is the most efficient measured on the shipped scenes "
                 "(1 / (MSE x time): docs/nkrender.md, Defaults)")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::sampler_names()));
  app.add_option("--capitulum-random", o.randomise, "capitulum randomisation per pixel")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::capitulum_randomisation_names()));
  app.add_option("--fresnel", o.fresnel,
                 "conductor Fresnel: the compiled LUT, the full spectral integral per hit, or an engine's cheap model "
                 "with parameters from the LUT: schlick (F0), f82 (F82-tint: F0 and the LUT at 81.8 deg, cos 1/7)")
      ->capture_default_str()
      ->check(one_of(nkr::fresnel_mode_names()));
  app.add_option("--multiscatter", o.multiscatter,
                 "rough conductors: none (single scattering), tables (Kulla-Conty from nkc's tables), random-walk "
                 "(Heitz 2016, ground truth)")
      ->capture_default_str()
      ->check(one_of(nkr::multiscatter_names()));
  app.add_option(
         "--transport", o.transport,
         "light transport: rgb (the LUTs' RGB, multiplied per bounce) or spectral (4 hero wavelengths per path: "
         "conductors from their n, k, albedos and emitters uplifted; the reference)")
      ->capture_default_str()
      ->check(one_of(nkr::transport_names()));
  app.add_option("--materials", o.manifest,
                 "load metals from an nkc manifest.json (and its EXR) instead of the compiled-in LUTs");
  app.add_option("--data-dir", o.data_dir, "dataset root for --fresnel spectral, --transport spectral and dielectrics' ior_dataset");
  app.add_flag("-q,--quiet", o.quiet, "no progress bar");
}

int run_render(RenderOptions o) {
  o.rs.sampler_options.capitulum = nkr::parse_capitulum_randomisation(o.randomise);
  o.rs.integrator.name = o.integrator;
  nkr::MetalLibrary metals = nkr::make_metals(o.manifest, nkr::fresnel_mode_names().parse(o.fresnel),
                                              nkr::multiscatter_names().parse(o.multiscatter), o.data_dir);
  nkr::Scene scene = o.scene_file.empty() ? nkr::default_scene(std::move(metals))
                                          : nkr::load_scene_file(o.scene_file, std::move(metals), o.data_dir);
  if (nkr::transport_names().parse(o.transport) == nkr::Transport::spectral)
    nkr::enable_spectral_transport(scene, o.data_dir);
  nkr::RenderStats stats;
  auto bar = std::make_unique<nkr::Progress>("");
  std::function<void(int, int)> progress;
  if (!o.quiet) progress = [&](int done, int total) { (*bar)(done, total); };
  RenderRecord record = render_record(scene, o.rs);  // before rendering: mixed spaces are an error
  const std::string out = image_base(o.out);
  // --time: one bar per pass, labelled with the pass, its spp and the time it was sized to fill.
  auto on_pass = [&](int pass, int spp, double left) {
    if (o.quiet) return;
    if (pass > 1) bar->finish();
    bar = std::make_unique<nkr::Progress>(pass == 1 ? "pass 1, 1 spp (timing): "
                                                    : "pass " + std::to_string(pass) + ", " + std::to_string(spp) +
                                                          " spp (estimated to fill 90% of " +
                                                          std::to_string(static_cast<int>(left + 0.5)) + " s): ");
  };
  const nkr::Image img = o.time > 0 ? nkr::render_for(o.time, scene, o.rs, stats, progress, on_pass, &g_interrupted)
                                    : nkr::render(scene, o.rs, stats, progress, &g_interrupted);
  record.settings.spp = stats.spp, record.time_budget = o.time;
  if (!o.quiet) bar->finish();
  if (stats.interrupted) {
    // Never over a previous complete image: the partial render gets its own name.
    write_render(out + ".partial", img, record);
    std::fprintf(stderr, "nkrender: interrupted; the pixels finished so far are in %s.partial.exr and %s.partial.png\n",
                 out.c_str(), out.c_str());
    return 130;
  }
  write_render(out, img, record);
  // Spectral transport takes conductors from their n, k: --fresnel does not apply to them there.
  const std::string fresnel = scene.spectral ? "spectral transport" : o.fresnel + " Fresnel";
  std::printf("nkrender: %dx%d, %d spp, %s sampler, %s, %.2f s, %.2f M paths/s -> %s.exr, %s.png\n", o.rs.width,
              o.rs.height, stats.spp, o.rs.sampler.c_str(), fresnel.c_str(), stats.seconds,
              stats.paths / stats.seconds / 1e6, out.c_str(), out.c_str());
  if (o.time > 0)
    std::printf("nkrender: --time %g: %d passes, the last finished one %d spp\n", o.time, stats.passes, stats.spp);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_sigint);  // first thing: a Ctrl-C while the scene loads still ends in a clean stop
  CLI::App app{"nkrender: path-trace a scene whose metals come from measured n + ik data, through nkc's LUTs"};
  app.footer(
      "Examples:\n"
      "  nkrender                                    # the built-in Cornell box -> out/render.exr, out/render.png\n"
      "  nkrender scenes/scratched_metals.json --width 640 --height 320 -o out/metals\n"
      "  nkrender --time 30 -o out/box               # as many spp as 30 s allow; the spp reached is in the EXR\n"
      "  nkrender --fresnel spectral -o out/spectral # the full spectral integral at every hit (ground truth)\n"
      "  nkrender --materials /tmp/lut/manifest.json # metals compiled by 'nkc compile --out /tmp/lut', no rebuild");
  RenderOptions render_options;
  add_render_options(app, render_options);
  CompareCommand compare_options;
  CLI::App* compare = add_compare_command(app, compare_options);
  FresnelMapsOptions maps_options;
  CLI::App* maps = add_fresnel_maps_command(app, maps_options);
  TransportMapsOptions transport_options;
  CLI::App* transport = add_transport_maps_command(app, transport_options);
  CLI11_PARSE(app, argc, argv);
  // fresnel-maps and transport-maps stop on Ctrl-C as the main render does (the unfinished render as .partial); compare
  // writes each result atomically, so Ctrl-C just stops it.
  if (*maps) return run_fresnel_maps(maps_options, &g_interrupted);
  if (*transport) return run_transport_maps(transport_options, &g_interrupted);
  if (*compare) std::signal(SIGINT, SIG_DFL);
  try {
    return *compare ? run_compare_command(compare_options) : run_render(render_options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, *compare ? "nkrender compare: error: %s\n" : "\nnkrender: error: %s\n", e.what());
    return 1;
  }
}
