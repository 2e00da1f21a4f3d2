// Rendering an image with the integrator the settings name (integrator.h).
#pragma once
#include <atomic>

#include "image.h"
#include "integrator.h"
#include "scene.h"

namespace nkr {

// make_integrator(settings.integrator)->render(...): throws std::invalid_argument for an unknown integrator.
// `progress(done, total)` is called from the calling thread a few times a second; `cancel` stops the
// render within a pixel (the image then holds the pixels finished so far, the rest black).
Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats, const ProgressFn& progress = {},
             const std::atomic<bool>* cancel = nullptr);

// make_integrator(settings.integrator)->render_for(seconds, ...): renders for `seconds` of wall time; the
// image's spp is stats.spp (Integrator::render_for). `cancel` stops it: stats.interrupted if no pass finished.
Image render_for(double seconds, const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                 const ProgressFn& progress = {}, const PassFn& on_pass = {},
                 const std::atomic<bool>* cancel = nullptr);

}  // namespace nkr
