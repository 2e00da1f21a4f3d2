// Tests of the one GGX (ggx.h) against closed forms and computations written here: D's normalisation over the
// projected hemisphere, Λ against the textbook formula in long double, the visible-normal sampler's histogram
// against its density (chi-square), and float against double.
#include "ggx.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using nk::ggx::Vec3;
constexpr double kPiD = 3.14159265358979323846;

// ∫ D(h) cos θh dω = 2π ∫₀¹ D(c) c dc = π ∫₀¹ D(sqrt(x)) dx (x = cos²θh), by the midpoint rule in x: D's peak at
// x = 1 has width ~α², resolved by 2e5 points for α ≥ 0.1.
template <typename T>
double projected_ndf_integral(T alpha) {
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += nk::ggx::d_cos(T(std::sqrt((i + 0.5) / n)), alpha);
  return kPiD * sum / n;
}

TEST(Ggx, NdfIntegratesToOneOverTheProjectedHemisphere) {
  for (double alpha : {0.1, 0.3, 0.7, 1.0, 1.5}) {
    EXPECT_NEAR(projected_ndf_integral(alpha), 1, 1e-7) << alpha;
    EXPECT_NEAR(projected_ndf_integral(float(alpha)), 1, 1e-5) << alpha;
  }
}

// The textbook Λ = (−1 + sqrt(1 + α² tan²θ)) / 2 (Heitz 2014 eq. 72) in long double, whose 64-bit significand
// keeps ~13 digits after the cancellation at the smallest α² tan²θ below (5e-6).
long double naive_lambda(long double mu, long double alpha) {
  const long double tan2 = (1 - mu * mu) / (mu * mu);
  return (-1 + std::sqrt(1 + alpha * alpha * tan2)) / 2;
}

TEST(Ggx, LambdaMatchesTheTextbookFormulaInLongDouble) {
  for (double alpha : {0.05, 0.5, 1.0, 2.0})
    for (double mu : {0.999, 0.9, 0.5, 0.1, 0.01}) {
      const long double ref = naive_lambda(mu, alpha);
      const double s = std::sqrt(1 - mu * mu);
      const Vec3<double> w{s * std::cos(0.3), s * std::sin(0.3), mu};
      EXPECT_NEAR(nk::ggx::lambda_cos(mu, alpha), double(ref), 1e-12 * double(ref)) << alpha << " " << mu;
      EXPECT_NEAR(nk::ggx::lambda(w, alpha), double(ref), 1e-12 * double(ref)) << alpha << " " << mu;
      const long double ref_f = naive_lambda(float(mu), float(alpha));  // at the float inputs
      EXPECT_NEAR(nk::ggx::lambda_cos(float(mu), float(alpha)), double(ref_f), 1e-6 * double(ref_f))
          << alpha << " " << mu;
      EXPECT_NEAR(nk::ggx::g1(w, alpha), double(1 / (1 + ref)), 1e-14) << alpha << " " << mu;
      // Below the horizon, Heitz et al. 2016's sign convention.
      EXPECT_NEAR(nk::ggx::lambda_signed(Vec3<double>{w.x, w.y, -w.z}, alpha), double(-1 - ref), 1e-12 * (1 + ref));
      // Height-correlated G2 with a second direction at 60°: 1 / (1 + Λ(wo) + Λ(wi)).
      const long double ref_i = naive_lambda(0.5, alpha);
      EXPECT_NEAR(nk::ggx::g2(w, Vec3<double>{-std::sqrt(0.75), 0, 0.5}, alpha), double(1 / (1 + ref + ref_i)), 1e-14);
    }
  EXPECT_EQ(nk::ggx::lambda_cos(1.0, 0.5), 0);
  EXPECT_EQ(nk::ggx::g1_cos(0.0, 0.5), 0);  // grazing: fully masked, not 1/∞
  EXPECT_EQ(nk::ggx::lambda_cos(0.0f, 0.5f), INFINITY);
}

