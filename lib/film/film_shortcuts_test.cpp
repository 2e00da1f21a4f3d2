// The RGB shortcuts for a film over a metal, each where it must agree with something computed independently
// here: the bare metal (d = 0; a film of the ambient's index), the phase-averaged incoherent sum (thick films),
// the monochromatic Airy sum (the Fourier series to all orders), the CIE 1931 tables (the Gaussian fits); and
// the report's first-exceeds search on a hand-made curve.
#include "film_shortcuts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "catalog.h"
#include "cheap_models.h"
#include "ciede2000.h"
#include "color_space.h"
#include "data_path.h"
#include "dataset.h"
#include "film_lut.h"
#include "test_support.h"

namespace nk {
namespace {

using C = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Fresnel amplitudes written out here, independently of thin_film.cpp: from medium a (index na, cosine ca)
// into b, Born & Wolf §1.5.2 with complex indices; cos θ_b from Snell, sin θ_b = n0 sin θ0 / n_b.
C cos_in(C n, double n0, double mu) { return std::sqrt(1.0 - (n0 * n0 * (1 - mu * mu)) / (n * n)); }
C rs(C na, C ca, C nb, C cb) { return (na * ca - nb * cb) / (na * ca + nb * cb); }
C rp(C na, C ca, C nb, C cb) { return (nb * ca - na * cb) / (nb * ca + na * cb); }

// The bare metal's unpolarised reflectance under an ambient n0.
double bare(C metal, double n0, double mu) {
  const C c0 = mu, c2 = cos_in(metal, n0, mu);
  return 0.5 * (std::norm(rs(n0, c0, metal, c2)) + std::norm(rp(n0, c0, metal, c2)));
}

// The incoherent sum over all reflections in a lossless film (powers added, phases averaged out):
// R = R01 + T01² R12 / (1 − R01 R12) per polarisation, T01 = 1 − R01 (Heavens 1955, §4.7).
double incoherent(double n0, double nf, C metal, double mu) {
  const C c0 = mu, c1 = cos_in(nf, n0, mu), c2 = cos_in(metal, n0, mu);
  auto sum = [](double r01, double r12) { return r01 + (1 - r01) * (1 - r01) * r12 / (1 - r01 * r12); };
  return 0.5 * (sum(std::norm(rs(n0, c0, nf, c1)), std::norm(rs(nf, c1, metal, c2))) +
                sum(std::norm(rp(n0, c0, nf, c1)), std::norm(rp(nf, c1, metal, c2))));
}

// A film and metal made up per channel: dispersive enough that a channel mix-up would show.
RgbFilm made_up(double n0, std::array<C, 3> film) {
  RgbFilm f;
  f.n0 = n0;
  f.lambda_nm = {630, 532, 465};
  f.film = film;
  f.substrate = {C(2.9, 3.3), C(2.5, 3.0), C(2.1, 2.7)};  // titanium-like
  return f;
}

TEST(ThreeWavelength, AtZeroThicknessIsTheBareMetalAtThoseWavelengths) {
  const RgbFilm f = made_up(1.0, {C(2.3, 0.01), C(2.45, 0.02), C(2.6, 0.05)});
  for (double mu : {1.0, 0.8, 0.5, 0.1}) {
    const Vec3 v = three_wavelength_rgb(f, mu, 0);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(v[c], bare(f.substrate[c], 1.0, mu), 1e-14) << "mu " << mu << " channel " << c;
  }
}

// On measured data, through an independent path: at d = 0 the three-wavelength film is cheap_models.h's
// bare-metal three-wavelength model (sample_ior, then FresnelMedium per channel) at the same 630, 532, 465 nm.
TEST(ThreeWavelength, AtZeroThicknessIsTheBareThreeWavelengthModel) {
  REQUIRE_DATA();
  const WavelengthGrid grid;
  auto on_grid = [&](const std::string& d) {
    return resample(load_dataset(test::data(d)), grid, Interpolation::wavelength, Extrapolation::error);
  };
  const Resampled ti = on_grid("nk/freesnell/ti.nk");
  const RgbFilm f = sample_film(film_spectrum(ti, on_grid("nk/refractiveindex/TiO2-Sarkar.yml"), grid, 1.0));
  for (double mu : {1.0, 0.5, 0.05}) {
    const Vec3 film = three_wavelength_rgb(f, mu, 0), bare = rgb_ior_fresnel(sample_ior(ti, grid), 1.0, mu);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(film[c], bare[c], 1e-13) << mu << " " << c;
  }
}

TEST(ThreeWavelength, SamplesTheSpectrumAtTheChannelWavelengths) {
  FilmSpectrum sp;
  for (int l = 360; l <= 830; ++l) {
    sp.lambda_nm.push_back(l);
    sp.film.emplace_back(2 + 0.001 * l, 0.0001 * l);
    sp.substrate.emplace_back(1 + 0.002 * l, 3 + 0.001 * l);
  }
  const RgbFilm f = sample_film(sp, {630, 532.5, 465});
  EXPECT_NEAR(f.film[0].real(), 2.63, 1e-12);
  EXPECT_NEAR(f.substrate[1].real(), 1 + 0.002 * 532.5, 1e-12);  // between grid points: linear
  EXPECT_NEAR(f.substrate[2].imag(), 3.465, 1e-12);
  EXPECT_THROW(sample_film(sp, {630, 532, 350}), std::invalid_argument);
}

// To all orders the series is the Airy sum itself (for a lossless film): checks C0, C_m and φ, s and p.
TEST(BelcourBarla, FourierSeriesToAllOrdersIsTheMonochromaticAirySum) {
  const C metal(2.5, 3.0);
  for (double nf : {1.46, 2.4})
    for (double mu : {1.0, 0.7, 0.3})
      for (double d : {0.0, 37.0, 180.0, 655.0}) {
        const double lambda = 532;
        const FourierTermsSP t = fourier_terms(1.0, nf, metal, lambda, mu);
        const double series =
            0.5 * (fourier_reflectance(t.s, lambda, d, 400) + fourier_reflectance(t.p, lambda, d, 400));
        EXPECT_NEAR(series, film_reflectance({1.0, nf, d, metal}, lambda, mu), 1e-12) << nf << " " << mu << " " << d;
      }
}

TEST(BelcourBarla, AFilmOfTheAmbientsIndexVanishes) {
  for (double n0 : {1.0, 1.33}) {
    const RgbFilm f = made_up(n0, {C(n0, 0), C(n0, 0), C(n0, 0)});
    const Mat3 m = bb_xyz_to_rgb(color_space("srgb"));
    for (double mu : {1.0, 0.5, 0.2})
      for (double d : {0.0, 120.0, 900.0})
        for (int orders : {2, 3}) {
          const Vec3 v = belcour_barla_rgb(f, m, mu, d, orders);
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(v[c], bare(f.substrate[c], n0, mu), 1e-12) << n0 << " " << mu << " " << d;
        }
  }
}

// Far beyond the observer's coherence length (OPD ≫ λ²/Δλ) every oscillating term is damped to nothing and the
// closed form is the incoherent sum; at d = 100 µm the Gaussians' factor is exp(−10⁴).
TEST(BelcourBarla, ThickFilmTendsToTheIncoherentSum) {
  const RgbFilm f = made_up(1.0, {C(1.46, 0), C(1.47, 0), C(1.48, 0)});
  const Mat3 m = bb_xyz_to_rgb(color_space("rec2020"));
  for (double mu : {1.0, 0.5, 0.15}) {
    const Vec3 v = belcour_barla_rgb(f, m, mu, 1e5, 3);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(v[c], incoherent(1.0, f.film[c].real(), f.substrate[c], mu), 1e-12) << mu << " " << c;
  }
  // ... and at 1 µm it is not yet (the fringes are still visible): the test above is not vacuous.
  const Vec3 near = belcour_barla_rgb(f, m, 1.0, 300, 3);
  EXPECT_GT(std::abs(near[1] - incoherent(1.0, 1.47, f.substrate[1], 1.0)), 1e-3);
}

TEST(BelcourBarla, PerfectReflectorIsWhite) {
  for (const char* space : {"srgb", "rec2020", "acescg"}) {
    const Vec3 w = mul(bb_xyz_to_rgb(color_space(space)), bb_sensitivity(0, 0));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[c], 1.0, 1e-12) << space;
  }
}

// The Fourier-domain sensitivities are the transforms of the wavelength-domain fits: integrate the fit against
// cos(2π x/λ + ψ) over wavelength (Simpson, 0.01 nm), independently of the closed form.
TEST(BelcourBarla, SensitivityIsTheFourierTransformOfTheFits) {
  for (double x : {0.0, 250.0, 1000.0, 2500.0})
    for (double psi : {0.0, 1.1}) {
      Vec3 sum{0, 0, 0};
      const double a = 250, b = 1500, h = 0.01;
      const int n = static_cast<int>((b - a) / h);
      for (int i = 0; i <= n; ++i) {
        const double l = a + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        const Vec3 s = bb_cmf_fit(l);
        for (int c = 0; c < 3; ++c) sum[c] += w * s[c] * std::cos(2 * kPi * x / l + psi);
      }
      const Vec3 s = bb_sensitivity(x, psi);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sum[c] * h / 3 * 1e-9 / 1.0685e-7, s[c], 1e-9) << "x " << x << " psi " << psi << " c " << c;
    }
}

