// The compensation comparison with metals whose answers are known: a white metal (F = 1), constant greys,
// and the F82-tint closed form against numerical integration. Monte Carlo checks use fixed seeds and state
// their tolerance in standard errors or, for the Kulla-Conty approximation, as the measured difference.
#include "compensation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ggx_albedo.h"

namespace nk {
namespace {

const ColorSpace& srgb() {
  static const ColorSpace s = color_space("srgb");
  return s;
}

// A metal whose reflectance is `value(l)` at every angle on `n` wavelengths, each channel the plain mean of
// the spectrum (so a constant spectrum c is RGB (c, c, c) exactly, and F0 = F_avg = c per wavelength).
CompensationMetal constant_metal(std::vector<double> values) {
  const size_t n = values.size();
  double mean = 0;
  for (double v : values) mean += v / n;
  return spectral_metal(
      n, [values](size_t l, double) { return values[l]; },
      [](const std::vector<double>& s) {
        double m = 0;
        for (double v : s) m += v;
        m /= s.size();
        return Vec3{m, m, m};
      },
      Vec3{mean, mean, mean}, Vec3{0, 0, 0});
}

const CompensationRow& row(const CompensationResult& r, const std::string& method) {
  for (const auto& w : r.rows)
    if (w.method == method) return w;
  throw std::runtime_error("no row " + method);
}

TEST(Compensation, MethodsInOrderWalkFirst) {
  const auto& m = compensation_methods();
  ASSERT_EQ(m.size(), 8u);
  EXPECT_EQ(m[0], "walk (truth)");
  const CompensationResult r = compare_compensation(constant_metal({0.7}), 0.5, srgb(), {100, 1});
  ASSERT_EQ(r.rows.size(), m.size());
  for (size_t k = 0; k < m.size(); ++k) EXPECT_EQ(r.rows[k].method, m[k]);
}

// F ≡ 1: every compensation restores all the energy; single scattering alone keeps E (0.307 at r = 1, μ = 1).
TEST(Compensation, WhiteMetalEveryCompensatedMethodGivesOne) {
  const CompensationMetal white = constant_metal({1.0});
  for (double r : {0.25, 0.5, 0.75, 1.0}) {
    SCOPED_TRACE("r = " + std::to_string(r));
    const CompensationResult res = compare_compensation(white, r, srgb(), {2000, 3});
    EXPECT_EQ(res.walks_absorbed, 0);
    for (const auto& w : res.rows) {
      SCOPED_TRACE(w.method);
      for (int ch = 0; ch < 3; ++ch) {
        if (w.method == "none") {
          EXPECT_NEAR(w.albedo_normal[ch], ggx_albedo(1, r), 1e-12);
          EXPECT_NEAR(w.albedo_hemispherical[ch], res.e_avg, 1e-12);
        } else {
          // The walk: every walk escapes with weight Π 1 = 1, so its mean is 1 up to rounding.
          EXPECT_NEAR(w.albedo_normal[ch], 1, 1e-12);
          EXPECT_NEAR(w.albedo_hemispherical[ch], 1, 1e-12);
        }
      }
      if (w.method != "none") {
        EXPECT_LT(std::max(w.de_normal, w.de_hemispherical), 1e-6);
      }
    }
    EXPECT_NEAR(res.walk_se_normal[0], 0, 1e-12);  // no variance at all
  }
  const CompensationResult r1 = compare_compensation(white, 1, srgb(), {100, 1});
  EXPECT_NEAR(row(r1, "none").albedo_normal[0], 0.307, 5e-4);  // the figure
  EXPECT_NEAR(r1.e_avg, 0.409, 2e-3);
}

// 2∫F μ dμ of F0 + (1 − F0)(1 − μ)^5 − a μ (1 − μ)^6 is F0 + (1 − F0)/21 − a/126: against a midpoint rule,
// written apart from hemispherical_average, and against hemispherical_average (exact for this degree-8 integrand).
TEST(Compensation, F82TintClosedFormMatchesNumericalIntegration) {
  const Vec3 f0{1.0615, 0.5620, 0.05}, a{0.5237, -0.3115, 0.9};
  const Vec3 closed = f82_tint_f_avg(f0, a), schlick = schlick_f_avg(f0);
  for (int ch = 0; ch < 3; ++ch) {
    auto F = [&](double mu) { return f0[ch] + (1 - f0[ch]) * std::pow(1 - mu, 5) - a[ch] * mu * std::pow(1 - mu, 6); };
    const int n = 200000;
    double midpoint = 0;
    for (int i = 0; i < n; ++i) {
      const double mu = (i + 0.5) / n;
      midpoint += 2 * F(mu) * mu / n;
    }
    EXPECT_NEAR(closed[ch], midpoint, 1e-9);
    EXPECT_NEAR(closed[ch], hemispherical_average(F, 8), 1e-13);
    EXPECT_NEAR(schlick[ch] - closed[ch], a[ch] / 126, 1e-15);  // a = 0 is Schlick
  }
  EXPECT_NEAR(f82_tint_f_avg({0.3, 0.3, 0.3}, {0, 0, 0})[0], 0.3 + 0.7 / 21, 1e-15);
}

// Grey and constant on every wavelength, F_ms per wavelength is the same number everywhere: the spectral
// Kulla-Conty term equals the RGB one (the model is linear only in this case).
TEST(Compensation, GreyConstantSpectralFmsEqualsRgbFavg) {
  const CompensationMetal grey = constant_metal({0.5, 0.5, 0.5, 0.5, 0.5});
  for (double r : {0.25, 0.5, 0.75, 1.0}) {
    const CompensationResult res = compare_compensation(grey, r, srgb(), {200, 1});
    const CompensationRow &s = row(res, "kc_fms_spectral"), &g = row(res, "kc_favg_rgb");
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(s.albedo_normal[ch], g.albedo_normal[ch], 1e-14);
      EXPECT_NEAR(s.albedo_hemispherical[ch], g.albedo_hemispherical[ch], 1e-14);
      // F constant: F0, Schlick's and F82's averages (a = 0) are all 0.5 + small; F0 is exact here.
      EXPECT_NEAR(row(res, "kc_favg_f0").albedo_normal[ch], g.albedo_normal[ch], 1e-14);
    }
  }
}

// Two wavelengths, 0.95 and 0.3, seen as one grey: F_ms is convex in F_avg, so the spectral term is above
// the one from the RGB mean. This is the difference the report measures for real metals.
TEST(Compensation, MixedSpectrumSpectralFmsExceedsRgbFms) {
  const CompensationMetal mixed = constant_metal({0.95, 0.3});
  const CompensationResult res = compare_compensation(mixed, 1, srgb(), {200, 1});
  const double spectral = row(res, "kc_fms_spectral").albedo_hemispherical[0],
               rgb = row(res, "kc_favg_rgb").albedo_hemispherical[0];
  const double e_avg = res.e_avg;
  const double want = (1 - e_avg) * (0.5 * (kulla_conty_fms(0.95, e_avg) + kulla_conty_fms(0.3, e_avg)) -
                                     kulla_conty_fms(0.625, e_avg));
  EXPECT_GT(spectral, rgb);
  EXPECT_NEAR(spectral - rgb, want, 1e-12);
}

// The walk (exact for the Smith microsurface) against Kulla-Conty for a constant F = 0.8 at r = 1 (α = 1),
// where the approximation is at its worst. KC's F_ms assumes every bounce after the first escapes with the
// single-scatter probability E_avg (0.409 here); on the microsurface, light that has bounced once escapes
// more easily, so the walk makes fewer bounces and loses less. Measured with these seeds and 200000 walks
// (standard errors 3e-4): walk 0.6189 vs KC 0.5897 at μ = 1 (KC low by 0.029, 4.7 %), 0.6581 vs 0.6207
// hemispherical (low by 0.037, 5.7 %). Tolerance: KC below the walk by 0.015 to 0.05.
TEST(Compensation, WalkAgainstKullaContyConstantGreyAtRoughnessOne) {
  const CompensationMetal grey = constant_metal({0.8});
  const CompensationResult res = compare_compensation(grey, 1, srgb(), {200000, 11});
  const CompensationRow &walk = res.rows[0], &kc = row(res, "kc_fms_spectral"), &turquin = row(res, "turquin_f0");
  std::printf(
      "F = 0.8, r = 1: walk %.4f +- %.4f (mu = 1), %.4f +- %.4f (hemispherical); Kulla-Conty %.4f, %.4f; Turquin %.4f, "
      "%.4f\n",
      walk.albedo_normal[0], res.walk_se_normal[0], walk.albedo_hemispherical[0], res.walk_se_hemispherical[0],
      kc.albedo_normal[0], kc.albedo_hemispherical[0], turquin.albedo_normal[0], turquin.albedo_hemispherical[0]);
  EXPECT_LT(res.walk_se_normal[0], 1e-3);
  EXPECT_LT(res.walk_se_hemispherical[0], 1e-3);
  for (double diff :
       {walk.albedo_normal[0] - kc.albedo_normal[0], walk.albedo_hemispherical[0] - kc.albedo_hemispherical[0]}) {
    EXPECT_GT(diff, 0.015);
    EXPECT_LT(diff, 0.05);
  }
  // With F constant every KC variant is the same (F0 = F_avg = F); single scattering alone is 0.8 E.
  EXPECT_NEAR(row(res, "kc_favg_f0").albedo_normal[0], kc.albedo_normal[0], 1e-12);
  EXPECT_NEAR(row(res, "none").albedo_normal[0], 0.8 * res.e_normal, 1e-12);
}

// The walk's single-scatter part is the quadrature's: with F = c the mean of c^bounces, whose first term
// c P(1) should be c E(μ). With c → 0 only single bounces count: check P(1) = E(1, r) through a tiny c.
TEST(Compensation, WalkSingleBounceFractionIsTheQuadratureAlbedo) {
  const double c = 1e-6;
  for (double r : {0.5, 1.0}) {
    const CompensationResult res = compare_compensation(constant_metal({c}), r, srgb(), {100000, 5});
    const double p1 = res.rows[0].albedo_normal[0] / c, e = res.e_normal;
    const double se = std::sqrt(e * (1 - e) / 100000);  // binomial
    EXPECT_NEAR(p1, e, 4 * se) << "r = " << r;
  }
}

TEST(Compensation, DeterministicAndIndependentOfTheMetal) {
  const CompensationResult a = compare_compensation(constant_metal({0.6}), 0.75, srgb(), {3000, 2});
  const CompensationResult b = compare_compensation(constant_metal({0.6}), 0.75, srgb(), {3000, 2});
  for (size_t k = 0; k < a.rows.size(); ++k)
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_EQ(a.rows[k].albedo_normal[ch], b.rows[k].albedo_normal[ch]);
      EXPECT_EQ(a.rows[k].albedo_hemispherical[ch], b.rows[k].albedo_hemispherical[ch]);
    }
  // Another seed gives other walks.
  const CompensationResult c = compare_compensation(constant_metal({0.6}), 0.75, srgb(), {3000, 9});
  EXPECT_NE(a.rows[0].albedo_hemispherical[0], c.rows[0].albedo_hemispherical[0]);
}

TEST(Compensation, RejectsBadArguments) {
  EXPECT_THROW(compare_compensation(constant_metal({0.5}), 1.5, srgb(), {}), std::invalid_argument);
  EXPECT_THROW(compare_compensation(constant_metal({0.5}), 0.5, srgb(), {1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace nk
