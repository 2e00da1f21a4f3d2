#include "renderer.h"

namespace nkr {

Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats, const ProgressFn& progress,
             const std::atomic<bool>* cancel) {
  return make_integrator(settings.integrator)->render(scene, settings, stats, progress, cancel);
}

}  // namespace nkr
