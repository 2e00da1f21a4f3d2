// `nkrender compare`: one scene rendered with every integrator and sampler asked for, in every transport asked
// for, at the same spp, against a cached reference of the same transport.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "image_compare.h"
#include "metal_library.h"
#include "renderer.h"
#include "sampler.h"
#include "scene.h"

struct CompareOptions {
  std::string scene_file;  // empty: the built-in Cornell box
  std::string out = "out/compare";
  std::vector<int> spp{16, 50, 256};
  int grid_spp = 50;  // the spp shown in the grid image
  int reference_spp = 4096;
  int width = 256, height = 256, threads = 0, zoom = 4;
  uint64_t seed = 1;
  nkr::Crop crop{60, 190, 64, 64};      // the default scene: floor between gold and platinum, soft shadows
  nkr::SamplerOptions sampler_options;  // e.g. how many dimensions are structured (the per-dimension study)
  // The compared renders' integrators, each with every sampler; the reference is always path traced (its
  // cache key does not change). Every ratio is to random sampling with the first integrator.
  std::vector<std::string> integrators{"path"};  // registered integrator names
  // The compared samplers; random is always rendered (first): it is the baseline and measures the reference's noise.
  std::vector<std::string> samplers = nkr::sampler_names();
  // The transports (nkr::transport_names()), each against its own reference of the same transport: the
  // efficiency figures measure noise (spectral colour noise included), not RGB transport's bias, which is
  // reported apart as the ΔE00 between the two references.
  std::vector<std::string> transports{"rgb"};
  std::string data_dir;  // dataset root for spectral transport
  float vcm_radius_pixels = nkr::IntegratorSettings{}.vcm_radius_pixels;  // vcm, vm: the merge radius
  // Light subpaths from an environment map: the fraction started on the whole scene's disk. With more than
  // one, every integrator but path is rendered with each, named "bdpt@0.5" in the tables.
  std::vector<float> env_scene_fractions{nkr::IntegratorSettings{}.env_scene_fraction};
};

// Equal-time efficiency, 1 / (MSE × time), of a render relative to a baseline's, both MSEs corrected for
// the reference's own noise (its MSE, mse_ref, is part of every measured MSE and is subtracted; base_mse_ref
// when the baseline's reference is another one, as RGB's for a spectral render). Above 1:
// the render reaches a given error in less time than the baseline. NaN (null in JSON, "n/a" in tables) when
// either error is within the reference's noise: the figure would be noise over noise.
inline double relative_efficiency(double rmse, double seconds, double base_rmse, double base_seconds,
                                  double mse_ref = 0, double base_mse_ref = -1) {
  const double mse = rmse * rmse - mse_ref, base = base_rmse * base_rmse - (base_mse_ref < 0 ? mse_ref : base_mse_ref);
  if (!(mse > 0 && base > 0)) return std::nan("");
  return base * base_seconds / (mse * seconds);
}

int run_compare(const CompareOptions& o, const nkr::Scene& scene);

namespace CLI {
class App;
}

// The command line of `nkrender compare`: the options, and the metals and integrators by name.
struct CompareCommand {
  CompareOptions options;
  std::vector<int> crop;  // x,y,w,h; empty: options.crop
  std::vector<std::string> integrators{"path"};
  std::string randomise = nkr::capitulum_randomisation_name(nkr::SamplerOptions{}.capitulum);
  std::string fresnel = nkr::to_string(nkr::FresnelMode::lut);
  std::string multiscatter = nkr::to_string(nkr::MetalLibrary{}.multiscatter);
  std::string manifest;
};

// Registers `compare` and its options on `app`; run_compare_command does the work when it was given.
CLI::App* add_compare_command(CLI::App& app, CompareCommand& c);
// Loads the metals and the scene, checks the crop against the size, runs run_compare. Throws on bad input.
int run_compare_command(CompareCommand c);
