#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../tools/sampler_comparison.h"
#include "bdpt.h"
#include "image_compare.h"
#include "metal_library.h"
#include "renderer.h"
#include "sampler.h"
#include "scene.h"
#include "warp.h"

namespace nkr {
namespace {

std::vector<P2> point_set(const std::string& name, int n, int pixel, SamplerOptions o = {}, uint64_t seed = 7) {
  auto s = make_sampler(name, seed, o);
  std::vector<P2> pts;
  for (int i = 0; i < n; ++i) {
    s->start(pixel, 0, i, n);
    pts.push_back(s->next2());
  }
  return pts;
}

TEST(Sampler, EveryPointSetLiesOnTheUnitHemisphere) {
  for (const auto& name : sampler_names())
    for (int n : {1, 2, 7, 16, 50, 97, 1024}) {
      for (const P2& u : point_set(name, n, 3)) {
        ASSERT_GE(u.x, 0.0f) << name;
        ASSERT_LT(u.x, 1.0f) << name;
        ASSERT_GE(u.y, 0.0f) << name;
        ASSERT_LT(u.y, 1.0f) << name;
        for (V3 w : {square_to_cosine_hemisphere(u), square_to_uniform_hemisphere(u)}) {
          ASSERT_NEAR(length(w), 1.0f, 1e-5f) << name << " N=" << n;
          ASSERT_GE(w.z, 0.0f) << name << " N=" << n;
        }
      }
    }
}

// capitulum-sobol takes the path tracer's even 2D dimensions (pixel, light positions) from Sobol and the odd
// ones (lens, BSDF directions) from the capitulum: with the same seed each dimension is exactly one of theirs.
TEST(Sampler, CapitulumSobolIsSobolOnEvenAndCapitulumOnOddDimensions) {
  const int n = 50;
  auto hybrid = make_sampler("capitulum-sobol", 7), sobol = make_sampler("sobol", 7),
       cap = make_sampler("capitulum", 7);
  int same_as_sobol = 0, same_as_cap = 0;
  for (int i = 0; i < n; ++i) {
    for (auto* s : {hybrid.get(), sobol.get(), cap.get()}) s->start(5, 2, i, n);
    for (int d = 0; d < 4; ++d) {
      const P2 h = hybrid->next2(), so = sobol->next2(), c = cap->next2();
      const bool as_sobol = h.x == so.x && h.y == so.y, as_cap = h.x == c.x && h.y == c.y;
      EXPECT_TRUE(d % 2 == 0 ? as_sobol : as_cap) << "sample " << i << " dimension " << d;
      same_as_sobol += as_sobol, same_as_cap += as_cap;
    }
  }
  EXPECT_EQ(same_as_sobol, 2 * n);  // and never the other one by accident
  EXPECT_EQ(same_as_cap, 2 * n);
}

// Under BDPT's layout, with every dimension structured, capitulum-sobol gives each tag Sobol's or the
// capitulum's set by its shape: Sobol on the squares (pixel, light points, emission points), the capitulum on
// the lens and on every hemisphere, the light subpath's included.
TEST(Sampler, CapitulumSobolUnderBdptIsSobolOnSquaresAndCapitulumOnDisksAndHemispheres) {
  SamplerOptions o;
  o.structured_2d = o.structured_1d = ~0u;
  const SampleLayout layout = bdpt_layout(IntegratorSettings{});
  auto hybrid = make_sampler("capitulum-sobol", 7, o), sobol = make_sampler("sobol", 7, o),
       cap = make_sampler("capitulum", 7, o);
  const Dim tags[] = {Dim::pixel,      Dim::lens,     Dim::bsdf_dir,       Dim::light_point, Dim::bsdf_dir,
                      Dim::emit_point, Dim::emit_dir, Dim::light_bsdf_dir, Dim::lens_point,  Dim::light_point};
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    for (auto* s : {hybrid.get(), sobol.get(), cap.get()}) s->set_layout(layout), s->start(5, 2, i, n);
    for (Dim d : tags) {
      const P2 h = hybrid->get2d(d), so = sobol->get2d(d), c = cap->get2d(d);
      const bool as_sobol = h.x == so.x && h.y == so.y, as_cap = h.x == c.x && h.y == c.y;
      if (shape_of(d) == Shape::square)
        EXPECT_TRUE(as_sobol && !as_cap) << "sample " << i << " tag " << static_cast<int>(d);
      else
        EXPECT_TRUE(as_cap && !as_sobol) << "sample " << i << " tag " << static_cast<int>(d);
    }
  }
}

// A tag's numbers come from its own dimensions: under BDPT's layout the light subpath's first point is the
// same whatever the length of the camera subpath drawn before it (with sequential dimensions it shifted).
TEST(Sampler, ATagsNumbersDoNotDependOnHowManyOtherNumbersWereDrawn) {
  SamplerOptions o;
  o.structured_2d = o.structured_1d = ~0u;
  const SampleLayout layout = bdpt_layout(IntegratorSettings{});
  for (const char* name : {"stratified", "sobol", "halton", "capitulum", "capitulum-sobol"}) {
    auto a = make_sampler(name, 3, o), b = make_sampler(name, 3, o);
    a->set_layout(layout), b->set_layout(layout);
    std::set<float> seen;
    for (int i = 0; i < 16; ++i) {
      a->start(4, 5, i, 16), b->start(4, 5, i, 16);
      for (int k = 0; k <= i % 3; ++k) b->get2d(Dim::bsdf_dir), b->get1d(Dim::bsdf_pick), b->get1d(Dim::roulette);
      const P2 pa = a->get2d(Dim::emit_point), pb = b->get2d(Dim::emit_point);
      const float ua = a->get1d(Dim::emit_pick), ub = b->get1d(Dim::emit_pick);
      EXPECT_EQ(pa.x, pb.x) << name << " sample " << i;
      EXPECT_EQ(pa.y, pb.y) << name << " sample " << i;
      EXPECT_EQ(ua, ub) << name << " sample " << i;
      seen.insert(pa.x);
    }
    EXPECT_EQ(seen.size(), 16u) << name;  // 16 different points: one set, not one point repeated
  }
}

TEST(Sampler, ConcentricMapAndItsInverseRoundTrip) {
  for (int i = 0; i < 1000; ++i) {
    const float r = std::sqrt((i + 0.5f) / 1000), phi = i * kGoldenAngle;
    const P2 d{r * std::cos(phi), r * std::sin(phi)};
    const P2 back = square_to_disk(disk_to_square(d));
    ASSERT_NEAR(back.x, d.x, 2e-6f);
    ASSERT_NEAR(back.y, d.y, 2e-6f);
  }
}

TEST(Sampler, CapitulumIsTheVogelSpiral) {
  SamplerOptions bare;
  bare.capitulum = CapitulumRandomisation::none, bare.pad = false;
  const auto pts = point_set("capitulum", 50, 0, bare);
  for (int i = 0; i < 50; ++i) {
    const P2 d = square_to_disk(pts[i]);
    EXPECT_NEAR(d.x * d.x + d.y * d.y, (i + 0.5f) / 50, 1e-5f);  // radius √((i + ½)/N)
    const float phi = std::atan2(d.y, d.x), expected = std::remainder(i * kGoldenAngle, 2 * kPi);
    EXPECT_NEAR(std::remainder(phi - expected, 2 * kPi), 0.0f, 1e-4f) << i;  // angle i · 137.5°
  }
}

TEST(Sampler, PermutationIsABijectionForAnyN) {
  for (uint32_t n : {1u, 2u, 3u, 50u, 64u, 97u, 1000u}) {
    std::set<uint32_t> seen;
    for (uint32_t i = 0; i < n; ++i) seen.insert(permute_index(i, n, 12345));
    EXPECT_EQ(seen.size(), n);
    EXPECT_LT(*seen.rbegin(), n);
  }
}

TEST(Sampler, DeterministicPerSeedAndPixel) {
  for (const auto& name : sampler_names()) {
    const auto a = point_set(name, 16, 5), b = point_set(name, 16, 5), c = point_set(name, 16, 6),
               d = point_set(name, 16, 5, {}, 8);
    for (int i = 0; i < 16; ++i) {
      EXPECT_EQ(a[i].x, b[i].x) << name;
      EXPECT_EQ(a[i].y, b[i].y) << name;
    }
    int differ = 0;
    for (int i = 0; i < 16; ++i) differ += a[i].x != c[i].x, differ += a[i].x != d[i].x;
    EXPECT_GT(differ, 20) << name;
  }
}

// Cosine-weighted estimates, E[f] over p = cos θ / π, of integrands with closed forms.
struct Integrand {
  const char* name;
  double (*f)(V3);
  double exact;
};

double cap_light(V3 w) {  // a cap of half-angle 20° centred 40° from the normal: ∫ cos/π over it = sin²20° cos40°
  const V3 c{std::sin(40 * kPi / 180), 0, std::cos(40 * kPi / 180)};
  return dot(w, c) >= std::cos(20 * kPi / 180) ? 1.0 : 0.0;
}

const Integrand kIntegrands[] = {
    {"cos", [](V3 w) { return double(w.z); }, 2.0 / 3},
    {"cos2", [](V3 w) { return double(w.z) * w.z; }, 0.5},
    {"cap", cap_light, std::pow(std::sin(20 * M_PI / 180), 2) * std::cos(40 * M_PI / 180)},
};

double rmse(const std::string& sampler, const Integrand& g, int n, int trials, double* bias = nullptr,
            SamplerOptions o = {}) {
  double se = 0, sum = 0;
  for (int t = 0; t < trials; ++t) {
    double est = 0;
    for (const P2& u : point_set(sampler, n, t, o)) est += g.f(square_to_cosine_hemisphere(u));
    est /= n;
    se += (est - g.exact) * (est - g.exact), sum += est - g.exact;
  }
  if (bias) *bias = sum / trials;
  return std::sqrt(se / trials);
}

TEST(Sampler, CosineWeightedSetsIntegrateClosedFormsWithoutBias) {
  const int trials = 400;
  for (const auto& name : sampler_names())
    for (const Integrand& g : kIntegrands)
      for (int n : {16, 50}) {
        double bias;
        const double e = rmse(name, g, n, trials, &bias);
        // Unbiased: the mean error is within 4 standard errors of zero.
        EXPECT_LT(std::abs(bias), 4 * e / std::sqrt(trials) + 1e-7) << name << " " << g.name << " N=" << n;
        // Never worse than independent random sampling's σ/√N (σ of the integrand under p), with slack for noise.
        double var = 0;
        for (const P2& u : point_set("random", 20000, 999))
          var += std::pow(g.f(square_to_cosine_hemisphere(u)) - g.exact, 2);
        const double random_rmse = std::sqrt(var / 20000 / n);
        EXPECT_LT(e, 1.2 * random_rmse) << name << " " << g.name << " N=" << n;
        if (name == "random") {
          EXPECT_GT(e, 0.8 * random_rmse) << g.name;
        } else if (g.name != std::string("cap")) {
          // On smooth integrands the structured samplers are clearly below σ/√N. The capitulum stratifies
          // the radius ring by ring, and these integrands depend on the radius only: it promises 4×.
          EXPECT_LT(e, (name == "capitulum" ? 0.25 : 0.75) * random_rmse) << name << " " << g.name << " N=" << n;
        }
      }
}

// Chi-square test of the capitulum's density on the disk over many randomisations: 16 rings of equal area
// × 32 sectors. With the randomisation off, the same spiral every time fails it by far.
double chi_square(const SamplerOptions& o, int n, int trials) {
  const int rings = 16, sectors = 32;
  std::vector<double> count(rings * sectors, 0);
  for (int t = 0; t < trials; ++t)
    for (const P2& u : point_set("capitulum", n, t, o)) {
      const P2 d = square_to_disk(u);
      const int ring = std::min(rings - 1, static_cast<int>((d.x * d.x + d.y * d.y) * rings));
      float turns = std::atan2(d.y, d.x) / (2 * kPi);
      if (turns < 0) turns += 1;
      count[ring * sectors + std::min(sectors - 1, static_cast<int>(turns * sectors))] += 1;
    }
  const double expected = static_cast<double>(n) * trials / count.size();
  double chi2 = 0;
  for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

TEST(Sampler, CapitulumWarpsPreserveMeasure) {
  // 511 degrees of freedom: the 0.1% critical value is about 616.
  for (int n : {7, 50, 64}) EXPECT_LT(chi_square({}, n, 3000), 616) << "rotate+jitter N=" << n;
  // Rotation alone leaves the radii at √((i + ½)/N): for N = 7 only 7 of the 16 rings are ever hit.
  SamplerOptions rotate;
  rotate.capitulum = CapitulumRandomisation::rotate;
  EXPECT_GT(chi_square(rotate, 7, 3000), 5000);
  SamplerOptions none;
  none.capitulum = CapitulumRandomisation::none;
  EXPECT_GT(chi_square(none, 50, 3000), 10000);
}

TEST(Sampler, CapitulumHemisphereByAreaIsUniformInHeight) {
  // The uniform-area lift sends radius² (i + ½)/N to z = 1 − (i + ½)/N.
  SamplerOptions bare;
  bare.capitulum = CapitulumRandomisation::none, bare.pad = false;
  const auto pts = point_set("capitulum", 40, 0, bare);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(square_to_uniform_hemisphere(pts[i]).z, 1 - (i + 0.5f) / 40, 1e-5f);
}

TEST(Sampler, OneDimensionalSamplesAreStratified) {
  for (const auto& name : {"stratified", "capitulum", "sobol"}) {
    auto s = make_sampler(name, 3);
    std::vector<int> strata(64, 0);
    for (int i = 0; i < 64; ++i) {
      s->start(1, 1, i, 64);
      s->next2();
      const float u = s->next1();
      ASSERT_GE(u, 0.0f);
      ASSERT_LT(u, 1.0f);
      strata[static_cast<int>(u * 64)]++;
    }
    for (int c : strata) EXPECT_EQ(c, 1) << name;
  }
}

// The per-pixel tables (N up to max_table) and the per-call path (above it; max_table = 0 forces it) are two
// implementations of one design: both must stratify, be unbiased and pass the χ² test.
SamplerOptions per_call() {
  SamplerOptions o;
  o.max_table = 0;
  return o;
}

// Owen scrambling keeps Sobol's (0, 2)-net property: 64 points of one pixel's dimension put exactly one point in
// every elementary interval of area 1/64 (2^a × 2^(6−a) boxes), whichever way the table is built.
TEST(Sampler, SobolTablesAreZeroTwoNets) {
  for (const auto& options : {SamplerOptions{}, per_call()}) {
    const auto pts = point_set("sobol", 64, 5, options);
    for (int a = 0; a <= 6; ++a) {
      const int nx = 1 << a, ny = 64 / nx;
      std::vector<int> count(64, 0);
      for (const P2& u : pts) count[static_cast<int>(u.y * ny) * nx + static_cast<int>(u.x * nx)]++;
      for (int c : count) EXPECT_EQ(c, 1) << nx << " x " << ny << (options.max_table ? " tables" : " per call");
    }
  }
}

TEST(Sampler, PerCallPathStratifiesAndPreservesMeasureToo) {
  for (int n : {7, 50}) EXPECT_LT(chi_square(per_call(), n, 3000), 616) << "per-call N=" << n;
  for (const auto& name : {"stratified", "capitulum", "sobol"}) {
    auto s = make_sampler(name, 3, per_call());
    std::vector<int> strata(64, 0);
    for (int i = 0; i < 64; ++i) {
      s->start(1, 1, i, 64);
      s->next2();
      strata[static_cast<int>(s->next1() * 64)]++;
    }
    for (int c : strata) EXPECT_EQ(c, 1) << name;
  }
}

TEST(Sampler, CapitulumTableHitsEveryRingOnce) {
  // rotate-jitter: point i's radius² is (i + u)/N, so the N equal-area rings each hold exactly one point,
  // whatever the padding's permutation.
  for (int n : {1, 7, 50, 256})
    for (int pixel : {0, 9}) {
      std::vector<int> rings(n, 0);
      for (const P2& u : point_set("capitulum", n, pixel)) {
        const P2 d = square_to_disk(u);
        rings[std::min(n - 1, static_cast<int>((d.x * d.x + d.y * d.y) * n))]++;
      }
      for (int i = 0; i < n; ++i) EXPECT_EQ(rings[i], 1) << "N=" << n << " ring " << i;
    }
}

TEST(Sampler, SobolTablePrefixesAreNets) {
  // Unpadded, the table is the sequence in order: every prefix of 2^k points is a (0, k, 2)-net, one point
  // in each elementary interval 2^-a × 2^-(k-a).
  SamplerOptions unpadded;
  unpadded.pad = false;
  const auto pts = point_set("sobol", 64, 4, unpadded);
  for (int k = 0; k <= 6; ++k)
    for (int a = 0; a <= k; ++a) {
      std::vector<int> cells(1 << k, 0);
      for (int i = 0; i < (1 << k); ++i)
        cells[(static_cast<int>(pts[i].x * (1 << a)) << (k - a)) + static_cast<int>(pts[i].y * (1 << (k - a)))]++;
      for (int c : cells) ASSERT_EQ(c, 1) << "prefix " << (1 << k) << ", " << (1 << a) << " columns";
    }
}

TEST(Sampler, PaddingPermutesEachDimensionIndependently) {
  // Padded and unpadded tables hold the same N points (a permutation of them), and the permutations of two
  // dimensions differ, so sample i's points in dimensions 0 and 1 are not paired by index.
  const int n = 32;
  SamplerOptions unpadded;
  unpadded.pad = false;
  for (const auto& name : {"stratified", "halton", "sobol", "capitulum"}) {
    auto padded = make_sampler(name, 5), plain = make_sampler(name, 5, unpadded);
    std::vector<std::pair<float, float>> a0, b0;
    int same_slot = 0;
    std::vector<float> p0(n), p1(n);
    for (int i = 0; i < n; ++i) {
      padded->start(2, 3, i, n), plain->start(2, 3, i, n);
      const P2 x0 = padded->next2(), x1 = padded->next2(), y0 = plain->next2();
      a0.push_back({x0.x, x0.y}), b0.push_back({y0.x, y0.y});
      p0[i] = x0.x, p1[i] = x1.x;
    }
    std::sort(a0.begin(), a0.end()), std::sort(b0.begin(), b0.end());
    EXPECT_EQ(a0, b0) << name;
    // Rank of sample i's point within each dimension: unpadded the ranks agree between the two dimensions
    // far more often than a random pairing's 1 in N.
    auto rank = [&](const std::vector<float>& v, int i) {
      return std::count_if(v.begin(), v.end(), [&](float x) { return x < v[i]; });
    };
    for (int i = 0; i < n; ++i) same_slot += rank(p0, i) == rank(p1, i);
    EXPECT_LE(same_slot, 5) << name;  // a random pairing: about 1 match in expectation
  }
}

TEST(Sampler, ShuffleIsAUniformPermutation) {
  // The rank order of a 4-sample 1D table over 24000 pixels: each of the 24 orders about 1000 times
  // (χ² with 23 degrees of freedom; the 0.1% critical value is 49.7).
  std::vector<int> count(24, 0);
  auto s = make_sampler("capitulum", 11);
  for (int px = 0; px < 24000; ++px) {
    float u[4];
    for (int i = 0; i < 4; ++i) s->start(px, 1, i, 4), s->next2(), s->next2(), u[i] = s->next1();
    int code = 0;
    std::vector<int> left{0, 1, 2, 3};
    for (int k = 0; k < 4; ++k) {  // the permutation's Lehmer code from the ranks
      int rank = 0;
      for (int j = 0; j < 4; ++j) rank += u[j] < u[k];
      const auto at = std::find(left.begin(), left.end(), rank);
      code = code * (4 - k) + static_cast<int>(at - left.begin());
      left.erase(at);
    }
    count[code]++;
  }
  double chi2 = 0;
  for (int c : count) chi2 += (c - 1000.0) * (c - 1000.0) / 1000.0;
  EXPECT_LT(chi2, 49.7);
}

TEST(Sampler, TablesDependOnlyOnPixelDimensionAndSeed) {
  // A dimension's table is made by whichever sample reaches it first: the values must not depend on that,
  // nor on the pixels the sampler served before.
  for (const auto& name : sampler_names()) {
    auto a = make_sampler(name, 9), b = make_sampler(name, 9);
    a->start(7, 7, 0, 16), a->next2();  // another pixel first
    std::vector<float> va, vb;
    for (int i = 0; i < 16; ++i) {
      a->start(3, 4, i, 16);
      const int dims = 1 + i % 4;  // sample i reaches 1 to 4 dimensions of each kind
      for (int d = 0; d < dims; ++d) va.push_back(a->next2().y), va.push_back(a->next1());
    }
    for (int i = 0; i < 16; ++i) {
      b->start(3, 4, i, 16);
      std::vector<float> all;
      for (int d = 0; d < 4; ++d) all.push_back(b->next2().y), all.push_back(b->next1());
      vb.insert(vb.end(), all.begin(), all.begin() + 2 * (1 + i % 4));
    }
    EXPECT_EQ(va, vb) << name;
  }
}

TEST(Sampler, StructuredRendersDoNotDependOnThreadCount) {
  const Scene scene = default_scene(compiled_metals());
  RenderSettings rs;
  rs.width = 40, rs.height = 24, rs.spp = 5, rs.seed = 3;
  for (const auto& name : {"capitulum", "sobol"}) {
    rs.sampler = name;
    RenderStats stats;
    rs.threads = 1;
    const Image one = render(scene, rs, stats);
    rs.threads = 3;
    const Image three = render(scene, rs, stats);
    EXPECT_EQ(one.rgb, three.rgb) << name;
  }
}

TEST(Compare, EfficiencyIsInverseMseTimesTime) {
  // Hand-made: the reference is 0.5 everywhere; render a is 0.1 off in every value (MSE 0.01), render b
  // 0.2 off in half the pixels (MSE 0.02). b in a quarter of a's time is (0.01 × 1)/(0.02 × 0.25) = 2× as efficient.
  Image ref{4, 2, std::vector<float>(24, 0.5f)}, a = ref, b = ref;
  for (float& v : a.rgb) v += 0.1f;
  for (int i = 0; i < 12; ++i) b.rgb[i] -= 0.2f;
  EXPECT_NEAR(relative_efficiency(nkr::rmse(b, ref), 0.25, nkr::rmse(a, ref), 1.0), 2.0, 1e-5);
  EXPECT_NEAR(relative_efficiency(nkr::rmse(a, ref), 1.0, nkr::rmse(a, ref), 1.0), 1.0, 1e-12);
  // With reference noise of MSE 0.005 in both: (0.01 − 0.005)/(0.02 − 0.005) × 1/0.25 = 4/3.
  EXPECT_NEAR(relative_efficiency(nkr::rmse(b, ref), 0.25, nkr::rmse(a, ref), 1.0, 0.005), 4.0 / 3, 1e-5);
  // An error within the reference's noise has no efficiency: NaN, not a huge number.
  EXPECT_TRUE(std::isnan(relative_efficiency(nkr::rmse(a, ref), 1.0, nkr::rmse(b, ref), 1.0, 0.015)));
  EXPECT_TRUE(std::isnan(relative_efficiency(nkr::rmse(b, ref), 1.0, nkr::rmse(a, ref), 1.0, 0.015)));
}

}  // namespace
}  // namespace nkr
