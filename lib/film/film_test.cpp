// Thin-film reflectance: limits, energy conservation, classic coatings, and agreement with an independent
// characteristic-matrix computation.
#include "thin_film.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fresnel.h"

namespace nk {
namespace {

using C = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Indices standing in for measured data near 550 nm (the physics tests need values, not datasets).
const C kSilver(0.13, 3.1), kTitanium(2.0, 3.0), kGold(0.43, 2.45), kGlass(1.52, 0), kSilicon(4.08, 0.04);
const C kTiO2(2.5, 0.01), kSiO2(1.46, 0), kMgF2(1.38, 0);

const std::vector<double> kCosines = {1.0, 0.9, 0.7, 0.5, 0.3, 0.1, 0.02};

// ---- Independent reference: the characteristic matrix of one layer (Born & Wolf §1.6.2–1.6.3, Macleod,
// Thin-Film Optical Filters §2.2), with cosines from Snell's sines rather than the library's q = sqrt(N² −
// n0² sin²θ0). p uses B&W's TM admittance cosθ/N, whose reflection ratio is B&W's r_p convention.

C snell_cos(C index, double n0, double cos_i) {
  const C sin_j = n0 * std::sqrt(1 - cos_i * cos_i) / index;
  return std::sqrt(1.0 - sin_j * sin_j);
}

C sinc(C z) { return z == 0.0 ? C(1) : std::sin(z) / z; }

enum class Pol { s, p };

C matrix_r(const FilmStack& st, double lambda_nm, double cos_i, Pol pol) {
  const C n[3] = {st.n0, st.film, st.substrate};
  C cs[3], adm[3];
  for (int j = 0; j < 3; ++j) {
    cs[j] = snell_cos(n[j], st.n0, cos_i);
    adm[j] = pol == Pol::s ? n[j] * cs[j] : cs[j] / n[j];
  }
  const double k0d = 2 * kPi * st.thickness_nm / lambda_nm;
  const C beta = k0d * n[1] * cs[1];
  const C i(0, 1);
  // sin β / adm1 = k0 d (N1 cos1 / adm1) sinc β, regular where cos1 = 0.
  const C m11 = std::cos(beta), m22 = m11;
  const C m12 = -i * k0d * (n[1] * cs[1] / adm[1]) * sinc(beta), m21 = -i * adm[1] * std::sin(beta);
  const C b = m11 + m12 * adm[2], c = m21 + m22 * adm[2];
  return (adm[0] * b - c) / (adm[0] * b + c);
}

// Worst errors are recorded in the test XML (--gtest_output=xml) in a readable exponent form.
std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);
  return buf;
}

double bare(C substrate, double n0, double cos_i) {
  return fresnel_reference(substrate.real(), substrate.imag(), n0, cos_i);
}

TEST(Film, ZeroThicknessIsBareInterface) {
  // At d = 0 the Airy form (r01 + r12)/(1 + r01 r12) equals r02 algebraically; only rounding separates them.
  double worst = 0;
  for (double n0 : {1.0, 1.33})
    for (C film : {kTiO2, kSiO2, kTitanium})
      for (C sub : {kSilver, kTitanium, kGold, kGlass, kSilicon})
        for (double c : kCosines) {
          const double r = film_reflectance({n0, film, 0.0, sub}, 550, c);
          worst = std::max(worst, std::abs(r - bare(sub, n0, c)));
        }
  EXPECT_LT(worst, 1e-14);  // 6.7e-16 measured: a few ulps from the extra divisions of the Airy form
  RecordProperty("max_abs_error", sci(worst));
}

TEST(Film, MatchingAmbientIsBareInterface) {
  // N_f = n0: q_f = q_0 exactly (see normal_component), r01 = 0 and the film is only a phase.
  double worst = 0;
  for (double n0 : {1.0, 1.33})
    for (double d : {0.0, 10.0, 137.0, 1000.0})
      for (C sub : {kSilver, kTitanium, kGlass})
        for (double c : kCosines) {
          const double r = film_reflectance({n0, C(n0, 0), d, sub}, 480, c);
          worst = std::max(worst, std::abs(r - bare(sub, n0, c)));
        }
  EXPECT_LT(worst, 1e-14);
  RecordProperty("max_abs_error", sci(worst));
}