// Random numbers for the sampler test: splitmix64, 53-bit uniforms, the same on every platform.
struct Uniform {
  uint64_t state;
  double operator()() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// Histogram of sample_visible (uniform disk points, polar) over (cos θh, φh) bins against the integral of
// pdf_visible over each bin; bins expecting < 5 samples are pooled. Threshold: the chi-square quantile at
// p = 1e-4 (Wilson-Hilferty), so a correct sampler fails once in 1e4 seeds; this seed is fixed.
TEST(Ggx, VisibleNormalSamplerMatchesItsDensity) {
  const int n_mu = 16, n_phi = 12, sub = 24, samples = 400000;
  for (double alpha : {0.3, 1.0})
    for (double mu_o : {0.95, 0.6, 0.15}) {
      const double s = std::sqrt(1 - mu_o * mu_o);
      const Vec3<double> wo{s * std::cos(0.5), s * std::sin(0.5), mu_o};
      std::vector<double> expected(n_mu * n_phi, 0);
      double total = 0;
      for (int b = 0; b < n_mu * n_phi; ++b) {
        const int i = b / n_phi, j = b % n_phi;
        for (int a = 0; a < sub; ++a)
          for (int c = 0; c < sub; ++c) {
            const double mu = (i + (a + 0.5) / sub) / n_mu, phi = 2 * kPiD * (j + (c + 0.5) / sub) / n_phi;
            const double st = std::sqrt(1 - mu * mu);
            const Vec3<double> h{st * std::cos(phi), st * std::sin(phi), mu};
            expected[b] += nk::ggx::pdf_visible(wo, h, alpha) * (1.0 / (n_mu * sub)) * (2 * kPiD / (n_phi * sub));
          }
        total += expected[b];
      }
      EXPECT_NEAR(total, 1, 2e-3) << alpha << " " << mu_o;  // the density is normalised
      std::vector<double> count(n_mu * n_phi, 0);
      Uniform u{uint64_t(alpha * 1000 + mu_o * 100)};
      for (int k = 0; k < samples; ++k) {
        const double r = std::sqrt(u()), phi = 2 * kPiD * u();
        const Vec3<double> h = nk::ggx::sample_visible(wo, alpha, r * std::cos(phi), r * std::sin(phi));
        ASSERT_GE(h.z, 0);
        const double ph = std::atan2(h.y, h.x);
        const int i = std::min(n_mu - 1, int(h.z * n_mu));
        const int j = std::min(n_phi - 1, int((ph < 0 ? ph + 2 * kPiD : ph) / (2 * kPiD) * n_phi));
        count[i * n_phi + j] += 1;
      }
      double chi2 = 0, pooled_e = 0, pooled_o = 0;
      int cells = 0;
      for (int b = 0; b < n_mu * n_phi; ++b) {
        const double e = expected[b] / total * samples;
        if (e < 5) {
          pooled_e += e, pooled_o += count[b];
          continue;
        }
        chi2 += (count[b] - e) * (count[b] - e) / e, ++cells;
      }
      if (pooled_e > 0) chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e, ++cells;
      const double k = cells - 1, q = k * std::pow(1 - 2 / (9 * k) + 3.719 * std::sqrt(2 / (9 * k)), 3);
      std::printf("  alpha %.1f, mu_o %.2f: chi2 %.1f over %d cells (limit %.1f)\n", alpha, mu_o, chi2, cells, q);
      EXPECT_LT(chi2, q) << alpha << " " << mu_o << " (" << cells << " cells)";
      EXPECT_GT(cells, 40) << alpha << " " << mu_o;  // enough cells for the test to see a wrong shape
    }
}

// The float instantiation against the double one on a grid of directions: float rounding, no formula change.
TEST(Ggx, FloatAgreesWithDoubleToFloatPrecision) {
  for (float af : {0.02f, 0.2f, 0.6f, 1.0f})
    for (double mu0 : {1.0, 0.99, 0.7, 0.3, 0.02})
      for (float p : {-0.7f, 0.0f, 0.4f}) {
        // The double side takes the float inputs exactly, so the differences are the float evaluation's alone.
        const double s = std::sqrt(1 - mu0 * mu0), alpha = af;
        const Vec3<float> wf{float(s * std::cos(1.1)), float(s * std::sin(1.1)), float(mu0)};
        const Vec3<double> w{wf.x, wf.y, wf.z};
        const double l = nk::ggx::lambda(w, alpha), lf = nk::ggx::lambda(wf, af);
        EXPECT_NEAR(lf, l, 1e-6 * l) << alpha << " " << mu0;
        EXPECT_NEAR(nk::ggx::g1(wf, af), nk::ggx::g1(w, alpha), 1e-6) << alpha << " " << mu0;
        const double dd = nk::ggx::d(w, alpha);
        EXPECT_NEAR(nk::ggx::d(wf, af), dd, 1e-6 * dd) << alpha << " " << mu0;
        EXPECT_NEAR(nk::ggx::d_cos(wf.z, af), nk::ggx::d_cos(w.z, alpha), 1e-6 * dd) << alpha << " " << mu0;
        const Vec3<double> h = nk::ggx::sample_visible(w, alpha, double(p), 0.5);
        const Vec3<float> hf = nk::ggx::sample_visible(wf, af, p, 0.5f);
        EXPECT_NEAR(hf.x, h.x, 2e-6) << alpha << " " << mu0 << " " << p;
        EXPECT_NEAR(hf.y, h.y, 2e-6) << alpha << " " << mu0 << " " << p;
        EXPECT_NEAR(hf.z, h.z, 2e-6) << alpha << " " << mu0 << " " << p;
        const Vec3<double> hd{hf.x, hf.y, hf.z};  // the same normal on both sides: D is steep at small α
        const double pdf = nk::ggx::pdf_reflected(w, hd, alpha);
        EXPECT_NEAR(nk::ggx::pdf_reflected(wf, hf, af), pdf, 2e-6 * pdf) << alpha << " " << mu0 << " " << p;
      }
}

}  // namespace
