// nkrender: a small path tracer that renders measured metals through nkc's LUTs. See README.md, "nkrender".
#include <ImfHeader.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfIntAttribute.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "atomic_file.h"
#include "color_space.h"
#include "image_io.h"
#include "cheap_fresnel.h"
#include "progress.h"
#include "renderer.h"
#include "scene_file.h"
#include "fresnel_maps.h"
#include "sampler_comparison.h"

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

// The output's base name: "-o out/x", "-o out/x.exr" and "-o out/x.png" all write out/x.exr and out/x.png.
std::string image_base(const std::string& out) {
  const std::filesystem::path p(out);
  return p.extension() == ".exr" || p.extension() == ".png" ? (p.parent_path() / p.stem()).string() : out;
}

// The render is in its metals' linear space: the EXR says so by its chromaticities; the PNG is sRGB, so
// another space is converted to linear sRGB first (Bradford between the whites).
void write_image(const std::string& base, const nkr::Image& img, const nkr::RenderSettings& rs,
                 const std::string& fresnel, const std::string& multiscatter, const std::string& space_name) {
  const auto parent = std::filesystem::path(base).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const nk::ColorSpace cs = nk::color_space(space_name), srgb = nk::color_space("srgb");
  Imf::Header h = nk::exr_header(img.width, img.height, cs);
  h.insert("nkrender_color_space", Imf::StringAttribute(cs.name + " (linear)"));
  std::vector<float> png_rgb = img.rgb;
  if (cs.name != srgb.name) {
    const nk::Mat3 m =
        nk::mul(nk::inverse(nk::rgb_to_xyz(srgb)),
                nk::mul(nk::bradford(nk::xyz_from_chromaticity(cs.white), nk::xyz_from_chromaticity(srgb.white)),
                        nk::rgb_to_xyz(cs)));
    for (size_t i = 0; i + 2 < png_rgb.size(); i += 3) {
      const nk::Vec3 v = nk::mul(m, nk::Vec3{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]});
      for (int c = 0; c < 3; ++c) png_rgb[i + c] = static_cast<float>(v[c]);
    }
  }
  h.insert("nkrender_spp", Imf::IntAttribute(rs.spp));
  h.insert("nkrender_sampler", Imf::StringAttribute(rs.sampler));
  h.insert("nkrender_integrator", Imf::StringAttribute(rs.integrator.name));
  h.insert("nkrender_fresnel", Imf::StringAttribute(fresnel));
  h.insert("nkrender_multiscatter", Imf::StringAttribute(multiscatter));
  h.insert("nkrender_seed", Imf::StringAttribute(std::to_string(rs.seed)));
  nk::StagedWrites files;  // both images or neither
  files.write(base + ".exr", [&](const std::string& tmp) { nk::write_exr_file(tmp, h, img.rgb, base + ".exr"); });
  files.write(base + ".png",
              [&](const std::string& tmp) { nk::write_png_file(tmp, img.width, img.height, png_rgb, base + ".png"); });
  files.commit();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_sigint);  // first thing: a Ctrl-C while the scene loads still ends in a clean stop
  CLI::App app{"nkrender: path-trace a scene whose metals come from measured n + ik data, through nkc's LUTs"};
  app.footer(
      "Examples:\n"
      "  nkrender                                    # the built-in Cornell box -> out/render.exr, out/render.png\n"
      "  nkrender scenes/scratched_metals.json --width 640 --height 320 -o out/metals\n"
      "  nkrender --fresnel spectral -o out/spectral # the full spectral integral at every hit (ground truth)\n"
      "  nkrender --materials /tmp/lut/manifest.json # metals compiled by 'nkc compile --out /tmp/lut', no rebuild");
  std::string scene_file, out = "out/render", fresnel = "lut", manifest, data_dir;
  nkr::RenderSettings rs;
  bool quiet = false;
  app.add_option("scene", scene_file, "scene file (JSON); omitted: the built-in Cornell box");
  app.add_option("-o,--output", out,
                 "output path, with or without .exr/.png: writes both .exr (linear) and .png (sRGB)")
      ->capture_default_str();
  app.add_option("--spp", rs.spp, "samples per pixel")->capture_default_str()->check(CLI::Range(1, 1 << 20));
  app.add_option("--width", rs.width, "image width")->capture_default_str()->check(CLI::Range(1, 1 << 14));
  app.add_option("--height", rs.height, "image height")->capture_default_str()->check(CLI::Range(1, 1 << 14));
  app.add_option("--seed", rs.seed, "random seed; the image is a function of the seed only")->capture_default_str();
  app.add_option("--threads", rs.threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-depth", rs.integrator.max_depth, "maximum bounces")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  std::string integrator = "path";
  app.add_option("--integrator", integrator,
                 "path (path tracing with next-event estimation), bdpt (bidirectional: converges on caustics) or "
                 "path+light (only the path-tracing and light-tracing strategies of bdpt: cheaper, caustics too)")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::integrator_names()));
  app.add_option("--sampler", rs.sampler, "sampling strategy")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::sampler_names()));
  std::string randomise = "rotate-jitter";
  app.add_option("--capitulum-random", randomise,
                 "capitulum randomisation per pixel: rotate-jitter, rotate, offset, none")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::capitulum_randomisation_names()));
  app.add_option("--fresnel", fresnel,
                 "conductor Fresnel: the compiled LUT, the full spectral integral per hit, or an engine's cheap model "
                 "with parameters from the LUT: schlick (F0), f82 (F82-tint: F0 and the LUT at 81.8 deg, cos 1/7)")
      ->capture_default_str()
      ->check(CLI::IsMember({"lut", "spectral", "schlick", "f82"}));
  std::string multiscatter = "tables";
  app.add_option("--multiscatter", multiscatter,
                 "rough conductors: none (single scattering), tables (Kulla-Conty from nkc's tables), random-walk "
                 "(Heitz 2016, ground truth)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "tables", "random-walk"}));
  app.add_option("--materials", manifest,
                 "load metals from an nkc manifest.json (and its EXR) instead of the compiled-in LUTs");
  app.add_option("--data-dir", data_dir, "dataset root for --fresnel spectral");
  app.add_flag("-q,--quiet", quiet, "no progress bar");

  CompareOptions co;
  std::vector<int> crop;
  auto* compare = app.add_subcommand(
      "compare", "render one scene with every sampler at the same spp against a cached reference; writes out/compare/");
  compare->add_option("scene", co.scene_file, "scene file; omitted: the built-in Cornell box");
  compare->add_option("--spp", co.spp, "sample counts to compare (the error-versus-spp slope is fitted over them)")
      ->capture_default_str()
      ->delimiter(',');
  compare->add_option("--grid-spp", co.grid_spp, "the spp shown in the grid image")->capture_default_str();
  compare
      ->add_option("--reference-spp", co.reference_spp, "spp of the reference (random sampler, another seed; cached)")
      ->capture_default_str();
  compare->add_option("--width", co.width, "image width")->capture_default_str();
  compare->add_option("--height", co.height, "image height")->capture_default_str();
  compare->add_option("--crop", crop, "x,y,w,h of the zoomed crop in the grid")->delimiter(',')->expected(4);
  compare->add_option("--zoom", co.zoom, "magnification of the crop")->capture_default_str();
  compare->add_option("--seed", co.seed, "seed of the compared renders")->capture_default_str();
  compare->add_option("--threads", co.threads, "worker threads (0: all cores)")->capture_default_str();
  std::vector<std::string> compare_integrators{"path"};
  compare
      ->add_option("--integrator", compare_integrators,
                   "integrators of the compared renders, comma-separated: path, bdpt, path+light (each with every "
                   "sampler, all relative to random sampling with the first; the reference is path traced)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::integrator_names()));
  std::string compare_randomise = "rotate-jitter";
  compare
      ->add_option("--capitulum-random", compare_randomise,
                   "the capitulum's randomisation per pixel (capitulum and capitulum-sobol): rotate-jitter, rotate, "
                   "offset, none")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::capitulum_randomisation_names()));
  compare->add_option("--out", co.out, "output folder")->capture_default_str();
  compare
      ->add_option("--structured-2d", co.sampler_options.structured_2d,
                   "2D dimensions drawn from the sampler's sets (pixel, lens, then light and BSDF per bounce); later "
                   "ones are PCG32")
      ->capture_default_str();
  compare
      ->add_option("--structured-1d", co.sampler_options.structured_1d,
                   "1D dimensions drawn from the sampler's sets (light choice, BSDF choice, roulette per bounce)")
      ->capture_default_str();
  FresnelMapsOptions maps_options;
  auto* maps = add_fresnel_maps_command(app, maps_options);
  CLI11_PARSE(app, argc, argv);
  if (*maps)
    return run_fresnel_maps(maps_options,
                            &g_interrupted);  // Ctrl-C as the main render: the unfinished render as .partial
  if (*compare) {
    std::signal(SIGINT, SIG_DFL);  // compare writes each result atomically; Ctrl-C just stops it
    try {
      if (crop.size() == 4) co.crop = {crop[0], crop[1], crop[2], crop[3]};
      co.sampler_options.capitulum = nkr::parse_capitulum_randomisation(compare_randomise);
      co.integrators = compare_integrators;
      if (std::find(co.spp.begin(), co.spp.end(), co.grid_spp) == co.spp.end()) co.spp.push_back(co.grid_spp);
      nkr::MetalLibrary metals = nkr::compiled_metals();
      const nkr::Scene scene = co.scene_file.empty() ? nkr::default_scene(std::move(metals))
                                                     : nkr::load_scene_file(co.scene_file, std::move(metals));
      return run_compare(co, scene);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "nkrender compare: error: %s\n", e.what());
      return 1;
    }
  }
  rs.sampler_options.capitulum = nkr::parse_capitulum_randomisation(randomise);
  rs.integrator.name = integrator;

  try {
    nkr::MetalLibrary metals = manifest.empty() ? nkr::compiled_metals() : nkr::load_manifest_metals(manifest);
    if (fresnel == "spectral") nkr::enable_spectral_fresnel(metals, data_dir);
    if (fresnel == "schlick" || fresnel == "f82")
      nkr::use_cheap_fresnel(metals, fresnel == "schlick" ? nkr::CheapFresnel::schlick : nkr::CheapFresnel::f82_tint);
    metals.multiscatter = nkr::multiscatter_from_string(multiscatter);
    if (metals.multiscatter == nkr::Multiscatter::tables && !metals.has_rough_tables())
      throw std::runtime_error(
          "--multiscatter tables: the metals have no rough tables (recompile them with this nkc), or pass "
          "--multiscatter none");
    const nkr::Scene scene = scene_file.empty() ? nkr::default_scene(std::move(metals))
                                                : nkr::load_scene_file(scene_file, std::move(metals));
    nkr::RenderStats stats;
    nkr::Progress bar("");
    std::function<void(int, int)> progress;
    if (!quiet) progress = std::ref(bar);
    const std::string space = scene.metals.color_space();  // before rendering: mixed spaces are an error
    out = image_base(out);
    const nkr::Image img = nkr::render(scene, rs, stats, progress, &g_interrupted);
    if (!quiet) bar.finish();
    if (stats.interrupted) {
      // Never over a previous complete image: the partial render gets its own name.
      write_image(out + ".partial", img, rs, fresnel, multiscatter, space);
      std::fprintf(stderr,
                   "nkrender: interrupted; the pixels finished so far are in %s.partial.exr and %s.partial.png\n",
                   out.c_str(), out.c_str());
      return 130;
    }
    write_image(out, img, rs, fresnel, multiscatter, space);
    std::printf("nkrender: %dx%d, %d spp, %s sampler, %s Fresnel, %.2f s, %.2f M paths/s -> %s.exr, %s.png\n", rs.width,
                rs.height, rs.spp, rs.sampler.c_str(), fresnel.c_str(), stats.seconds,
                stats.paths / stats.seconds / 1e6, out.c_str(), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nnkrender: error: %s\n", e.what());
    return 1;
  }
}
