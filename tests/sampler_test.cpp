#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sampler.h"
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
    const auto a = point_set(name, 16, 5), b = point_set(name, 16, 5), c = point_set(name, 16, 6), d = point_set(name, 16, 5, {}, 8);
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

double rmse(const std::string& sampler, const Integrand& g, int n, int trials, double* bias = nullptr, SamplerOptions o = {}) {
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
        for (const P2& u : point_set("random", 20000, 999)) var += std::pow(g.f(square_to_cosine_hemisphere(u)) - g.exact, 2);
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

}  // namespace
}  // namespace nkr
