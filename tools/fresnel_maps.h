// `nkrender fresnel-maps`: one scene rendered with each conductor Fresnel model at the same seed, spp and
// size, and per-pixel CIEDE2000 maps of each against `--fresnel spectral` (docs/studies/fresnel_maps.md, "The cheap
// models in a real image").
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "delta_e_maps.h"
#include "metal_library.h"
#include "renderer.h"

namespace CLI {
class App;
}

// The models fresnel-maps can compare with spectral: every nkr::FresnelMode but spectral itself.
std::vector<std::string> compared_models();

struct FresnelMapsOptions {
  std::string scene_file;  // empty: the built-in Cornell box
  std::string out = "out/fresnel_maps";
  std::vector<std::string> models = compared_models();  // each compared with spectral, the reference
  int spp = 256, width = 480, height = 270, threads = 0, max_depth = 8;
  uint64_t seed = 1;
  uint64_t noise_seed = 2;  // the second spectral render, whose ΔE against the first is the noise floor
  bool noise_floor = true;
  double white_y = 1;    // CIELAB white: the space's white chromaticity at this Y (1: the PNG's white)
  double scale_max = 3;  // ΔE00 at the top of the false-colour scale: 1 purple, 2 orange, 3 and above pale yellow
  std::string sampler = nkr::RenderSettings{}.sampler;
  std::string multiscatter = nkr::to_string(nkr::MetalLibrary{}.multiscatter), manifest, data_dir;
  bool quiet = false;
};

// Registers the subcommand and its options on `app`; run_fresnel_maps does the work when it was given.
CLI::App* add_fresnel_maps_command(CLI::App& app, FresnelMapsOptions& o);
// Renders, writes every output under o.out and prints the table. Returns the exit status: 0, 1 on an error
// (printed, naming the option or file), 130 when `cancel` stopped it (the unfinished render is written as
// <model>.partial.exr/png; the finished ones stay).
int run_fresnel_maps(const FresnelMapsOptions& o, const std::atomic<bool>* cancel = nullptr);
