// `nkrender compare`: one scene rendered with every sampler at the same spp, against a cached reference.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "image_compare.h"
#include "renderer.h"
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
  // The compared renders' integrator; the reference is always path traced (its cache key does not change).
  nkr::IntegratorSettings::Method integrator = nkr::IntegratorSettings::Method::path;
};

// Equal-time efficiency, 1 / (MSE × time), of a render relative to a baseline's, both MSEs corrected for
// the reference's own noise (its MSE, mse_ref, is part of every measured MSE and is subtracted). Above 1:
// the render reaches a given error in less time than the baseline.
inline double relative_efficiency(double rmse, double seconds, double base_rmse, double base_seconds,
                                  double mse_ref = 0) {
  const double mse = std::max(1e-30, rmse * rmse - mse_ref), base = std::max(1e-30, base_rmse * base_rmse - mse_ref);
  return base * base_seconds / (mse * seconds);
}

int run_compare(const CompareOptions& o, const nkr::Scene& scene);
