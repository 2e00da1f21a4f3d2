#include "sampler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace nkr {

namespace {
constexpr double kGoldenTurns = 0.38196601125010515;  // the golden angle in turns, (3 − √5)/2
float capitulum_radius2(uint32_t i, uint32_t n, float jitter) {
  return (static_cast<float>(i) + jitter) / static_cast<float>(n);
}
}  // namespace

namespace {
// The inverse of the concentric map from polar coordinates, angle in turns: no trigonometry. The square's
// four regions by angle (from −1/8 turn: right, top, left, bottom) are the right one, (r, f r) with f the
// position along its edge in [−1, 1), turned by a quarter per region.
inline P2 disk_to_square_polar(float r, float turns) {
  static constexpr float kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
  const float t = turns + 0.125f - static_cast<float>(turns >= 0.875f);  // shift so the right region starts at 0
  const int region = std::min(3, static_cast<int>(t * 4));
  const float f = (t - 0.25f * static_cast<float>(region)) * 8 - 1;
  const float c = kCos[region], s = kSin[region], a = c * r - s * f * r, b = s * r + c * f * r;
  return {std::min(0.5f * (a + 1), 0x1.fffffep-1f), std::min(0.5f * (b + 1), 0x1.fffffep-1f)};  // r ≤ 1: a, b ≥ −1
}
}  // namespace

P2 disk_to_square(P2 d) {
  float turns = std::atan2(d.y, d.x) * (0.5f / 3.14159265358979f);
  if (turns < 0) turns += 1;
  return disk_to_square_polar(std::min(std::sqrt(d.x * d.x + d.y * d.y), 1.0f), turns);
}

