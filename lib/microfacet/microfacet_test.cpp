// Pre-integrated GGX: known albedo values, limits, an independent brute-force integral, hemispherical
// averages of exact Fresnel, the multiple-scattering compensations and the interpolated table.
#include "ggx_albedo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "fresnel.h"
#include "ggx.h"

namespace nk {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Schlick 1994, F = F0 + (1 − F0)(1 − cos)^5: a non-constant Fresnel with a closed form.
double schlick(double f0, double c) { return f0 + (1 - f0) * std::pow(1 - c, 5); }

// ---- Brute force, written apart from the library ------------------------------------------------------
// E_F = ∫ D G2 F / (4μ) dωi over the wi hemisphere; with dωi = 4 (wo·h) dωh it is ∫ D G2 F (wo·h) / μ dωh.
// Midpoint rule over h in (ψ, φ), tan θh = α tan ψ: then D cos θh dωh = sin 2ψ dψ dφ / (2π), which follows
// both GGX's peak (width α) and its tail, where a grid in θh or in the NDF's CDF would miss one of them.
// Λ in its textbook form, wi = reflect(wo, h), zero below the horizon. Symmetric in φ: [0, π] doubled.
double lambda_textbook(double c, double alpha) {
  const double tan2 = (1 - c * c) / (c * c);
  return 0.5 * (-1 + std::sqrt(1 + alpha * alpha * tan2));
}
struct BruteForce {
  double white, fresnel;  // E (F = 1) and E_F
};
template <class Fresnel>
BruteForce brute_force_albedo(double mu, double r, Fresnel F, int n = 1000) {
  const double alpha = r * r, sin_o = std::sqrt(1 - mu * mu), lambda_o = lambda_textbook(mu, alpha);
  double white = 0, fresnel = 0;
  for (int i = 0; i < n; ++i) {
    const double psi = 0.5 * kPi * (i + 0.5) / n, t = alpha * std::tan(psi);
    const double cos_h = 1 / std::sqrt(1 + t * t), sin_h = t * cos_h, jacobian = std::sin(2 * psi);
    for (int k = 0; k < n; ++k) {
      const double phi = kPi * (k + 0.5) / n;
      const double o_h = sin_o * sin_h * std::cos(phi) + mu * cos_h;  // wo·h
      if (o_h <= 0) continue;
      const double wi_z = 2 * o_h * cos_h - mu;
      if (wi_z <= 0) continue;
      const double g2 = 1 / (1 + lambda_o + lambda_textbook(wi_z, alpha));
      const double value = jacobian * o_h * g2 / (mu * cos_h);
      white += value, fresnel += value * F(o_h);
    }
  }
  const double scale = (0.5 * kPi / n) * (kPi / n) / kPi;  // dψ dφ, and 2 · 1/(2π) for the doubled half range
  return {white * scale, fresnel * scale};
}

// A 64-bit LCG (Knuth's MMIX constants): the same points on every platform, unlike std distributions.
struct Lcg {
  uint64_t state;
  double next() {  // uniform in [0, 1), 53 bits
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  }
};

// ---- Directional albedo --------------------------------------------------------------------------------

TEST(MicrofacetAlbedo, KnownValues) {
  EXPECT_NEAR(ggx_albedo(1.0, 1.0), 0.307, 1e-3);
  EXPECT_NEAR(ggx_albedo(0.5, 1.0), 0.451, 1e-3);
  EXPECT_NEAR(ggx_albedo(0.25, 1.0), 0.598, 1e-3);
  EXPECT_NEAR(ggx_albedo(1.0, 0.5), 0.916, 1e-3);
  EXPECT_NEAR(ggx_albedo(0.5, 0.5), 0.857, 1e-3);
  EXPECT_NEAR(ggx_albedo(0.25, 0.5), 0.840, 1e-3);
  EXPECT_NEAR(hemispherical_average([](double mu) { return ggx_albedo(mu, 1.0); }), 0.409, 2e-3);
}

TEST(MicrofacetAlbedo, MirrorIsOneNodeAndExact) {
  for (double mu : {0.0, 0.3, 1.0}) {
    const AlbedoQuadrature q = ggx_albedo_quadrature(mu, 0.0);
    ASSERT_EQ(q.weight.size(), 1u);
    EXPECT_EQ(q.weight[0], 1.0);
    EXPECT_EQ(q.cos_h[0], mu);
    EXPECT_EQ(ggx_albedo(mu, 0.0), 1.0);
  }
  EXPECT_EQ(ggx_albedo_quadrature(0.5, 0.3).weight.size(), size_t(kAlbedoNodes));
}

// E → 1 as r → 0 for each μ, but not uniformly: the loss sits at μ ~ α = r², where the narrow lobe straddles
// the horizon. At r = 0.05, 1 − E < 1e-3 only from μ = 0.058 up; at μ = 0.002 it is ≈ 0.10.
TEST(MicrofacetAlbedo, SmoothLimitAndGrazingDip) {
  for (double mu = 0.06; mu <= 1.0; mu += 0.02) EXPECT_NEAR(ggx_albedo(mu, 0.05), 1.0, 1e-3) << "mu " << mu;
  EXPECT_GT(1 - ggx_albedo(0.05, 0.05), 1e-3);
  EXPECT_NEAR(ggx_albedo(0.002, 0.05), 0.8973, 1e-4);
  EXPECT_NEAR(ggx_albedo(0.01, 0.1), 0.8920, 1e-4);
  EXPECT_LT(ggx_albedo(0.03, 0.05), 0.997);
}

// μ = 0 is the limit: height-correlated G2/G1(wo) → 1 and every visible normal reflects upwards, so E = 1,
// approached like 1 − μ ln(1/μ) at r = 1.
TEST(MicrofacetAlbedo, GrazingLimit) {
  for (double r : {0.01, 0.3, 1.0}) EXPECT_NEAR(ggx_albedo(0.0, r), 1.0, 1e-12) << "r " << r;
  EXPECT_NEAR(ggx_albedo(1e-5, 1.0), 1.0, 2e-4);
  EXPECT_NEAR(1 - ggx_albedo(1e-3, 1.0), 1e-3 * std::log(1e3), 3e-4);
}

TEST(MicrofacetAlbedo, FiniteEverywhere) {
  for (double mu : {-0.5, 0.0, 1e-300, 1e-12, 1e-6, 0.5, 1.0, 1.5})
    for (double r : {-1.0, 0.0, 1e-100, 1e-20, 1e-8, 1e-3, 0.5, 1.0, 2.0}) {
      const AlbedoQuadrature q = ggx_albedo_quadrature(mu, r);
      double sum = 0;
      for (size_t j = 0; j < q.weight.size(); ++j) {
        ASSERT_TRUE(std::isfinite(q.weight[j]) && q.weight[j] >= 0) << mu << " " << r;
        ASSERT_TRUE(q.cos_h[j] >= 0 && q.cos_h[j] <= 1) << mu << " " << r;
        sum += q.weight[j];
      }
      EXPECT_LE(sum, 1 + 1e-12) << mu << " " << r;
      EXPECT_GT(sum, 0.3) << mu << " " << r;
    }
}

TEST(MicrofacetAlbedo, ConstantFresnelScales) {
  for (double mu : {0.0, 0.1, 0.6, 1.0})
    for (double r : {0.0, 0.2, 0.7, 1.0})
      EXPECT_NEAR(integrate(ggx_albedo_quadrature(mu, r), [](double) { return 0.37; }), 0.37 * ggx_albedo(mu, r),
                  1e-14);
}

TEST(MicrofacetAlbedo, SmoothLimitIsTheFresnel) {
  const FresnelMedium gold(0.1338, 3.1062, 1);  // one wavelength of gold's n + ik
  const auto conductor = [&](double c) { return gold.reflectance(c); };
  const auto glass = [](double c) { return schlick(0.04, c); };
  for (double mu : {0.0, 0.2, 0.5, 1.0}) {
    EXPECT_EQ(integrate(ggx_albedo_quadrature(mu, 0.0), conductor), gold.reflectance(mu));
    EXPECT_EQ(integrate(ggx_albedo_quadrature(mu, 0.0), glass), schlick(0.04, mu));
  }
  // r = 0.02 (α = 4e-4): within 6e-6. The approach is slower than α²: through GGX's tail the spread of cos_h
  // about μ and the energy lost below the horizon both go like α² ln(1/α); at r = 0.05, μ = 0.2 Schlick
  // is 1.9e-4 off.
  for (double mu : {0.2, 0.5, 1.0}) {
    EXPECT_NEAR(integrate(ggx_albedo_quadrature(mu, 0.02), conductor), gold.reflectance(mu), 1e-4) << mu;
    EXPECT_NEAR(integrate(ggx_albedo_quadrature(mu, 0.02), glass), schlick(0.04, mu), 1e-4) << mu;
    EXPECT_NEAR(integrate(ggx_albedo_quadrature(mu, 0.05), glass), schlick(0.04, mu), 3e-4) << mu;
  }
}

// The quadrature against the brute force, with F = 1 and with a conductor's exact Fresnel. The brute force
// (n = 1000) is itself within 4e-5 of n = 6000 at these points; the quadrature is within 3e-6 of a
// 512 × 512-node version of itself over [0, 1]².
TEST(MicrofacetAlbedo, MatchesBruteForce) {
  const FresnelMedium copper(0.2, 3.6, 1);
  const auto conductor = [&](double c) { return copper.reflectance(c); };
  const double points[][2] = {{1, 1},       {0.5, 1},   {0.02, 1},   {0.7, 0.5},  {0.03, 0.5},  {0.9, 0.25},
                              {0.05, 0.25}, {0.5, 0.1}, {0.01, 0.1}, {0.3, 0.05}, {0.002, 0.05}};
  for (const auto& p : points) {
    const double mu = p[0], r = p[1];
    const BruteForce expected = brute_force_albedo(mu, r, conductor);
    EXPECT_NEAR(ggx_albedo(mu, r), expected.white, 1e-4) << "mu " << mu << " r " << r;
    EXPECT_NEAR(integrate(ggx_albedo_quadrature(mu, r), conductor), expected.fresnel, 1e-4)
        << "mu " << mu << " r " << r;
  }
}

// ---- Hemispherical averages ----------------------------------------------------------------------------

TEST(MicrofacetAverage, PolynomialsAreExact) {
  EXPECT_NEAR(hemispherical_average([](double) { return 1.0; }), 1.0, 1e-14);
  for (int k = 1; k <= 6; ++k)
    EXPECT_NEAR(hemispherical_average([k](double mu) { return std::pow(mu, k); }, 4), 2.0 / (k + 2), 1e-14) << k;
}

// F_avg = 2 ∫ F(μ) μ dμ of the exact Fresnel from air (n0 = 1), single wavelengths. The check values are
// given to 4 decimals, so the tolerance is their rounding.
TEST(MicrofacetAverage, FresnelAverages) {
  const auto f_avg = [](double n, double k) {
    return hemispherical_average([=](double mu) { return fresnel_reference(n, k, 1, mu); });
  };
  EXPECT_NEAR(f_avg(1.8589, 1.4963), 0.3244, 5e-5);
  EXPECT_NEAR(f_avg(0.1338, 3.1062), 0.9502, 5e-5);
  EXPECT_NEAR(f_avg(0.5882, 5.1965), 0.9127, 5e-5);
  EXPECT_NEAR(f_avg(1.5, 0.0), 0.0918, 5e-5);
}

// ---- Multiple scattering -------------------------------------------------------------------------------

TEST(MicrofacetMultipleScattering, KullaContyClosedForms) {
  for (double e_avg : {0.05, 0.3, 0.409137, 0.7, 0.999, 1.0}) EXPECT_EQ(kulla_conty_fms(1.0, e_avg), 1.0) << e_avg;
  EXPECT_NEAR(kulla_conty_fms(0.9, 0.5), 0.81 * 0.5 / (1 - 0.9 * 0.5), 1e-15);
  EXPECT_NEAR(kulla_conty_fms(0.9, 0.5), 0.7363636363636364, 1e-15);
  EXPECT_EQ(kulla_conty_fms(0.0, 0.5), 0.0);
  EXPECT_NEAR(kulla_conty_lobe(0.3, 0.6, 0.4), 0.7 * 0.4 / (kPi * 0.6), 1e-15);
  EXPECT_EQ(kulla_conty_lobe(1.0, 1.0, 1.0), 0.0);  // the mirror: nothing to restore
  EXPECT_NEAR(kulla_conty_pdf(0.5), 0.5 / kPi, 1e-15);
  EXPECT_EQ(kulla_conty_sample_mu(0.25), 0.5);
}

TEST(MicrofacetMultipleScattering, TurquinFactor) {
  EXPECT_NEAR(turquin_factor(0.9, 0.6), 1 + 0.9 * 0.4 / 0.6, 1e-15);
  EXPECT_NEAR(turquin_factor(0.9, 0.6), 1.6, 1e-15);
  EXPECT_EQ(turquin_factor(0.9, 1.0), 1.0);
  EXPECT_EQ(turquin_factor(0.0, 0.3), 1.0);
}

// ∫ f_ms μi dωi = 1 − E(μo), computed two ways apart from hemispherical_average: a midpoint rule in μi, and
// the cosine sampler's estimator π f_ms over stratified u. E_avg from the library's own average.
TEST(MicrofacetMultipleScattering, WhiteLobeRestoresTheLostEnergy) {
  constexpr int n = 400;
  for (double r : {0.5, 1.0}) {
    const double e_avg = hemispherical_average([r](double mu) { return ggx_albedo(mu, r); });
    std::vector<double> e_mid(n), e_sampled(n);
    for (int k = 0; k < n; ++k) {
      e_mid[k] = ggx_albedo((k + 0.5) / n, r);
      e_sampled[k] = ggx_albedo(kulla_conty_sample_mu((k + 0.5) / n), r);
    }
    for (double mu_o : {0.1, 0.5, 1.0}) {
      const double e_o = ggx_albedo(mu_o, r);
      double midpoint = 0, sampled = 0;
      for (int k = 0; k < n; ++k) {
        const double mu_i = (k + 0.5) / n, mu_s = kulla_conty_sample_mu((k + 0.5) / n);
        midpoint += 2 * kPi * kulla_conty_lobe(e_o, e_mid[k], e_avg) * mu_i / n;  // ∫ dφ = 2π
        sampled += kulla_conty_lobe(e_o, e_sampled[k], e_avg) * mu_s / kulla_conty_pdf(mu_s) / n;
      }
      EXPECT_NEAR(midpoint, 1 - e_o, 1e-4) << "r " << r << " mu_o " << mu_o;
      EXPECT_NEAR(sampled, 1 - e_o, 1e-4) << "r " << r << " mu_o " << mu_o;
    }
  }
}

// ---- Tables --------------------------------------------------------------------------------------------

const AlbedoTable& default_table() {
  static const AlbedoTable table = make_albedo_table();
  return table;
}

TEST(MicrofacetTable, LayoutAndAverages) {
  const AlbedoTable& t = default_table();
  ASSERT_EQ(t.mu_count, 32);
  ASSERT_EQ(t.r_count, 32);
  ASSERT_EQ(t.e.size(), 32u * 32u);
  ASSERT_EQ(t.e_avg.size(), 32u);
  EXPECT_EQ(t.e[5 * 32 + 7], ggx_albedo(7.0 / 31, 5.0 / 31));
  EXPECT_NEAR(t.e_avg[0], 1.0, 1e-14);  // the mirror: E = 1, averaged by Gauss-Legendre in rounding
  EXPECT_NEAR(t.e_avg[31], 0.409, 2e-3);
  for (int i = 1; i < 32; ++i) EXPECT_LT(t.e_avg[i], t.e_avg[i - 1]) << i;  // rougher loses more
  // On the grid the look-up returns the entries; outside [0, 1] it clamps.
  EXPECT_NEAR(bilinear(t.e, 32, 32, 7.0 / 31, 5.0 / 31), t.e[5 * 32 + 7], 1e-14);
  EXPECT_EQ(bilinear(t.e, 32, 32, 1.0, 1.0), t.e[32 * 32 - 1]);
  EXPECT_EQ(bilinear(t.e, 32, 32, -3.0, 7.0), t.e[31 * 32]);
  EXPECT_THROW(bilinear(t.e, 31, 32, 0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(make_albedo_table(1, 32), std::invalid_argument);
}

// 2000 fixed pseudo-random points. A 32 × 32 table linear in μ meets 2e-3 only from μ ≈ 4/31 up: below it E
// has an infinite slope at μ = 0 (1 − E ≈ μ ln(1/μ) at r = 1) and, at small r, the dip at μ ~ r² that no
// fixed μ grid resolves. The worst error there (≈ 0.11 at μ ~ 1e-4, r ~ 0.01 on a fine scan) is pinned
// rather than hidden; README.md gives an axis that brings it to 1.2e-3.
TEST(MicrofacetTable, BilinearAccuracy) {
  const AlbedoTable& t = default_table();
  Lcg rng{20240601};
  double worst_above = 0, worst_all = 0, at_mu = 0, at_r = 0;
  for (int n = 0; n < 2000; ++n) {
    const double mu = rng.next(), r = rng.next();
    const double err = std::abs(bilinear(t.e, t.mu_count, t.r_count, mu, r) - ggx_albedo(mu, r));
    if (mu >= 4.0 / 31) worst_above = std::max(worst_above, err);
    if (err > worst_all) worst_all = err, at_mu = mu, at_r = r;
  }
  std::printf("bilinear 32x32: worst %.2e for mu >= 4/31; worst %.2e overall, at mu = %.4f, r = %.4f\n", worst_above,
              worst_all, at_mu, at_r);
  EXPECT_LT(worst_above, 2e-3);
  EXPECT_LT(worst_all, 0.12);
}

TEST(MicrofacetTable, TabulateUsesTheSameNodes) {
  const FresnelMedium gold(0.1338, 3.1062, 1), silver(0.05, 4.0, 1), copper(0.2, 3.6, 1);
  const auto rgb = [&](double c) {
    return std::array<double, 3>{gold.reflectance(c), silver.reflectance(c), copper.reflectance(c)};
  };
  const auto channels = tabulate_rgb(5, 4, rgb);
  const AlbedoGrid grid = make_albedo_grid(5, 4);
  EXPECT_EQ(tabulate_rgb(grid, rgb), channels);
  const std::vector<double> red = tabulate(5, 4, [&](double c) { return gold.reflectance(c); });
  EXPECT_EQ(tabulate(grid, [&](double c) { return gold.reflectance(c); }), red);
  ASSERT_EQ(red.size(), 20u);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 5; ++j) {
      const AlbedoQuadrature q = ggx_albedo_quadrature(j / 4.0, i / 3.0);
      EXPECT_EQ(red[i * 5 + j], integrate(q, [&](double c) { return gold.reflectance(c); }));
      EXPECT_NEAR(channels[0][i * 5 + j], red[i * 5 + j], 1e-15);
      EXPECT_NEAR(channels[2][i * 5 + j], integrate(q, [&](double c) { return copper.reflectance(c); }), 1e-15);
    }
  EXPECT_EQ(red[0], gold.reflectance(0.0));  // r = 0, μ = 0: the mirror at grazing
}

// ---- The quadrature's nodes against their first form ----------------------------------------------------
// The nodes as ggx_albedo_quadrature first built them, one ray at a time: ggx.h's VisibleNormals for every
// point, 24 bisections per ray cut-off. The batched build must give the same doubles: the compiled tables
// (and generated/) depend on their bits.
AlbedoQuadrature per_ray_quadrature(double mu, double r) {
  using V3 = ggx::Vec3<double>;
  const double a = r * r, sin_o = std::sqrt(std::max(0.0, 1 - mu * mu));
  const ggx::VisibleNormals<double> vn(V3{sin_o, 0, mu}, a);
  const auto cos_h = [&](V3 h) { return sin_o * h.x + mu * h.z; };
  const auto wi_z = [&](V3 h) { return 2 * cos_h(h) * h.z - mu; };
  const double g1o = ggx::g1_cos(mu, a);
  const GaussLegendre& g = gauss_legendre(32);
  AlbedoQuadrature q;
  for (int k = 0; k < 32; ++k) {
    const double phi = -0.5 * kPi + kPi * (k + 0.5) / 32, cp = std::cos(phi), sp = std::sin(phi);
    double lo = 0, hi = 1;
    for (int i = 0; i < 24 && mu != 0; ++i) {
      const double mid = 0.5 * (lo + hi);
      (wi_z(vn.normal(mid * cp, mid * sp)) > 0 ? lo : hi) = mid;
    }
    const double rho_cut = mu == 0 ? 1 : lo;
    for (int j = 0; j < 32; ++j) {
      const double u = 1 - g.x[j], rho = rho_cut * (1 - u * u * u);
      const V3 h = vn.normal(rho * cp, rho * sp);
      const double wz = wi_z(h);
      const double g2_over_g1 = wz > 0 ? 1 / (1 + ggx::lambda_cos(wz, a) * g1o) : 0;
      q.weight.push_back((2.0 / 32) * (g.w[j] * 3 * u * u) * rho_cut * rho * g2_over_g1);
      q.cos_h.push_back(std::clamp(cos_h(h), 0.0, 1.0));
    }
  }
  return q;
}

TEST(MicrofacetAlbedo, BatchedNodesAreThePerRayNodes) {
  // The shipped 32 x 32 grid's cells, E_avg's 64 Gauss-Legendre cosines, and the extremes.
  std::vector<double> mus{1e-12, 1e-6, 0.003, 0.5, 1.0}, rs{1e-3, 0.05, 0.5, 1.0};
  for (int j = 0; j < 32; ++j) mus.push_back(j / 31.0), rs.push_back(j / 31.0);
  for (double x : gauss_legendre(64).x) mus.push_back(x);
  long nodes = 0;
  for (double r : rs) {
    if (r == 0) continue;  // the mirror: one node, tested above
    for (double mu : mus) {
      const AlbedoQuadrature got = ggx_albedo_quadrature(mu, r), want = per_ray_quadrature(mu, r);
      ASSERT_EQ(got.weight.size(), want.weight.size());
      for (size_t n = 0; n < got.weight.size(); ++n, ++nodes) {
        ASSERT_EQ(got.weight[n], want.weight[n]) << "mu " << mu << " r " << r << " node " << n;
        ASSERT_EQ(got.cos_h[n], want.cos_h[n]) << "mu " << mu << " r " << r << " node " << n;
      }
    }
  }
  EXPECT_GT(nodes, 3000000);
}

}  // namespace
}  // namespace nk
