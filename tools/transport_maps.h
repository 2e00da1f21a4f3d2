// `nkrender transport-maps`: one scene rendered in RGB transport (the metals' LUTs multiplied per bounce) and in
// spectral transport at the same seed, spp and size, and the per-pixel CIEDE2000 map of the first against the
// second: what RGB transport costs in an image even with exact LUTs (docs/studies/rgb-transport-cost.md, "In
// images"). The noise floor is spectral transport at a second seed against the first.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>

#include "delta_e_maps.h"
#include "metal_library.h"

namespace CLI {
class App;
}

struct TransportMapsOptions {
  std::string scene_file;  // empty: the built-in Cornell box
  std::string out = "out/transport_maps";
  int spp = 256, width = 480, height = 270, threads = 0, max_depth = 8;
  uint64_t seed = 1;
  uint64_t noise_seed = 2;  // the second spectral render, whose ΔE against the first is the noise floor
  double white_y = 1;       // CIELAB white: the space's white chromaticity at this Y (1: the PNG's white)
  double scale_max = 3;     // ΔE00 at the top of the false-colour scale
  std::string sampler = nkr::RenderSettings{}.sampler;
  std::string multiscatter = nkr::to_string(nkr::MetalLibrary{}.multiscatter), manifest, data_dir;
  bool quiet = false;
};

// Registers the subcommand and its options on `app`; run_transport_maps does the work when it was given.
CLI::App* add_transport_maps_command(CLI::App& app, TransportMapsOptions& o);
// Renders, writes every output under o.out and prints the table. Returns the exit status: 0, 1 on an error
// (printed, naming the option or file), 130 when `cancel` stopped it (the unfinished render as .partial).
int run_transport_maps(const TransportMapsOptions& o, const std::atomic<bool>* cancel = nullptr);
