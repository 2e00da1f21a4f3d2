#include "sampler.h"

#include <stdexcept>

namespace nkr {

std::unique_ptr<Sampler> make_sampler(const std::string& name, uint64_t seed) {
  if (name == "random") return std::make_unique<RandomSampler>(seed);
  throw std::invalid_argument("unknown sampler '" + name + "': expected random");
}

}  // namespace nkr
