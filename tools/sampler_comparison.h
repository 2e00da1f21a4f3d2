// `nkrender compare`: one scene rendered with every sampler at the same spp, against a cached reference.
#pragma once
#include <string>
#include <vector>

#include "image_compare.h"
#include "renderer.h"
#include "scene.h"

struct CompareOptions {
  std::string scene_file;            // empty: the built-in Cornell box
  std::string out = "out/compare";
  std::vector<int> spp{16, 50, 256};
  int grid_spp = 50;                 // the spp shown in the grid image
  int reference_spp = 4096;
  int width = 256, height = 256, threads = 0, zoom = 4;
  uint64_t seed = 1;
  nkr::Crop crop{60, 190, 64, 64};   // the default scene: floor between gold and platinum, soft shadows
};

int run_compare(const CompareOptions& o, const nkr::Scene& scene);
