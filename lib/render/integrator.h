// Unidirectional path tracing: next-event estimation on the area lights, combined with BSDF sampling by
// multiple importance sampling (power heuristic, Veach 1997 §9.2), Russian roulette after a few bounces.
#pragma once
#include <string>
#include <vector>

#include "sampler.h"
#include "scene.h"

namespace nkr {

struct IntegratorSettings {
  int max_depth = 8;  // bounces
  int rr_depth = 3;   // Russian roulette starts after this many bounces
  // bdpt: bidirectional, every strategy; path_light: the same code with only the strategies s ≤ 1 (path
  // tracing with next-event estimation) and t = 1 (light tracing), weighed among themselves (bdpt.h).
  enum class Method { path, bdpt, path_light } method = Method::path;
};

// Veach 1997 §9.2.4: the weight of a sample drawn with density a against another strategy's density b.
inline float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

// The integrators by name: "path", "bdpt", "path+light"; parse throws std::invalid_argument naming them.
const char* integrator_name(IntegratorSettings::Method m);
const std::vector<std::string>& integrator_names();
IntegratorSettings::Method parse_integrator(const std::string& name);

// Radiance along the camera ray; never NaN or Inf (a non-finite estimate is replaced by zero).
V3 radiance(const Scene& s, Ray ray, Sampler& sampler, const IntegratorSettings& settings);

}  // namespace nkr