// Belcour & Barla publish no accuracy figure for their fits. What they achieve against the CIE 1931 tables nkc
// integrates with, measured over 360-830 nm: within 0.014 at each function's peak (ȳ(555 nm) = 1.0135), and at
// worst 0.123 (x̄, at 576 nm), 0.084 (ȳ, 502 nm), 0.199 (z̄, 432 nm), about 12% of each peak: one symmetric Gaussian
// (in 1/λ) per lobe cannot follow the functions' asymmetric shoulders. The bounds below are those, rounded up, so a
// wrong constant or lobe fails.
TEST(BelcourBarla, GaussianFitsFollowTheCie1931Tables) {
  REQUIRE_DATA();
  const WavelengthGrid grid;
  const Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), grid,
                                         "D65", color_space("srgb"));
  const Observer& o = c.observer;
  auto at = [&](double l) { return static_cast<size_t>(l - grid.start_nm); };
  EXPECT_NEAR(bb_cmf_fit(600)[0], o.x[at(600)], 0.02);
  EXPECT_NEAR(bb_cmf_fit(555)[1], o.y[at(555)], 0.02);
  EXPECT_NEAR(bb_cmf_fit(445)[2], o.z[at(445)], 0.02);
  EXPECT_NEAR(bb_cmf_fit(445)[0], o.x[at(445)], 0.02);  // x̄'s blue lobe
  Vec3 worst{0, 0, 0};
  for (int i = 0; i < grid.size(); ++i) {
    const Vec3 f = bb_cmf_fit(grid.at(i));
    worst = {std::max(worst[0], std::abs(f[0] - o.x[i])), std::max(worst[1], std::abs(f[1] - o.y[i])),
             std::max(worst[2], std::abs(f[2] - o.z[i]))};
  }
  EXPECT_LT(worst[0], 0.13);
  EXPECT_LT(worst[1], 0.09);
  EXPECT_LT(worst[2], 0.21);
  EXPECT_GT(worst[2], 0.15);  // the measured shortfall is real: the bound is not loose by an order of magnitude
}

