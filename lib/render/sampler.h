// The sampler interface every sampling decision of the renderer goes through: hemisphere directions,
// light-sample positions and the lens. A sampler is told which pixel sample it serves, then hands out
// points of the unit square; the warps onto disk and hemisphere live in warp.h.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "pcg.h"

namespace nkr {

struct P2 {
  float x, y;
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Start sample `index` of `count` for pixel (px, py); every later call depends only on these and the seed.
  virtual void start(int px, int py, int index, int count) = 0;
  virtual float next1() = 0;
  virtual P2 next2() = 0;
};

// Independent uniform random numbers from PCG32, one stream per pixel sample.
class RandomSampler final : public Sampler {
 public:
  explicit RandomSampler(uint64_t seed) : seed_(seed) {}
  void start(int px, int py, int index, int) override {
    rng_ = Pcg32(mix64(seed_ ^ mix64((static_cast<uint64_t>(py) << 32) | static_cast<uint32_t>(px))), static_cast<uint64_t>(index));
  }
  float next1() override { return rng_.uniform(); }
  P2 next2() override { return {rng_.uniform(), rng_.uniform()}; }

 private:
  uint64_t seed_;
  Pcg32 rng_{0, 0};
};

// The samplers by name ("random"); throws std::invalid_argument listing the known names.
std::unique_ptr<Sampler> make_sampler(const std::string& name, uint64_t seed);

}  // namespace nkr
