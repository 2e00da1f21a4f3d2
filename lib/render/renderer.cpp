#include "renderer.h"

namespace nkr {

Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats, const ProgressFn& progress,
             const std::atomic<bool>* cancel) {
  Image img = make_integrator(settings.integrator)->render(scene, settings, stats, progress, cancel);
  stats.spp = settings.spp;
  return img;
}

Image render_for(double seconds, const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                 const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) {
  return make_integrator(settings.integrator)->render_for(seconds, scene, settings, stats, progress, on_pass, cancel);
}

}  // namespace nkr