// Where the closed form's assumptions hold (a lossless film and a substrate of one index at every wavelength),
// what is left is its sensitivity fits (and their equal-energy white against D65's): it follows the exact
// integral far better than the three-wavelength sum does. A wrong phase or order weight would not.
TEST(BelcourBarla, FollowsTheExactIntegralForADispersionFreeFilm) {
  REQUIRE_DATA();
  const WavelengthGrid grid;
  const Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), grid,
                                         "D65", color_space("srgb"));
  FilmSpectrum sp;
  for (int i = 0; i < grid.size(); ++i)
    sp.lambda_nm.push_back(grid.at(i)), sp.film.emplace_back(1.8, 0), sp.substrate.emplace_back(1.5, 3.5);
  const RgbFilm f = sample_film(sp);
  const Mat3 m = bb_xyz_to_rgb(c.space);
  for (double mu : {1.0, 0.5}) {
    double bb_worst = 0, bb_mean = 0, naive_mean = 0;
    for (int d = 0; d <= 1000; d += 5) {
      const Vec3 exact = film_rgb(sp, c, mu, d);
      const double e = delta_e_rgb(belcour_barla_rgb(f, m, mu, d, 3), exact, c.space);
      bb_worst = std::max(bb_worst, e), bb_mean += e / 201,
      naive_mean += delta_e_rgb(three_wavelength_rgb(f, mu, d), exact, c.space) / 201;
    }
    // Measured: worst 3.41 / 3.33, mean 1.28 / 1.21 (μ = 1 / 0.5); three wavelengths mean 7.95 / 6.77.
    EXPECT_LT(bb_worst, 3.6) << mu;
    EXPECT_LT(bb_mean, 1.4) << mu;
    EXPECT_GT(naive_mean, 4 * bb_mean) << mu;
  }
}

