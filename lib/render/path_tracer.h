// Unidirectional path tracing: next-event estimation on the area lights, combined with BSDF sampling by
// multiple importance sampling (power heuristic, Veach 1997 §9.2), Russian roulette after a few bounces.
#pragma once
#include <memory>

#include "integrator.h"

namespace nkr {

// The integrator "path"; draws with SampleLayout::path_tracer().
std::unique_ptr<Integrator> make_path_tracer(const IntegratorSettings& settings);

}  // namespace nkr
