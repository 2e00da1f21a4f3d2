// Unidirectional path tracing: next-event estimation on the area lights, combined with BSDF sampling by
// multiple importance sampling (power heuristic, Veach 1997 §9.2), Russian roulette after a few bounces.
#pragma once
#include "sampler.h"
#include "scene.h"

namespace nkr {

struct IntegratorSettings {
  int max_depth = 8;                                       // bounces
  int rr_depth = 3;                                        // Russian roulette starts after this many bounces
  enum class Method { path, bdpt } method = Method::path;  // bdpt: bidirectional (bdpt.h)
};

// Radiance along the camera ray; never NaN or Inf (a non-finite estimate is replaced by zero).
V3 radiance(const Scene& s, Ray ray, Sampler& sampler, const IntegratorSettings& settings);

}  // namespace nkr
