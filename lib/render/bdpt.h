// Bidirectional path tracing (Veach 1997 ch. 10, laid out as pbrt-v3 §16.3): a camera subpath and a light
// subpath per pixel sample, joined by every connection strategy (s light vertices, t camera vertices):
// s = 0 (the camera path hits a light), s = 1 (next-event estimation), t = 1 (light tracing: a light-path
// vertex joined to the lens, splatted into whatever pixel it lands in) and the rest; each weighed by multiple
// importance sampling with the power heuristic. Same BSDFs (the multiscatter compensation lobe included),
// lights and bounce limit as the path tracer, so both converge to the same image. Unlike pbrt-v3, the s = 1
// weight uses next-event estimation's own density (the cone on spheres), not the light subpath's (uniform area).
// Lights: area lights (quads, spheres) with every strategy; a uniform environment, found only by camera paths
// (weight 1); an environment map, found by camera paths escaping (s = 0) and by next-event estimation (s = 1),
// weighed against each other by the power heuristic as in the path tracer. Light subpaths never start on the
// environment (pbrt's would, from a disk around the scene), so caustics lit by the environment alone are
// still path-traced.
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
  V3 l;
};

// For tests: one strategy's MIS-weighted contribution.
struct StrategyRecord {
  int s, t;
  V3 l;
};

// The estimate along camera ray `ray` (made by Camera::ray for an image of width × height): the strategies
// with t ≥ 2 are returned, the t = 1 ones appended to `splats`. Never NaN or Inf (a non-finite strategy
// contributes zero). `record`, when given, receives every non-zero strategy.
V3 bdpt_radiance(const Scene& s, const Ray& ray, Sampler& sampler, const IntegratorSettings& settings, int width,
                 int height, std::vector<Splat>& splats, std::vector<StrategyRecord>* record = nullptr);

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

}  // namespace nkr
