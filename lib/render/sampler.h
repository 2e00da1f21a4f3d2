// The sampler interface every sampling decision of the renderer goes through: hemisphere directions,
// light-sample positions and the lens. A sampler is told which pixel sample it serves (sample i of N),
// then hands out points of the unit square (next2) and of [0, 1) (next1); the warps onto disk, hemisphere
// and cone live in warp.h and all pass through the concentric disk, so a sampler that is designed on the
// disk (capitulum) returns the square point whose concentric image is its disk point.
//
// Dimensions: every call to next2 or next1 opens a new dimension (pixel position, lens, then per bounce:
// light choice, light position, BSDF direction, BSDF choice, Russian roulette). Each 2D dimension gets its
// own N-point set, randomised per pixel and per dimension, and the index i is randomly permuted per
// dimension ("padding", Kollig & Keller 2002) so that dimensions are not correlated with each other. This
// holds for any N and any depth. 1D dimensions are jittered-stratified and padded the same way. Past the
// first bounce (SamplerOptions::structured_*), dimensions come from independent PCG32 numbers: measured
// on the built-in box and scratched_metals.json (README), structuring the second and third bounces too
// lowered the RMSE by 3% at most, for 5-10% more render time.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcg.h"
#include "vecmath.h"  // P2

namespace nkr {

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Start sample `index` of `count` for pixel (px, py); every later call depends only on these and the seed.
  virtual void start(int px, int py, int index, int count) = 0;
  // Inline, not virtual: a structured sampler serves a pixel's numbers from tables it made for the pixel
  // (this sample's entry of dimension d at table[d · stride]), and a virtual call would cost more than the
  // load. Past the tables (a dimension not made yet, or not structured) the sampler's own next*_slow.
  float next1() { return dim1_ < ready1_ ? table1_[dim1_++ * stride_] : next1_slow(); }
  P2 next2() { return dim2_ < ready2_ ? table2_[dim2_++ * stride_] : next2_slow(); }

 protected:
  virtual float next1_slow() = 0;
  virtual P2 next2_slow() = 0;
  const float* table1_ = nullptr;
  const P2* table2_ = nullptr;
  uint32_t dim1_ = 0, dim2_ = 0, ready1_ = 0, ready2_ = 0, stride_ = 0;
};

// Independent uniform random numbers from PCG32, one stream per pixel sample: the baseline.
class RandomSampler final : public Sampler {
 public:
  explicit RandomSampler(uint64_t seed) : seed_(seed) {}
  void start(int px, int py, int index, int) override {
    rng_ = Pcg32(mix64(seed_ ^ mix64((static_cast<uint64_t>(py) << 32) | static_cast<uint32_t>(px))),
                 static_cast<uint64_t>(index));
  }

 protected:
  float next1_slow() override { return rng_.uniform(); }
  P2 next2_slow() override { return {rng_.uniform(), rng_.uniform()}; }

 private:
  uint64_t seed_;
  Pcg32 rng_{0, 0};
};

// How the capitulum is randomised per pixel and dimension.
enum class CapitulumRandomisation {
  rotate_jitter,  // random rotation about the axis + each point's radius jittered within its own ring (default)
  rotate,         // random rotation only: points at radius sqrt((i + ½)/N)
  offset,         // a shared random index offset: the spiral shifted by o points, its radius wrapped mod N (a seam)
  none,           // the bare spiral: the same points in every pixel (shows the aliasing randomisation prevents)
};

// By name: "rotate-jitter", "rotate", "offset", "none"; parse throws std::invalid_argument naming them.
const char* capitulum_randomisation_name(CapitulumRandomisation r);
const std::vector<std::string>& capitulum_randomisation_names();
CapitulumRandomisation parse_capitulum_randomisation(const std::string& name);

// The order a capitulum set is visited in: natural (i = 0 ... N−1, inside out) or bit-reversed, whose
// prefixes spread over the whole disk.
enum class VisitOrder { natural, bit_reversed };

struct SamplerOptions {
  CapitulumRandomisation capitulum = CapitulumRandomisation::rotate_jitter;
  VisitOrder order = VisitOrder::natural;
  bool pad = true;  // permute the index per dimension (off only for studying one dimension's set)
  // How many dimensions come from the sampler's own sets; later ones (deeper bounces) come from PCG32.
  // The defaults cover the pixel, the lens and the first bounce (2D: light position and BSDF direction;
  // 1D: light choice, BSDF choice, Russian roulette); each bounce adds 2 and 3. Unlimited: ~0u.
  uint32_t structured_2d = 4, structured_1d = 3;
  // Up to this N a pixel's sets are made once per pixel and dimension into tables (N × 8 bytes each);
  // above it each point is computed per call. Same distribution either way; 0 forces the per-call path.
  uint32_t max_table = 1u << 16;
};

// The samplers by name: random, stratified, sobol, halton, capitulum, capitulum-sobol (the path tracer's
// square dimensions from Sobol, its disk and hemisphere ones from the capitulum). Throws std::invalid_argument
// listing the known names.
std::unique_ptr<Sampler> make_sampler(const std::string& name, uint64_t seed, const SamplerOptions& options = {});
const std::vector<std::string>& sampler_names();

// Building blocks, exposed for tests and benchmarks.
constexpr float kGoldenAngle = 2.39996322972865332f;            // π (3 − √5) rad, ≈ 137.5°
P2 disk_to_square(P2 d);                                        // inverse of the concentric map (Shirley & Chiu 1997)
uint32_t permute_index(uint32_t i, uint32_t n, uint32_t seed);  // a random permutation of [0, n) (Kensler 2013)

}  // namespace nkr
