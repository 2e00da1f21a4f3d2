// Rendering an image: tiles shared out to worker threads; each pixel's samples are summed in a fixed
// order from its own random streams, so the image does not depend on the thread count.
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "image.h"
#include "integrator.h"
#include "scene.h"

namespace nkr {

struct RenderSettings {
  int width = 512, height = 512, spp = 64;
  uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  std::string sampler = "random";
  SamplerOptions sampler_options;
  IntegratorSettings integrator;
};

struct RenderStats {
  double seconds = 0;
  double cpu_seconds = 0;  // summed over the worker threads
  long long paths = 0;
  bool interrupted = false;
};

// `progress(done, total)` is called from the calling thread a few times a second; `cancel` stops the
// render within a pixel (the image then holds the pixels finished so far, the rest black).
Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats,
             const std::function<void(int, int)>& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace nkr
