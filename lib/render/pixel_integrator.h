// The shared loop of per-pixel integrators: tiles shared out to worker threads; each pixel's samples are
// summed in a fixed order from its own random streams, and light-tracing splats in tile order, so the image
// does not depend on the thread count. An integrator that works in passes can run its camera pass through
// render_tiles too.
#pragma once
#include <cstdint>
#include <map>
#include <mutex>
#include <vector>

#include "integrator.h"

namespace nkr {

// A light-tracing contribution to pixel `pixel` (y · width + x); the image adds the sum over a pixel / spp.
struct Splat {
  uint32_t pixel;
  Color l;
};

// The splat image, summed in tile order whatever order the tiles finish in, so that it (float addition
// included) does not depend on the thread count. Tiles that finish early wait in `pending_` until every
// tile before them is in.
class SplatFilm {
 public:
  SplatFilm(int width, int height) : sum_(static_cast<size_t>(width) * height * 3, 0.0) {}
  void submit(int tile, std::vector<Splat> splats);        // thread-safe
  const std::vector<double>& sum() const { return sum_; }  // rgb per pixel, row-major

 private:
  std::mutex mutex_;
  std::map<int, std::vector<Splat>> pending_;
  int next_ = 0;
  std::vector<double> sum_;
};

// One pixel sample's estimate along its camera ray (drawn from Dim::pixel and Dim::lens), with light-tracing
// contributions to any pixel appended to `splats`. Called from several threads at once.
using CameraRayEstimator = std::function<Color(const Ray& ray, Sampler& sampler, std::vector<Splat>& splats)>;

// The image of spp samples per pixel, each drawn with `layout`, plus the splats divided by spp (light tracing
// made spp light paths per pixel, like the camera side: pbrt-v3 §16.3.4). Fills `stats`.
Image render_tiles(const Scene& scene, const RenderSettings& rs, const SampleLayout& layout, RenderStats& stats,
                   const ProgressFn& progress, const std::atomic<bool>* cancel, const CameraRayEstimator& li);

// An integrator that estimates each camera ray on its own: li() is all it has to say.
class PixelIntegrator : public Integrator {
 public:
  explicit PixelIntegrator(SampleLayout layout = SampleLayout::path_tracer()) : layout_(layout) {}
  Image render(const Scene& scene, const RenderSettings& rs, RenderStats& stats, const ProgressFn& progress,
               const std::atomic<bool>* cancel) const final;

 protected:
  // Never NaN or Inf. `rs` gives the film size (light tracing needs it to splat).
  virtual Color li(const Scene& scene, const RenderSettings& rs, const Ray& ray, Sampler& sampler,
                   std::vector<Splat>& splats) const = 0;

 private:
  SampleLayout layout_;
};

}  // namespace nkr