TEST(F82Tint, ExactAtNormalIncidenceAndAtItsFitAngle) {
  REQUIRE_DATA();
  const WavelengthGrid grid;
  const Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), grid,
                                         "D65", color_space("srgb"));
  auto on_grid = [&](const std::string& d) {
    return resample(load_dataset(test::data(d)), grid, Interpolation::wavelength, Extrapolation::error);
  };
  const FilmSpectrum sp =
      film_spectrum(on_grid("nk/freesnell/ti.nk"), on_grid("nk/refractiveindex/TiO2-Sarkar.yml"), grid, 1.0);
  for (double d : {0.0, 80.0, 250.0}) {
    const Vec3 f0 = film_rgb(sp, c, 1, d), f82 = film_rgb(sp, c, kF82Mu, d), mid = film_rgb(sp, c, 0.5, d);
    const Vec3 a = film_f82_tint(sp, c, 1, d), b = film_f82_tint(sp, c, kF82Mu, d), m = film_f82_tint(sp, c, 0.5, d);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a[k], f0[k]) << d;
      EXPECT_NEAR(b[k], f82[k], 1e-12) << d;
    }
    EXPECT_GT(std::abs(m[0] - mid[0]) + std::abs(m[1] - mid[1]) + std::abs(m[2] - mid[2]), 1e-4)
        << "60 degrees is a prediction, not a fit point";
  }
}

TEST(CurveSummary, FirstExceedsInterpolatesTheCrossing) {
  const std::vector<double> d{0, 10, 20, 30, 40};
  const CurveSummary s = summarise_curve(d, {0.2, 0.6, 1.4, 0.8, 3.0});
  EXPECT_TRUE(s.exceeds);
  EXPECT_DOUBLE_EQ(s.first_exceeds_nm, 15);  // 10 + (1 − 0.6)/(1.4 − 0.6) · 10
  EXPECT_DOUBLE_EQ(s.mean, 6.0 / 5);
  EXPECT_EQ(s.max, 3.0);
  EXPECT_EQ(s.d_of_max_nm, 40);
  EXPECT_DOUBLE_EQ(s.fraction_above, 2.0 / 5);

  const CurveSummary below = summarise_curve(d, {0.2, 1.0, 0.9, 1.0, 0.1});  // touching 1 is not exceeding
  EXPECT_FALSE(below.exceeds);
  EXPECT_EQ(below.fraction_above, 0);
  EXPECT_EQ(below.max, 1.0);
  EXPECT_EQ(below.d_of_max_nm, 10);  // the first of equal maxima

  EXPECT_EQ(summarise_curve(d, {2, 0, 0, 0, 0}).first_exceeds_nm, 0);
  EXPECT_DOUBLE_EQ(summarise_curve(d, {0, 0, 0, 0, 2}, 0.5).first_exceeds_nm, 32.5);
  EXPECT_THROW(summarise_curve(d, {1, 2}), std::invalid_argument);
  EXPECT_THROW(summarise_curve({0, 20, 10}, {1, 2, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace nk
