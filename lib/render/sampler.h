// The sampler interface every sampling decision of the renderer goes through: hemisphere directions,
// light-sample positions and the lens. A sampler is told which pixel sample it serves (sample i of N),
// then hands out points of the unit square (get2d) and of [0, 1) (get1d); the warps onto disk, hemisphere
// and cone live in warp.h and all pass through the concentric disk, so a sampler that is designed on the
// disk (capitulum) returns the square point whose concentric image is its disk point.
//
// Dimensions: an integrator draws every number by tag (Dim: pixel, lens, light choice, BSDF direction,
// roulette, ...), and its SampleLayout says which dimension of the sampler the k-th draw of a tag within a
// pixel sample is, so each integrator has its own layout (pbrt-v4's Get1D/Get2D likewise leave it to the
// integrator) and a new kind of number (a wavelength) can be given a dimension of its own without moving the
// others. A tag's shape tells a structured sampler what the point is for: capitulum-sobol takes squares from
// Sobol, disks and hemispheres from the capitulum. Each 2D dimension gets its own N-point set, randomised per
// pixel and per dimension, and the index i is randomly permuted per dimension ("padding", Kollig & Keller
// 2002) so that dimensions are not correlated with each other. This holds for any N and any depth. 1D
// dimensions are jittered-stratified and padded the same way. Past the first few dimensions
// (SamplerOptions::structured_*), numbers come from independent PCG32 numbers in the order they are drawn:
// measured on the built-in box and scratched_metals.json (docs/studies/samplers.md), structuring the second and third
// bounces too lowered the RMSE by 3% at most, for 5-10% more render time. next1 and next2 draw untagged dimensions 0,
// 1, 2, ... in turn (for studies of the point sets).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcg.h"
#include "vecmath.h"  // P2

namespace nkr {

// What a sample dimension is for, and the shape of the domain its point is warped onto.
enum class Dim : uint8_t {
  pixel,           // 2D, square: the position in the pixel
  lens,            // 2D, disk: the camera ray's lens point
  light_pick,      // 1D: next-event estimation's choice of a light
  light_point,     // 2D, square: next-event estimation's point (or direction) on that light
  bsdf_dir,        // 2D, hemisphere: a camera path's BSDF direction
  bsdf_pick,       // 1D: its lobe choice
  roulette,        // 1D: its Russian roulette
  emit_pick,       // 1D: a light subpath's light
  emit_point,      // 2D, square: its point on the light
  emit_dir,        // 2D, hemisphere: its direction
  light_bsdf_dir,  // 2D, hemisphere: a light subpath's BSDF direction
  light_bsdf_pick,
  light_roulette,
  lens_point,  // 2D, disk: light tracing's point on the lens
  wavelength,  // 1D: spectral transport's hero wavelength (drawn only there)
  count
};
constexpr size_t kDimCount = static_cast<size_t>(Dim::count);
enum class Shape : uint8_t { none, square, disk };  // disk: also the hemispheres, warped through the disk (warp.h)
constexpr Shape shape_of(Dim d) {
  switch (d) {
    case Dim::pixel:
    case Dim::light_point:
    case Dim::emit_point:
      return Shape::square;
    case Dim::lens:
    case Dim::bsdf_dir:
    case Dim::emit_dir:
    case Dim::light_bsdf_dir:
    case Dim::lens_point:
      return Shape::disk;
    default:
      return Shape::none;  // 1D
  }
}

// Which sampler dimension each draw is: the k-th draw of tag d in a pixel sample is 1D or 2D dimension
// offset + k · stride (in the tag's own space, 1D or 2D). Tags an integrator does not lay out are drawn past
// every structured dimension (kUnstructured), from PCG32.
struct SampleLayout {
  struct Slot {
    uint32_t offset = kUnstructured, stride = 0;
  };
  static constexpr uint32_t kUnstructured = 1u << 30;
  std::array<Slot, kDimCount> slots{};
  Slot& operator[](Dim d) { return slots[static_cast<size_t>(d)]; }
  uint32_t index(Dim d, uint32_t k) const {
    const Slot& s = slots[static_cast<size_t>(d)];
    return s.offset + s.stride * k;
  }
  // The path tracer's: 2D pixel, lens, then per bounce light point and BSDF direction; 1D per bounce light
  // choice, BSDF choice and roulette. Every sampler starts with it.
  static const SampleLayout& path_tracer();
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Start sample `index` of `count` for pixel (px, py); every later call depends only on these and the seed.
  void start(int px, int py, int index, int count) {
    counts_.fill(0), seq1_ = seq2_ = 0;
    start_sample(px, py, index, count);
  }
  void set_layout(const SampleLayout& layout) { layout_ = &layout; }  // kept by reference
  float get1d(Dim d) { return at1(layout_->index(d, counts_[static_cast<size_t>(d)]++)); }
  P2 get2d(Dim d) { return at2(layout_->index(d, counts_[static_cast<size_t>(d)]++), shape_of(d)); }
  float next1() { return at1(seq1_++); }
  P2 next2() { return at2(seq2_++, Shape::none); }