TEST(Film, LosslessStackConservesEnergy) {
  struct Case {
    double n0;
    C film, sub;
  };
  const Case cases[] = {{1.0, kMgF2, kGlass},
                        {1.0, C(2.35, 0), kGlass},
                        {1.33, kSiO2, kSilicon.real()},
                        {1.5, C(1.0, 0), C(1.5, 0)},  // air gap between glasses: frustrated total reflection past 41.8°
                        {1.5, C(1.6, 0), C(1.0, 0)}};  // total reflection at the substrate past 41.8°: T = 0, R = 1
  double worst = 0, max_t = 0;
  for (const Case& k : cases)
    for (double d : {0.0, 50.0, 123.4, 800.0})
      for (double c : kCosines)
        for (double lambda = 380; lambda <= 780; lambda += 20) {
          const FilmStack st{k.n0, k.film, d, k.sub};
          const Amplitudes r = film_amplitudes(st, lambda, c);
          const PolarisedPower t = film_transmittance_sp(st, lambda, c);
          worst = std::max({worst, std::abs(std::norm(r.rs) + t.s - 1), std::abs(std::norm(r.rp) + t.p - 1)});
          max_t = std::max(max_t, t.s);
        }
  EXPECT_LT(worst, 5e-14);  // 6e-15 measured (rounding, magnified by Re(q_s)/q_0)
  RecordProperty("max_abs_error", sci(worst));
  EXPECT_GT(max_t, 0.9);  // transmission is really computed, not zero
}

TEST(Film, TransmittanceRejectsAbsorbingSubstrate) {
  EXPECT_THROW(film_transmittance({1.0, kSiO2, 100, kSilver}, 550, 1), std::invalid_argument);
}

TEST(Film, QuarterWaveCancelsReflection) {
  // n_f = sqrt(n0 n_s), d = λ0/(4 n_f): the two reflections meet in antiphase with equal amplitude.
  const double lambda0 = 550;
  for (double n0 : {1.0, 1.33})
    for (double ns : {1.52, 2.0, 4.0}) {
      const double nf = std::sqrt(n0 * ns);
      const FilmStack st{n0, C(nf, 0), lambda0 / (4 * nf), C(ns, 0)};
      EXPECT_LT(film_reflectance(st, lambda0, 1), 1e-12) << n0 << " " << ns;
      EXPECT_GT(film_reflectance(st, 400, 1), 1e-4);  // only at λ0: away from it some reflection returns
    }
}

TEST(Film, HalfWaveFilmIsAbsentee) {
  // d = λ0/(2 n_f): e^{2iβ} = 1 at normal incidence, so the stack reflects as the bare substrate.
  const double lambda0 = 550;
  for (double nf : {1.38, 1.8, 2.5})
    for (C sub : {kGlass, kSilver, kTitanium}) {
      const FilmStack st{1.0, C(nf, 0), lambda0 / (2 * nf), sub};
      EXPECT_NEAR(film_reflectance(st, lambda0, 1), bare(sub, 1.0, 1), 1e-13);
      EXPECT_GT(std::abs(film_reflectance(st, 0.75 * lambda0, 1) - bare(sub, 1.0, 1)), 1e-3);
    }
}

TEST(Film, MatchesCharacteristicMatrix) {
  struct Case {
    double n0;
    C film, sub;
  };
  const Case cases[] = {{1.0, kTiO2, kTitanium}, {1.0, kSiO2, kSilver}, {1.33, kTitanium, kGold},
                        {1.0, kGold, kSilicon},  {1.0, kMgF2, kGlass},  {1.5, C(1.0, 0), kSilver}};
  double worst = 0;
  for (const Case& k : cases)
    for (double d : {1.0, 35.0, 120.0, 333.3, 1500.0})
      for (double c : kCosines)
        for (double lambda : {380.0, 550.0, 730.0}) {
          const FilmStack st{k.n0, k.film, d, k.sub};
          const Amplitudes r = film_amplitudes(st, lambda, c);
          worst = std::max({worst, std::abs(r.rs - matrix_r(st, lambda, c, Pol::s)),
                            std::abs(r.rp - matrix_r(st, lambda, c, Pol::p))});
        }
  EXPECT_LT(worst, 1e-12);  // 1.5e-13 measured, at the thickest films (rounding of a large phase β)
  RecordProperty("max_amplitude_error", sci(worst));
}

TEST(Film, ThickAbsorbingFilmHidesSubstrate) {
  // exp(2iβ) must decay for k_f > 0: a 2 µm titanium film is opaque, so silver below it is invisible.
  for (double c : kCosines)
    EXPECT_NEAR(film_reflectance({1.0, kTitanium, 2000, kSilver}, 550, c), bare(kTitanium, 1.0, c), 1e-13);
}

