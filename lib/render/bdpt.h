// Bidirectional path tracing (Veach 1997 ch. 10, laid out as pbrt-v3 §16.3): a camera subpath and a light
// subpath per pixel sample, joined by every connection strategy (s light vertices, t camera vertices):
// s = 0 (the camera path hits a light), s = 1 (next-event estimation), t = 1 (light tracing: a light-path
// vertex joined to the lens, splatted into whatever pixel it lands in) and the rest; each weighed by multiple
// importance sampling with the power heuristic. Same BSDFs (the multiscatter compensation lobe included),
// lights and bounce limit as the path tracer, so both converge to the same image. Unlike pbrt-v3, the s = 1
// weight uses next-event estimation's own density (the cone on spheres), not the light subpath's (uniform area).
// Lights: area lights (quads, spheres) and an environment map, with every strategy: light subpaths start on
// a light chosen by power, the map's from a disk around the scene (pbrt-v3's infinite light), so caustics lit
// by the map are traced from it; a uniform environment is found only by camera paths (weight 1). The
// vertices, walks, densities and MIS weights are in path_vertex.h.
#pragma once
#include <memory>
#include <vector>

#include "path_vertex.h"
#include "pixel_integrator.h"

namespace nkr {

// For tests: one strategy's MIS-weighted contribution.
struct StrategyRecord {
  int s, t;
  Color l;
};

// The estimate along camera ray `ray` (made by Camera::ray for an image of width × height): the strategies
// with t ≥ 2 are returned, the t = 1 ones appended to `splats`. Never NaN or Inf (a non-finite strategy
// contributes zero). `record`, when given, receives every non-zero strategy.
Color bdpt_radiance(const Scene& s, const Ray& ray, Sampler& sampler, const IntegratorSettings& settings, int width,
                    int height, std::vector<Splat>& splats, std::vector<StrategyRecord>* record = nullptr,
                    Strategies strategies = Strategies::all);

// The sample layout bdpt_radiance draws from (sampler.h): the camera subpath's dimensions where the path
// tracer has them, the light subpath's after every camera-side one.
SampleLayout bdpt_layout(const IntegratorSettings& settings);

// The integrators "bdpt" (every strategy) and "path+light" (path tracing with next-event estimation, s ≤ 1,
// and light tracing, t = 1, weighed among themselves).
std::unique_ptr<Integrator> make_bdpt(const IntegratorSettings& settings, Strategies strategies);

}  // namespace nkr