 protected:
  virtual void start_sample(int px, int py, int index, int count) = 0;
  // Inline, not virtual: a structured sampler serves a pixel's numbers from tables it made for the pixel
  // (this sample's entry of dimension d at table[d · stride]), and a virtual call would cost more than the
  // load. Past the tables (a dimension not made yet, or not structured) the sampler's own slow*.
  float at1(uint32_t d) { return d < ready1_count_ && ready1_[d] ? table1_[d * stride_] : slow1(d); }
  P2 at2(uint32_t d, Shape s) { return d < ready2_count_ && ready2_[d] ? table2_[d * stride_] : slow2(d, s); }
  virtual float slow1(uint32_t d) = 0;
  virtual P2 slow2(uint32_t d, Shape s) = 0;  // Shape::none: untagged (next2)
  const float* table1_ = nullptr;
  const P2* table2_ = nullptr;
  const uint8_t *ready1_ = nullptr, *ready2_ = nullptr;  // per dimension: its table is made
  uint32_t ready1_count_ = 0, ready2_count_ = 0, stride_ = 0;

 private:
  const SampleLayout* layout_ = &SampleLayout::path_tracer();
  std::array<uint32_t, kDimCount> counts_{};
  uint32_t seq1_ = 0, seq2_ = 0;
};

// Independent uniform random numbers from PCG32, one stream per pixel sample: the baseline.
class RandomSampler final : public Sampler {
 public:
  explicit RandomSampler(uint64_t seed) : seed_(seed) {}
  void start_sample(int px, int py, int index, int) override {
    rng_ = Pcg32(mix64(seed_ ^ mix64((static_cast<uint64_t>(py) << 32) | static_cast<uint32_t>(px))),
                 static_cast<uint64_t>(index));
  }

 protected:
  float slow1(uint32_t) override { return rng_.uniform(); }
  P2 slow2(uint32_t, Shape) override { return {rng_.uniform(), rng_.uniform()}; }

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
  // In the path tracer's layout (and BDPT's camera side) the defaults cover the pixel, the lens and the first
  // bounce (2D: light position and BSDF direction; 1D: light choice, BSDF choice, Russian roulette); each
  // bounce adds 2 and 3. Unlimited: ~0u.
  uint32_t structured_2d = 4, structured_1d = 3;
  // Up to this N a pixel's sets are made once per pixel and dimension into tables (N × 8 bytes each);
  // above it each point is computed per call. Same distribution either way; 0 forces the per-call path.
  uint32_t max_table = 1u << 16;
};

// A layout for spectral transport: Dim::wavelength first among the 1D dimensions, every other structured 1D
// dimension one later (the sampler then structures one 1D dimension more: with_wavelength(options)), so
// that RGB transport's layouts, and its images, stay as they are.
SampleLayout with_wavelength(SampleLayout layout);
SamplerOptions with_wavelength(SamplerOptions options);

// The samplers by name: random, stratified, sobol, halton, capitulum, capitulum-sobol (square dimensions from
// Sobol, disk and hemisphere ones from the capitulum; untagged ones, next2, alternately: even ones square, as
// the path tracer's layout has them). Throws std::invalid_argument
// listing the known names.
std::unique_ptr<Sampler> make_sampler(const std::string& name, uint64_t seed, const SamplerOptions& options = {});
const std::vector<std::string>& sampler_names();

// Building blocks, exposed for tests and benchmarks.
constexpr float kGoldenAngle = 2.39996322972865332f;            // π (3 − √5) rad, ≈ 137.5°
P2 disk_to_square(P2 d);                                        // inverse of the concentric map (Shirley & Chiu 1997)
uint32_t permute_index(uint32_t i, uint32_t n, uint32_t seed);  // a random permutation of [0, n) (Kensler 2013)

}  // namespace nkr