TEST(Film, CriticalAngleInsideFilmIsAccurate) {
  // n0 = 1.25, n_f = 0.75 at cos θ0 = 0.8: n0 sinθ0 = n_f, so q_f = 0 exactly and the Airy form is 0/0; a
  // hair away it cancels catastrophically. The library steps off (kCriticalStep); the matrix form needs no
  // step. Up to 6.6e-11 measured.
  const double at = 0.8;
  for (double c : {at, std::nextafter(at, 0.0), std::nextafter(at, 1.0), at - 1e-10, at + 1e-10, at - 1e-6})
    for (double d : {10.0, 200.0, 2000.0})
      for (double lambda : {360.0, 550.0}) {
        const FilmStack st{1.25, C(0.75, 0), d, kSilver};
        const Amplitudes r = film_amplitudes(st, lambda, c);
        EXPECT_LT(std::abs(r.rs - matrix_r(st, lambda, c, Pol::s)), 5e-10) << c << " " << d;
        EXPECT_LT(std::abs(r.rp - matrix_r(st, lambda, c, Pol::p)), 5e-10) << c << " " << d;
      }
}

TEST(Film, NegativeZeroAbsorptionIsLossless) {
  // k = −0.0 (a sign a parser or an interpolation can leave) must not select the growing evanescent branch.
  for (double d : {50.0, 400.0}) {
    const double plus = film_reflectance({1.5, C(1.0, 0.0), d, kGlass}, 550, 0.5);
    EXPECT_EQ(film_reflectance({1.5, C(1.0, -0.0), d, kGlass}, 550, 0.5), plus);
    EXPECT_LT(plus, 1);  // frustrated total reflection: some light tunnels through the gap
  }
}

TEST(Film, GrazingIncidenceReflectsFully) {
  for (C film : {kTiO2, C(1.0, 0)})  // C(1, 0) = ambient: q_0 = q_f = 0, the degenerate corner
    for (C sub : {kSilver, kGlass, C(1.0, 0)}) EXPECT_EQ(film_reflectance({1.0, film, 100, sub}, 550, 0), 1.0);
}

TEST(Film, ReflectanceIsBounded) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double n0 = 1 + u(rng);
    const C film(0.05 + 3 * u(rng), u(rng) < 0.5 ? 0 : 4 * u(rng));
    const C sub(0.05 + 5 * u(rng), u(rng) < 0.3 ? 0 : 10 * u(rng));
    const FilmStack st{n0, film, 2000 * u(rng) * u(rng), sub};
    const Amplitudes r = film_amplitudes(st, 360 + 470 * u(rng), u(rng));
    const double rs = std::norm(r.rs), rp = std::norm(r.rp);
    ASSERT_TRUE(std::isfinite(rs) && std::isfinite(rp)) << i;
    worst = std::max({worst, rs, rp});
  }
  EXPECT_LE(worst, 1 + 1e-13);  // rounding reaches 1 + 5e-15
  RecordProperty("max_polarised_r_minus_1", sci(worst - 1));
  EXPECT_GT(worst, 0.99);  // the sample reaches strongly reflecting stacks
}

FilmSpectrum synthetic_spectrum() {
  // Smooth stand-ins for measured tables on the CIE grid: a weakly dispersive oxide on a Drude-like metal.
  FilmSpectrum sp;
  sp.n0 = 1.0;
  for (int l = 360; l <= 830; ++l) {
    const double x = (l - 360) / 470.0;
    sp.lambda_nm.push_back(l);
    sp.film.emplace_back(2.6 - 0.3 * x, 0.02 * (1 - x));
    sp.substrate.emplace_back(0.15 + 0.5 * x * x, 1.8 + 4 * x);
  }
  return sp;
}

TEST(Film, FastPathMatchesDirect) {
  const FilmSpectrum sp = synthetic_spectrum();
  double worst = 0;
  for (double c : kCosines) {
    const std::vector<FilmAngleTerms> terms = film_angle_terms(sp, c);
    for (double d : {0.0, 7.5, 90.0, 410.0, 1999.0}) {
      const std::vector<double> spectrum = film_reflectance_spectrum(sp, d, c);
      for (size_t i = 0; i < sp.lambda_nm.size(); ++i) {
        const double direct = film_reflectance({sp.n0, sp.film[i], d, sp.substrate[i]}, sp.lambda_nm[i], c);
        worst = std::max({worst, std::abs(reflectance_at(terms[i], d) - direct), std::abs(spectrum[i] - direct)});
      }
    }
  }
  EXPECT_LT(worst, 1e-13);
  RecordProperty("max_abs_error", sci(worst));
}

TEST(Film, SpectrumRejectsMismatchedLengths) {
  FilmSpectrum sp = synthetic_spectrum();
  sp.substrate.pop_back();
  EXPECT_THROW(film_reflectance_spectrum(sp, 100, 1), std::invalid_argument);
}

}  // namespace
}  // namespace nk