uint32_t permute_index(uint32_t i, uint32_t l, uint32_t p) {
  // Kensler, "Correlated Multi-Jittered Sampling" (Pixar 2013): a hash bijection on the next power of two,
  // cycle-walked into [0, l).
  if (l <= 1) return 0;
  uint32_t w = l - 1;
  w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
  do {
    i ^= p;
    i *= 0xe170893d;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3f;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1 | p >> 27;
    i *= 0x6935fa69;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3;
    i ^= (i & w) >> 2;
    i *= 0xc860a3df;
    i &= w;
    i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

namespace {

uint32_t reverse_bits(uint32_t x) {
  x = (x << 16) | (x >> 16);
  x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
  x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
  x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
  return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

float to_unit(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

// Burley, "Practical Hash-based Owen Scrambling" (JCGT 9(4), 2020): the Laine-Karras permutation, a
// nested scramble of bit-reversed values (each bit flipped by a hash of the bits below it).
uint32_t laine_karras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) { return reverse_bits(laine_karras(reverse_bits(x), seed)); }

// Sobol's second dimension (direction numbers v_k = v_{k−1} ^ v_{k−1} >> 1 from v_0 = 2^31), bit-reversed:
// the same recurrence mirrored.
uint32_t sobol_dim1_reversed(uint32_t i) {
  uint32_t r = 0;
  for (uint32_t v = 1; i; i >>= 1, v ^= v << 1)
    if (i & 1) r ^= v;
  return r;
}

float radical_inverse(uint32_t base, uint32_t i) {
  double inv = 1.0 / base, f = inv, r = 0;
  for (; i; i /= base, f *= inv) r += f * (i % base);
  return static_cast<float>(std::min(r, 1.0 - 0x1p-53));
}

// The two dimensions' scramble seeds from the sampler's seed s.
uint32_t sobol_seed0(uint64_t s) { return static_cast<uint32_t>(s >> 32); }
uint32_t sobol_seed1(uint64_t s) { return static_cast<uint32_t>(mix64(s)); }

// Owen-scrambled Sobol (0, 2) point j, given its second dimension d1 = sobol_dim1_reversed(j). owen_scramble(x) is
// reverse(laine_karras(reverse(x))); the two dimensions are built reversed already (reverse(van der Corput(j)) =
// j), which saves four of six bit reversals.
P2 sobol_point(uint32_t j, uint32_t d1, uint32_t seed0, uint32_t seed1) {
  return {to_unit(reverse_bits(laine_karras(j, seed0))), to_unit(reverse_bits(laine_karras(d1, seed1)))};
}
// Point i with its index scrambled too (the per-call path), and the first N points in order (the tables: a
// prefix of a (0, 2)-sequence, which the shuffle pads).
P2 sobol_point_shuffled(uint32_t i, uint64_t s) {
  const uint32_t j = owen_scramble(i, static_cast<uint32_t>(s));
  return sobol_point(j, sobol_dim1_reversed(j), sobol_seed0(s), sobol_seed1(s));
}

// Prefix XORs of the second dimension's direction numbers (bit-reversed): kSobolSteps[m] = v_0 ^ ... ^ v_m.
constexpr std::array<uint32_t, 32> sobol_steps() {
  std::array<uint32_t, 32> p{};
  uint32_t v = 1, acc = 0;
  for (int m = 0; m < 32; ++m, v ^= v << 1) p[m] = acc ^= v;
  return p;
}
constexpr std::array<uint32_t, 32> kSobolSteps = sobol_steps();

// The first N points in index order. Going from index i − 1 to i flips bits 0 ... ctz(i), so the second
// dimension changes by the XOR of those bits' direction numbers: one table read per point instead of a loop
// over the bits of i (sobol_dim1_reversed).
void sobol_fill(P2* out, uint32_t n, uint64_t s) {
  const uint32_t s0 = sobol_seed0(s), s1 = sobol_seed1(s);
  uint32_t d1 = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (i > 0) d1 ^= kSobolSteps[__builtin_ctz(i)];
    out[i] = sobol_point(i, d1, s0, s1);
  }
}

}  // namespace

namespace {

// The shared machinery: per-pixel, per-dimension seeds and index padding. Subclasses give the N-point set.
//
// The renderer asks for a pixel's samples one after another, so a dimension's whole N-point set is made
// once per pixel, the first time a sample reaches that dimension, already shuffled (the padding), and each
// later call is one table read. Making the set in order lets it come from a cheap sequential generator
// (one PCG32 step per jitter, the golden angle added rather than multiplied), and a Fisher-Yates shuffle
// is a uniformly random permutation for a third of the Kensler hash's cost. Above max_table points the
// tables would take too much memory: the points are then computed per call, index permuted by the hash.
class PaddedSampler : public Sampler {
 public:
  PaddedSampler(uint64_t seed, SamplerOptions o) : opt_(o), seed_(seed) {}

 protected:
  void start_sample(int px, int py, int index, int count) override {
    if (px != px_ || py != py_ || static_cast<uint32_t>(count) != n_) {  // a new pixel: its tables are made on demand
      px_ = px, py_ = py, n_ = static_cast<uint32_t>(count);
      std::fill(built1_.begin(), built1_.end(), 0), std::fill(built2_.begin(), built2_.end(), 0);
      pixel_ =
          mix64(seed_ ^ mix64((static_cast<uint64_t>(static_cast<uint32_t>(py)) << 32) | static_cast<uint32_t>(px)));
    }
    index_ = static_cast<uint32_t>(index), stride_ = n_;
    point_tables();
    tail_ = Pcg32(pixel_, index_);
  }
  float slow1(uint32_t d) override {
    if (d >= opt_.structured_1d || d >= SampleLayout::kUnstructured) return tail_.uniform();
    if (n_ <= opt_.max_table) {  // the first sample to reach this dimension in this pixel makes its table
      build1(d);
      point_tables();
      return table1_[d * stride_];
    }
    const uint64_t s = seed1(d);
    const uint32_t i = opt_.pad ? permute_index(index_, n_, static_cast<uint32_t>(s)) : index_;
    return (static_cast<float>(i) + uniform(s, i)) / static_cast<float>(n_) * 0x1.fffffep-1f;  // jittered strata
  }
  P2 slow2(uint32_t d, Shape shape) override {
    if (d >= opt_.structured_2d || d >= SampleLayout::kUnstructured) return {tail_.uniform(), tail_.uniform()};
    if (shape == Shape::none) shape = d % 2 == 0 ? Shape::square : Shape::disk;  // untagged: the path tracer's
    if (n_ <= opt_.max_table) {
      build2(d, shape);
      point_tables();
      return table2_[d * stride_];
    }
    const uint64_t s = seed2(d);
    const uint32_t i = opt_.pad ? permute_index(index_, n_, static_cast<uint32_t>(s >> 32)) : index_;
    return point(i, n_, s, shape);
  }

  // Point i of a 2D dimension's N-point set for a domain of this shape, its randomisation drawn from seed s.
  virtual P2 point(uint32_t i, uint32_t n, uint64_t s, Shape shape) const = 0;
  // The whole set in index order; `rng` may replace the per-point hashes (same distribution, cheaper).
  virtual void fill(P2* out, uint32_t n, uint64_t s, Shape shape, Pcg32&) const {
    for (uint32_t i = 0; i < n; ++i) out[i] = point(i, n, s, shape);
  }
  static float uniform(uint64_t s, uint64_t k) {
    return to_unit(static_cast<uint32_t>(mix64(s ^ mix64(k + 0x9e3779b97f4a7c15ull))));
  }
  SamplerOptions opt_;

 private:
  // Point the inline at1/at2 at this sample's entries of the tables made so far (tables may move).
  void point_tables() {
    const bool tabled = n_ <= opt_.max_table;
    ready1_ = built1_.data(), ready2_ = built2_.data();
    ready1_count_ = tabled ? static_cast<uint32_t>(built1_.size()) : 0,
    ready2_count_ = tabled ? static_cast<uint32_t>(built2_.size()) : 0;
    table1_ = table1v_.data() + index_, table2_ = table2v_.data() + index_;
  }
  uint64_t seed1(uint32_t d) const { return mix64(pixel_ ^ (0x1000000ull + d)); }
  uint64_t seed2(uint32_t d) const { return mix64(pixel_ ^ d); }
  // Dimension d's table, [d][sample]: the set in index order, then shuffled.
  template <class T>
  T* table_row(std::vector<T>& table, std::vector<uint8_t>& built, uint32_t d) {
    if (table.size() < static_cast<size_t>(d + 1) * n_) table.resize(static_cast<size_t>(d + 1) * n_);
    if (built.size() < d + 1) built.resize(d + 1, 0);
    built[d] = 1;
    return &table[static_cast<size_t>(d) * n_];
  }
  void build1(uint32_t d) {
    float* out = table_row(table1v_, built1_, d);
    Pcg32 rng(seed1(d), d);
    const float scale = 0x1.fffffep-1f / static_cast<float>(n_);
    for (uint32_t i = 0; i < n_; ++i)
      out[i] = std::min((static_cast<float>(i) + rng.uniform()) * scale, 0x1.fffffep-1f);  // jittered strata
    if (opt_.pad) shuffle(out, n_, rng);
  }
  void build2(uint32_t d, Shape shape) {
    P2* out = table_row(table2v_, built2_, d);
    const uint64_t s = seed2(d);
    Pcg32 rng(s, d);
    fill(out, n_, s, shape, rng);
    if (opt_.pad) shuffle(out, n_, rng);
  }
  template <class T>
  static void shuffle(T* a, uint32_t n, Pcg32& rng) {  // Fisher-Yates; the bound by multiply-shift (bias < n / 2³²)
    for (uint32_t k = n; k > 1; --k) std::swap(a[k - 1], a[(static_cast<uint64_t>(rng.next()) * k) >> 32]);
  }

  uint64_t seed_, pixel_ = 0;
  int px_ = -1, py_ = -1;
  uint32_t index_ = 0, n_ = 0;
  std::vector<float> table1v_;  // [dimension][sample]
  std::vector<P2> table2v_;
  std::vector<uint8_t> built1_, built2_;  // [dimension]: made for this pixel
  Pcg32 tail_{0, 0};                      // the dimensions past the structured ones
};

// √N × √N jittered strata (the nearest factorisation a × b of N, a ≤ b, for other N).
class StratifiedSampler final : public PaddedSampler {
 public:
  using PaddedSampler::PaddedSampler;

 private:
  P2 point(uint32_t i, uint32_t n, uint64_t s, Shape) const override {
    uint32_t a = static_cast<uint32_t>(std::sqrt(static_cast<double>(n)));
    while (n % a) --a;
    const uint32_t b = n / a;
    return {(static_cast<float>(i % a) + uniform(s, 2 * i)) / static_cast<float>(a) * 0x1.fffffep-1f,
            (static_cast<float>(i / a) + uniform(s, 2 * i + 1)) / static_cast<float>(b) * 0x1.fffffep-1f};
  }
};

// Owen-scrambled Sobol (0, 2)-sequence, index shuffled, each coordinate scrambled by its own hash (Burley 2020).
class SobolSampler final : public PaddedSampler {
 public:
  using PaddedSampler::PaddedSampler;

 private:
  P2 point(uint32_t i, uint32_t, uint64_t s, Shape) const override { return sobol_point_shuffled(i, s); }
  void fill(P2* out, uint32_t n, uint64_t s, Shape, Pcg32&) const override { sobol_fill(out, n, s); }
};

// Halton (2, 3) with a random Cranley-Patterson shift (toroidal).
class HaltonSampler final : public PaddedSampler {
 public:
  using PaddedSampler::PaddedSampler;

 private:
  P2 point(uint32_t i, uint32_t, uint64_t s, Shape) const override {
    float x = radical_inverse(2, i) + uniform(s, 0), y = radical_inverse(3, i) + uniform(s, 1);
    x -= std::floor(x), y -= std::floor(y);
    return {std::min(x, 0x1.fffffep-1f), std::min(y, 0x1.fffffep-1f)};
  }
};

// Capitulum: the sunflower (Vogel 1979) spiral on the disk, point i of N at radius √((i + ½)/N) and angle
// i times the golden angle, randomised per pixel and dimension (see CapitulumRandomisation).
//
// With `sobol_squares` (the sampler "capitulum-sobol"), the 2D dimensions used on a square (Shape::square:
// the pixel, light positions) come from Sobol's (0, 2)-sequence instead, and the capitulum keeps the disk
// and hemisphere ones (the lens, BSDF and emission directions).
class CapitulumSampler final : public PaddedSampler {
 public:
  CapitulumSampler(uint64_t seed, SamplerOptions o, bool sobol_squares)
      : PaddedSampler(seed, o), sobol_squares_(sobol_squares) {}

 private:
  bool sobol_square(Shape shape) const { return sobol_squares_ && shape == Shape::square; }
  P2 point(uint32_t i, uint32_t n, uint64_t s, Shape shape) const override {
    if (sobol_square(shape)) return sobol_point_shuffled(i, s);
    if (opt_.order == VisitOrder::bit_reversed) i = bit_reversed_order(i, n);
    float jitter = 0.5f, rotation = 0;  // rotation in turns
    uint32_t k = i;                     // the spiral index that sets the angle
    switch (opt_.capitulum) {
      case CapitulumRandomisation::rotate_jitter:
        jitter = uniform(s, i), rotation = uniform(s, ~0ull);
        break;
      case CapitulumRandomisation::rotate:
        rotation = uniform(s, ~0ull);
        break;
      case CapitulumRandomisation::offset:
        // The spiral shifted along itself by o points and wrapped: the radius wraps back to the centre, the
        // angle keeps turning, so the wrapped points sit N golden angles off their neighbours (a seam).
        k = i + static_cast<uint32_t>(uniform(s, ~1ull) * static_cast<float>(n));
        i = k % n;
        break;
      case CapitulumRandomisation::none:
        break;
    }
    // The angle in turns, k (3 − √5)/2 + rotation, reduced in double: float would lose the fraction for large k.
    double turns = static_cast<double>(k) * kGoldenTurns + rotation;
    turns -= std::floor(turns);
    return disk_to_square_polar(std::sqrt(capitulum_radius2(i, n, jitter)), static_cast<float>(turns));
  }

  // The default randomisation in natural order, the whole set at once: the angle advances by the golden
  // angle per point (in double, so it drifts by under 1e-11 turns over 65536 points), the jitter is one
  // PCG32 step. Point i is the same random variable as point(i, n, s) gives.
  void fill(P2* out, uint32_t n, uint64_t s, Shape shape, Pcg32& rng) const override {
    if (sobol_square(shape)) return sobol_fill(out, n, s);
    if (opt_.order != VisitOrder::natural || opt_.capitulum == CapitulumRandomisation::offset)
      return PaddedSampler::fill(out, n, s, shape, rng);
    const bool jitter = opt_.capitulum == CapitulumRandomisation::rotate_jitter;
    double turns = opt_.capitulum == CapitulumRandomisation::none ? 0.0 : uniform(s, ~0ull);
    const float inv_n = 1 / static_cast<float>(n);
    for (uint32_t i = 0; i < n; ++i, turns += kGoldenTurns) {
      turns -= static_cast<double>(turns >= 1);  // no branch: the wrap comes 38% of the time, unpredictably
      const float r2 =
          std::min((static_cast<float>(i) + (jitter ? rng.uniform() : 0.5f)) * inv_n, 1.0f);  // capitulum_radius2
      out[i] = disk_to_square_polar(std::sqrt(r2), static_cast<float>(turns));
    }
  }

  // Visit k of N goes to the point whose index is k bit-reversed within the next power of two, skipping
  // indices ≥ N: prefixes of any length stay spread over the whole disk.
  static uint32_t bit_reversed_order(uint32_t k, uint32_t n) {
    uint32_t bits = 0;
    while ((1u << bits) < n) ++bits;
    if (bits == 0) return 0;
    // The k-th value below n in bit-reversed counting order.
    for (uint32_t c = 0, seen = 0;; ++c) {
      const uint32_t v = reverse_bits(c) >> (32 - bits);
      if (v < n && seen++ == k) return v;
    }
  }

  bool sobol_squares_;
};

}  // namespace

const char* capitulum_randomisation_name(CapitulumRandomisation r) {
  switch (r) {
    case CapitulumRandomisation::rotate:
      return "rotate";
    case CapitulumRandomisation::offset:
      return "offset";
    case CapitulumRandomisation::none:
      return "none";
    default:
      return "rotate-jitter";
  }
}

const std::vector<std::string>& capitulum_randomisation_names() {
  static const std::vector<std::string> names{"rotate-jitter", "rotate", "offset", "none"};
  return names;
}

CapitulumRandomisation parse_capitulum_randomisation(const std::string& name) {
  for (auto r : {CapitulumRandomisation::rotate_jitter, CapitulumRandomisation::rotate, CapitulumRandomisation::offset,
                 CapitulumRandomisation::none})
    if (name == capitulum_randomisation_name(r)) return r;
  throw std::invalid_argument("unknown capitulum randomisation '" + name +
                              "': expected rotate-jitter, rotate, offset or none");
}

const SampleLayout& SampleLayout::path_tracer() {
  static const SampleLayout layout = [] {
    SampleLayout l;
    l[Dim::pixel] = {0, 0}, l[Dim::lens] = {1, 0}, l[Dim::light_point] = {2, 2}, l[Dim::bsdf_dir] = {3, 2};
    l[Dim::light_pick] = {0, 3}, l[Dim::bsdf_pick] = {1, 3}, l[Dim::roulette] = {2, 3};
    return l;
  }();
  return layout;
}

SampleLayout with_wavelength(SampleLayout l) {
  for (size_t d = 0; d < kDimCount; ++d)
    if (shape_of(static_cast<Dim>(d)) == Shape::none && l.slots[d].offset < SampleLayout::kUnstructured)
      ++l.slots[d].offset;
  l[Dim::wavelength] = {0, 0};
  return l;
}

SamplerOptions with_wavelength(SamplerOptions o) {
  if (o.structured_1d < ~0u) ++o.structured_1d;
  return o;
}

const std::vector<std::string>& sampler_names() {
  static const std::vector<std::string> names{"random", "stratified", "sobol",
                                              "halton", "capitulum",  "capitulum-sobol"};
  return names;
}

std::unique_ptr<Sampler> make_sampler(const std::string& name, uint64_t seed, const SamplerOptions& o) {
  if (name == "random") return std::make_unique<RandomSampler>(seed);
  if (name == "stratified") return std::make_unique<StratifiedSampler>(seed, o);
  if (name == "sobol") return std::make_unique<SobolSampler>(seed, o);
  if (name == "halton") return std::make_unique<HaltonSampler>(seed, o);
  if (name == "capitulum") return std::make_unique<CapitulumSampler>(seed, o, false);
  if (name == "capitulum-sobol") return std::make_unique<CapitulumSampler>(seed, o, true);
  throw std::invalid_argument("unknown sampler '" + name +
                              "': expected random, stratified, sobol, halton, capitulum or capitulum-sobol");
}

}  // namespace nkr
