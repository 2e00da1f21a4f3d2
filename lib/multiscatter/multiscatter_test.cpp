// Tests of the multiple-scattering random walk against references computed here, in double precision and
// without the walk's code: quadratures of the GGX / Smith integrals, and closed forms of the height sampling.
// Monte Carlo tolerances are 4 standard errors of the estimator (binomial sqrt(p (1 − p) / N) for fractions,
// the sample standard deviation / sqrt(N) for means), with fixed seeds, so a pass is reproducible and a
// failure is a > 4σ disagreement; deterministic quadratures are converged well below those tolerances.
#include "random_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numeric>
#include <vector>

#include "ggx.h"
#include "pcg.h"

namespace {

using namespace nkr;

constexpr double kPiD = 3.14159265358979323846;

struct Uniform {  // the walk's random source: a PCG32 stream as a callable
  Pcg32 pcg;
  float operator()() { return pcg.uniform(); }
};
Uniform make_rng(uint64_t seed) { return {Pcg32(seed, 7)}; }

V3 direction(double mu, double phi = 0) {
  const double s = std::sqrt(std::max(0.0, 1 - mu * mu));
  return {float(s * std::cos(phi)), float(s * std::sin(phi)), float(mu)};
}

// Mean and standard error of a sample.
struct Mean {
  double sum = 0, sum2 = 0;
  long n = 0;
  void add(double x) { sum += x, sum2 += x * x, ++n; }
  double mean() const { return sum / n; }
  double stderr_() const { return std::sqrt(std::max(0.0, sum2 / n - mean() * mean()) / n); }
};
double binomial_stderr(double p, long n) { return std::sqrt(std::max(p * (1 - p), 1e-12) / n); }

// ---- double-precision references, independent of the code under test ----

struct D3 {
  double x, y, z;
};
double dot3(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

double ggx_d(double cos_h, double alpha) {  // Walter et al. 2007 eq. 33
  if (cos_h <= 0) return 0;
  const double a2 = alpha * alpha, t = (a2 - 1) * cos_h * cos_h + 1;
  return a2 / (kPiD * t * t);
}
double lambda_up(double mu, double alpha) {  // Heitz 2014 (JCGT 3(2)), GGX, for mu = cos θ > 0
  const double tan2 = (1 - mu * mu) / (mu * mu);
  return 0.5 * (-1 + std::sqrt(1 + alpha * alpha * tan2));
}
double lambda_signed(double mu, double alpha) { return mu > 0 ? lambda_up(mu, alpha) : -1 - lambda_up(-mu, alpha); }

// ∫ weight(wo·h) D(h) G2(wo, wi) / (4 μo) dωi over the upper hemisphere, in the half-vector's coordinates
// (dωi = 4 (wo·h) dωh) on a midpoint grid; the integrand vanishes continuously at both edges of its domain
// (wo·h → 0, and wi.z → 0 where G2 → 0), so the rule converges quickly (1024 × 256 agrees with 4096 × 1024
// to 4e-6). G2 is the height-correlated 1 / (1 + Λo + Λi), or the separable G1(wo) G1(wi) for contrast.
enum class G2Form { height_correlated, separable };
double single_scatter_albedo(double mu, double alpha, const std::function<double(double)>& weight,
                             G2Form g2 = G2Form::height_correlated) {
  const int nt = 1024, np = 256;  // φh over [0, π] (the integrand is even in φh), doubled
  const D3 wo{std::sqrt(1 - mu * mu), 0, mu};
  const double lo = lambda_up(mu, alpha), dt = (kPiD / 2) / nt, dp = kPiD / np;
  std::vector<double> cos_p(np), sin_p(np);
  for (int j = 0; j < np; ++j) cos_p[j] = std::cos((j + 0.5) * dp), sin_p[j] = std::sin((j + 0.5) * dp);
  double sum = 0;
  for (int i = 0; i < nt; ++i) {
    const double t = (i + 0.5) * dt, st = std::sin(t), ct = std::cos(t), d = ggx_d(ct, alpha);
    for (int j = 0; j < np; ++j) {
      const D3 h{st * cos_p[j], st * sin_p[j], ct};
      const double oh = dot3(wo, h), wiz = 2 * oh * h.z - wo.z;
      if (oh <= 0 || wiz <= 0) continue;
      const double li = lambda_up(wiz, alpha);
      const double g = g2 == G2Form::separable ? 1 / ((1 + lo) * (1 + li)) : 1 / (1 + lo + li);
      sum += weight(oh) * d * g * oh / mu * st;
    }
  }
  return 2 * sum * dt * dp;
}
double one(double) { return 1; }

// Moments of the visible normals from w (either hemisphere): ∫ g(m) max(0, w·m) D(m) dωm on a midpoint grid.
struct VisibleMoments {
  double area, mx, mz, mx2;  // area = ∫ max(0, w·m) D dωm; the others are normalised by it
};
VisibleMoments visible_moments(D3 w, double alpha) {
  const int nt = 1024, np = 1024;
  const double dt = (kPiD / 2) / nt, dp = 2 * kPiD / np;
  double a = 0, mx = 0, mz = 0, mx2 = 0;
  for (int i = 0; i < nt; ++i) {
    const double t = (i + 0.5) * dt, st = std::sin(t), ct = std::cos(t), d = ggx_d(ct, alpha);
    for (int j = 0; j < np; ++j) {
      const double p = (j + 0.5) * dp;
      const D3 m{st * std::cos(p), st * std::sin(p), ct};
      const double f = std::max(0.0, dot3(w, m)) * d * st;
      a += f, mx += f * m.x, mz += f * m.z, mx2 += f * m.x * m.x;
    }
  }
  return {a * dt * dp, mx / a, mz / a, mx2 / a};
}

// The two-bounce albedo at α = 1, wo = z, where D = 1/π on the whole upper hemisphere, so that nothing depends
// on azimuth and the walk's 2-bounce term reduces to a double integral over z1 = w1.z ∈ (−1, 1) and
// z2 = w2.z ∈ (max(z1, 0), 1) (the second normal must face both −w1 and w2: w2.z > w1.z). In c = C1(h), the
// first hit is distributed (1 + Λo) c^Λo; an upward w1 hits again at c2 > c1 with density Λ1 c1^Λ1 c2^(−Λ1−1),
// a downward one at c2 < c1 with density L c2^(L−1) / c1^L, L = −Λ1; the exit escapes with c2^Λ2. Integrating
// the heights in closed form, times the reflection densities D(h)/(4 A(w)), A(w) = (1 + Λ(w)) w.z:
//   up:   (1 + Λo) D / (4 z1 (1 + Λo + Λ1)(1 + Λo + Λ2)),   down: (1 + Λo) D / (4 |z1| (1 + Λo + Λ2)(L + Λ2)),
// each times the first reflection's density D / (4 A(wo)) = 1 / (4π), and 2π for each azimuth.
double two_bounce_albedo_alpha1_normal() {
  const int n = 2000;
  const double d = 1 / kPiD, lo = 0;  // Λ(z) = 0
  double sum = 0;
  for (int i = 0; i < 2 * n; ++i) {
    const double z1 = -1 + (i + 0.5) / n, z2_lo = std::max(z1, 0.0), l1 = lambda_signed(z1, 1);
    double inner = 0;
    for (int j = 0; j < n; ++j) {
      const double z2 = z2_lo + (1 - z2_lo) * (j + 0.5) / n, l2 = lambda_up(z2, 1);
      inner += z1 > 0 ? (1 + lo) * d / (4 * z1 * (1 + lo + l1) * (1 + lo + l2))
                      : (1 + lo) * d / (4 * -z1 * (1 + lo + l2) * (-l1 + l2));
    }
    sum += inner * (1 - z2_lo) / n;
  }
  return sum / n * (2 * kPiD) * (2 * kPiD) / (4 * kPiD);
}

// ---- tests ----

TEST(MultiscatterLambda, MatchesTheUnsignedGgxAboveAndIsMirroredBelow) {
  for (float alpha : {0.01f, 0.25f, 1.0f, 2.0f})
    for (float mu : {1.0f, 0.9f, 0.5f, 0.1f, 1e-3f}) {
      const V3 w = direction(mu, 0.7);
      const float up = ggx_lambda(w, alpha);
      EXPECT_NEAR(up, nk::ggx::lambda(nk::ggx::Vec3<float>{w.x, w.y, w.z}, alpha), 2e-6f * (1 + up))
          << alpha << " " << mu;
      EXPECT_NEAR(up, lambda_up(mu, alpha), 2e-6 * (1 + up)) << alpha << " " << mu;
      EXPECT_FLOAT_EQ(ggx_lambda(-w, alpha), -1 - up);
    }
  EXPECT_EQ(ggx_lambda({0, 0, 1}, 1), 0);
  EXPECT_EQ(ggx_lambda({0, 0, -1}, 1), -1);
  EXPECT_TRUE(std::isfinite(ggx_lambda({1, 0, 0}, 1)));
}

// The visible-normal sampler, from above and from below, against the density max(0, w·m) D(m) / A(w): its
// normalisation A(w) = (1 + Λ(w)) w.z (signed Λ) by quadrature, then three moments by Monte Carlo.
TEST(MultiscatterVisibleNormals, MatchDensityFromAboveAndBelow) {
  const int n = 100000;
  Uniform rng = make_rng(11);
  for (double alpha : {0.5, 1.0})
    for (double mu : {0.7, 0.05, -0.3, -0.8}) {
      const double s = std::sqrt(1 - mu * mu);
      const D3 w{s * std::cos(0.4), s * std::sin(0.4), mu};
      const VisibleMoments ref = visible_moments(w, alpha);
      EXPECT_NEAR(ref.area, (1 + lambda_signed(mu, alpha)) * mu, 2e-4 * std::abs(mu)) << alpha << " " << mu;
      Mean mx, mz, mx2;
      const V3 wf{float(w.x), float(w.y), float(w.z)};
      for (int i = 0; i < n; ++i) {
        const float u1 = rng(), u2 = rng();
        const V3 m = sample_visible_normal(wf, float(alpha), u1, u2);
        ASSERT_GE(dot(wf, m), -1e-6f);
        ASSERT_GE(m.z, 0);
        mx.add(m.x), mz.add(m.z), mx2.add(m.x * m.x);
      }
      EXPECT_NEAR(mx.mean(), ref.mx, 4 * mx.stderr_()) << alpha << " " << mu;
      EXPECT_NEAR(mz.mean(), ref.mz, 4 * mz.stderr_()) << alpha << " " << mu;
      EXPECT_NEAR(mx2.mean(), ref.mx2, 4 * mx2.stderr_()) << alpha << " " << mu;
    }
}

// sampleHeight against the closed forms of the uniform-height model, in c = C1(h): a ray down from the top
// hits at c with CDF c^(1 + Λ(−w)); a ray up from c0 escapes with probability c0^Λ and otherwise hits at
// c > c0 with CDF (1 − (c0/c)^Λ) / (1 − c0^Λ); a ray down from c0 hits at c < c0 with CDF (c/c0)^L, L = −Λ.
TEST(MultiscatterHeight, FollowsTheMaskingWeightedHeightCdf) {
  const int n = 200000;
  const float alpha = 1;
  const V3 up = direction(0.5), down = -up;  // Λ(up) = 0.5 at α = 1, Λ(down) = −1.5
  const double l = 0.5, c0 = 0.5;
  Uniform rng = make_rng(12);
  Mean from_top, from_middle_down, from_middle_up;
  long escaped = 0;
  for (int i = 0; i < n; ++i) {
    from_top.add(sample_height(down, 1, alpha, rng()));
    from_middle_down.add(sample_height(down, c0, alpha, rng()));
    const float c = sample_height(up, c0, alpha, rng());
    if (c == kEscapedHeight)
      ++escaped;
    else
      from_middle_up.add(c);
  }
  EXPECT_NEAR(from_top.mean(), (1 + l) / (2 + l), 4 * from_top.stderr_());
  EXPECT_NEAR(from_middle_down.mean(), c0 * (1 + l) / (2 + l), 4 * from_middle_down.stderr_());
  const double g1 = std::pow(c0, l);
  EXPECT_NEAR(double(escaped) / n, g1, 4 * binomial_stderr(g1, n));
  const double mean_up = l * g1 * (1 - std::pow(c0, 1 - l)) / ((1 - l) * (1 - g1));
  EXPECT_NEAR(from_middle_up.mean(), mean_up, 4 * from_middle_up.stderr_());
}

// The walks that escape after exactly one bounce: the single-scattering albedo E(μ, α) = ∫ D G2 / (4 μo) dωi
// with the height-correlated G2 = 1 / (1 + Λo + Λi) (the heights integrate out:
// ∫ (1 + Λo) c^Λo c^Λi dc = (1 + Λo) / (1 + Λo + Λi)). Checked against the quoted 3-decimal references
// (half a unit of the last place plus the quadrature's error), and the Fresnel cosines of those walks
// against ∫ (wo·h) D G2 / (4 μo) dωi (the Fresnel F(c) = c). The separable G1 G1 is rejected wherever N
// resolves it (at μ = 1 the two agree, Λo = 0).
TEST(MultiscatterSingleScatter, MatchesHeightCorrelatedAlbedo) {
  struct Case {
    double alpha, mu, reference;
  };
  const Case cases[] = {{1, 1, 0.307},    {1, 0.5, 0.451},    {1, 0.25, 0.598},
                        {0.25, 1, 0.916}, {0.25, 0.5, 0.857}, {0.25, 0.25, 0.840}};
  const int n = 200000;
  Uniform rng = make_rng(13);
  for (const Case& c : cases) {
    const double quad = single_scatter_albedo(c.mu, c.alpha, one);
    const double separable = single_scatter_albedo(c.mu, c.alpha, one, G2Form::separable);
    const double quad_cos = single_scatter_albedo(c.mu, c.alpha, [](double oh) { return oh; });
    long single = 0;
    Mean cos_weight;  // F(c) = c on one-bounce walks, 0 on the others
    for (int i = 0; i < n; ++i) {
      const Walk w = random_walk(direction(c.mu, 1.3), float(c.alpha), rng);
      const bool one_bounce = w.escaped && w.bounces == 1;
      single += one_bounce;
      cos_weight.add(one_bounce ? walk_weight(w, [](float ch) { return ch; }) : 0.0f);
    }
    const double p = double(single) / n;
    std::printf("  alpha %.2f mu %.2f: E1 walk %.4f +- %.4f, quadrature %.5f, reference %.3f (separable G2: %.5f)\n",
                c.alpha, c.mu, p, binomial_stderr(p, n), quad, c.reference, separable);
    EXPECT_NEAR(quad, c.reference, 5e-4 + 1e-4) << c.alpha << " " << c.mu;
    EXPECT_NEAR(p, quad, 4 * binomial_stderr(quad, n)) << c.alpha << " " << c.mu;
    EXPECT_NEAR(cos_weight.mean(), quad_cos, 4 * cos_weight.stderr_()) << c.alpha << " " << c.mu;
    // where N resolves the difference: α = 1, μ < 1 and α = 0.25, μ = 0.25
    if (std::abs(quad - separable) > 10 * binomial_stderr(p, n)) {
      EXPECT_GT(std::abs(p - separable), 6 * binomial_stderr(p, n)) << c.alpha << " " << c.mu;
    }
  }
  EXPECT_NEAR(single_scatter_albedo(1, 1, one), 1 - std::log(2.0), 1e-5);  // α = 1, μ = 1 in closed form
}

// With F ≡ 1 every walk escapes upwards, except those stopped by the bounce cap, which must be negligible.
TEST(MultiscatterEnergy, ConservedUpToTheBounceCap) {
  const int n = 200000;
  Uniform rng = make_rng(14);
  for (double mu : {1.0, 0.5, 0.1}) {
    long escaped = 0, capped = 0;
    Mean bounces;
    for (int i = 0; i < n; ++i) {
      const Walk w = random_walk(direction(mu), 1, rng);
      if (w.escaped) {
        ++escaped;
        ASSERT_GT(w.wi.z, 0);
        ASSERT_NEAR(length(w.wi), 1, 1e-5);
      } else {
        ++capped;
        ASSERT_EQ(w.bounces, kMaxBounces);
      }
      bounces.add(w.bounces);
    }
    std::printf("  alpha 1 mu %.2f: capped %ld of %d, mean bounces %.3f\n", mu, capped, n, bounces.mean());
    EXPECT_EQ(escaped + capped, n);
    EXPECT_LT(double(capped) / n, 1e-4) << mu;
  }
}

// Reciprocity with energy conservation: for wo cosine-distributed the pair (wo, wi) has the density
// (μo/π) f(wo, wi) μi, symmetric under the swap; so wi is cosine-distributed too (μi² uniform), and the
// histogram of (μo², μi²) is a symmetric matrix. χ² thresholds are the 1e-4 tail of their distributions.
// This is what checks the sampling of visible normals from below: errors there bias upward-hit paths only.
TEST(MultiscatterReciprocity, CosineInCosineOutAndSymmetric) {
  const int n = 200000, bins = 8;
  Uniform rng = make_rng(15);
  for (float alpha : {0.25f, 1.0f}) {
    std::vector<long> joint(bins * bins, 0), marginal(bins, 0);
    long kept = 0;
    for (int i = 0; i < n; ++i) {
      const double u = rng(), phi = 2 * kPiD * rng();  // μo² = u: cosine-distributed
      const Walk w = random_walk(direction(std::sqrt(u), phi), alpha, rng);
      if (!w.escaped) continue;
      const int bo = std::min(bins - 1, int(u * bins)), bi = std::min(bins - 1, int(w.wi.z * w.wi.z * bins));
      ++joint[bo * bins + bi], ++marginal[bi], ++kept;
    }
    double chi2_marginal = 0, chi2_swap = 0;
    const double expected = kept / double(bins);
    for (int b = 0; b < bins; ++b) chi2_marginal += std::pow(marginal[b] - expected, 2) / expected;
    for (int a = 0; a < bins; ++a)
      for (int b = a + 1; b < bins; ++b) {
        const double x = joint[a * bins + b], y = joint[b * bins + a];
        chi2_swap += (x - y) * (x - y) / (x + y);
      }
    std::printf("  alpha %.2f: chi2 of cos-out %.1f (7 dof), of the swap %.1f (28 dof)\n", alpha, chi2_marginal,
                chi2_swap);
    EXPECT_LT(chi2_marginal, 30.4) << alpha;
    EXPECT_LT(chi2_swap, 64.9) << alpha;
  }
}

// The mirror limit: at α = 0.01 from normal incidence, wi is the mirror direction up to GGX's spread. One
// bounce, wi.z = cos 2θm with tan²θm distributed as P(tan²θm > t) = α² / (α² + t) for the visible normals at
// normal incidence, so P(tan θm ≤ 10 α) = 100/101 and E[wi.z] = 1 − 2 E[sin²θm] =
// 1 − 2 β (ln(1/β) / (1 − β)² − 1 / (1 − β)), β = α². Multiple bounces bound the rest.
TEST(MultiscatterMirror, LowRoughnessIsAMirror) {
  const int n = 200000;
  const double alpha = 0.01, beta = alpha * alpha;
  Uniform rng = make_rng(16);
  Mean z;
  long single = 0, in_cone = 0;
  const double cone = std::cos(2 * std::atan(10 * alpha));
  for (int i = 0; i < n; ++i) {
    const Walk w = random_walk({0, 0, 1}, float(alpha), rng);
    single += w.escaped && w.bounces == 1;
    in_cone += w.escaped && w.wi.z > cone;
    z.add(w.escaped ? w.wi.z : 0.0);
  }
  const double multi = 1 - double(single) / n;
  const double mean_z = 1 - 2 * beta * (std::log(1 / beta) / ((1 - beta) * (1 - beta)) - 1 / (1 - beta));
  std::printf("  alpha 0.01: mean wi.z %.6f (single-scatter prediction %.6f), not single %.2g\n", z.mean(), mean_z,
              multi);
  EXPECT_LT(multi, 1e-3);
  EXPECT_GT(z.mean(), 0.998);
  EXPECT_NEAR(z.mean(), mean_z, 4 * z.stderr_() + 2 * multi);
  EXPECT_NEAR(double(in_cone) / n, 100.0 / 101, 4 * binomial_stderr(100.0 / 101, n) + multi);
}

// The caller-side product with a constant Fresnel, as a float (one wavelength) and as RGB: E[Π F] =
// Σ_k P(k bounces) F^k, and the 2-bounce fraction at α = 1, μ = 1 against an independent quadrature.
TEST(MultiscatterFresnel, ProductAlongTheWalkAndTheSecondBounce) {
  const int n = 400000;
  Uniform rng = make_rng(17);
  std::vector<long> histogram(kMaxBounces + 1, 0);
  Mean weight, red, green, blue;  // accumulated in double: a float sum of 4e5 terms would drift by ~1e-5
  for (int i = 0; i < n; ++i) {
    const Walk w = random_walk({0, 0, 1}, 1, rng);
    for (int b = 0; b < w.bounces; ++b) ASSERT_TRUE(w.cos_h[b] >= 0 && w.cos_h[b] <= 1);
    if (w.escaped) ++histogram[w.bounces];
    weight.add(walk_weight(w, [](float) { return 0.5f; }));
    const V3 rgb = walk_weight(w, [](float) { return V3{1.0f, 0.5f, 0.25f}; });
    red.add(rgb.x), green.add(rgb.y), blue.add(rgb.z);
  }
  double expected = 0, expected_blue = 0;
  for (int k = 1; k <= kMaxBounces; ++k) {
    expected += histogram[k] * std::pow(0.5, k) / n;
    expected_blue += histogram[k] * std::pow(0.25, k) / n;
  }
  EXPECT_NEAR(weight.mean(), expected, 1e-7);
  EXPECT_NEAR(red.mean(), std::accumulate(histogram.begin(), histogram.end(), 0.0) / n, 1e-7);  // F = 1: escaped
  EXPECT_NEAR(green.mean(), expected, 1e-7);
  EXPECT_NEAR(blue.mean(), expected_blue, 1e-7);

  const double e1 = 1 - std::log(2.0), e2 = two_bounce_albedo_alpha1_normal();
  const double p1 = double(histogram[1]) / n, p2 = double(histogram[2]) / n;
  std::printf("  alpha 1 mu 1: E1 %.4f (exact %.4f), E2 %.4f +- %.4f (quadrature %.5f), E3+ %.4f\n", p1, e1, p2,
              binomial_stderr(p2, n), e2, 1 - p1 - p2);
  EXPECT_NEAR(p1, e1, 4 * binomial_stderr(e1, n));
  EXPECT_NEAR(p2, e2, 4 * binomial_stderr(e2, n));
}

// Grazing incidence (wo.z = 1e-4) at both ends of the roughness range: everything finite and in range.
TEST(MultiscatterGrazing, FiniteAtGrazingIncidence) {
  const int n = 20000;
  Uniform rng = make_rng(18);
  const V3 wo{std::sqrt(1 - 1e-8f), 0, 1e-4f};
  for (float alpha : {1e-3f, 1.0f}) {
    long escaped = 0;
    for (int i = 0; i < n; ++i) {
      const Walk w = random_walk(wo, alpha, rng);
      ASSERT_GE(w.bounces, 1);
      for (int b = 0; b < w.bounces; ++b) ASSERT_TRUE(std::isfinite(w.cos_h[b]) && w.cos_h[b] >= 0 && w.cos_h[b] <= 1);
      if (!w.escaped) continue;
      ++escaped;
      ASSERT_TRUE(finite(w.wi)) << alpha;
      ASSERT_GT(w.wi.z, 0) << alpha;
      ASSERT_NEAR(length(w.wi), 1, 1e-5) << alpha;
    }
    EXPECT_GT(escaped, n - 2) << alpha;
  }
}

}  // namespace
