#include "film_shortcuts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cheap_models.h"
#include "color_space.h"
#include "film_lut.h"
#include "numbers.h"

namespace nk {
namespace {

using C = std::complex<double>;

// One Gaussian lobe of a sensitivity over frequency ν (1/m): Belcour & Barla's (val, pos, var).
struct Lobe {
  double val, pos, var;
};
// Their fits of CIE 1931 x̄ (two lobes: 595 nm and the 446 nm bump), ȳ and z̄, and their normalisation.
constexpr Lobe kX[2] = {{5.4856e-13, 1.6810e+06, 4.3278e+09}, {9.7470e-14, 2.2399e+06, 4.5282e+09}};
constexpr Lobe kY = {4.4201e-13, 1.7953e+06, 9.3046e+09};
constexpr Lobe kZ = {5.2481e-13, 2.2084e+06, 6.6121e+09};
constexpr double kNorm = 1.0685e-7;

// ∫ cos(2π x ν + ψ) s(ν) dν for s(ν) = (val/√2) exp(−(ν − pos)²/(4 var)) and x in metres: the Fourier
// transform of a Gaussian (their code writes the 2π x as `phase`).
double lobe_fourier(const Lobe& g, double x_m, double shift) {
  const double phase = 2 * kPi * x_m;
  return g.val * std::sqrt(2 * kPi * g.var) * std::cos(g.pos * phase + shift) * std::exp(-g.var * phase * phase);
}

// s(ν) at ν = 1/λ, times |dν/dλ| = 1/λ², λ in metres: the lobe as a function of wavelength.
double lobe_spectral(const Lobe& g, double lambda_m) {
  const double nu = 1 / lambda_m;
  return g.val / std::sqrt(2.0) * std::exp(-(nu - g.pos) * (nu - g.pos) / (4 * g.var)) / (lambda_m * lambda_m);
}

// Linear interpolation of v at λ on the ascending grid `lambda`.
C at_wavelength(const std::vector<double>& lambda, const std::vector<C>& v, double l) {
  if (lambda.size() < 2 || !(l >= lambda.front() && l <= lambda.back()))
    throw std::invalid_argument("sample_film: " + std::to_string(l) + " nm is outside the spectrum's grid");
  const size_t i = std::min<size_t>(
      lambda.size() - 2, static_cast<size_t>(std::upper_bound(lambda.begin(), lambda.end(), l) - lambda.begin()) - 1);
  const double u = (l - lambda[i]) / (lambda[i + 1] - lambda[i]);
  return v[i] + u * (v[i + 1] - v[i]);
}

// One polarisation's series terms from the interface amplitudes r01, r12 (r10 = −r01: lossless film).
FourierTerms series_terms(C r01, C r12, double opd_per_nm) {
  const double r01_2 = std::norm(r01), r12_2 = std::norm(r12), t = 1 - r01_2;
  const double rho = std::sqrt(r01_2 * r12_2);
  const double rs = t * t * r12_2 / (1 - rho * rho);
  return {r01_2 + rs, (rs - t) * rho, rho, std::arg(-r01) + std::arg(r12), opd_per_nm};
}

}  // namespace

RgbFilm sample_film(const FilmSpectrum& sp, const std::array<double, 3>& lambda_nm) {
  RgbFilm f;
  f.n0 = sp.n0;
  f.lambda_nm = lambda_nm;
  for (int c = 0; c < 3; ++c) {
    f.film[c] = at_wavelength(sp.lambda_nm, sp.film, lambda_nm[c]);
    f.substrate[c] = at_wavelength(sp.lambda_nm, sp.substrate, lambda_nm[c]);
  }
  return f;
}

Vec3 three_wavelength_rgb(const RgbFilm& f, double mu, double d_nm) {
  Vec3 v;
  for (int c = 0; c < 3; ++c)
    v[c] = reflectance_at(film_angle_terms(f.n0, f.film[c], f.substrate[c], f.lambda_nm[c], mu), d_nm);
  return v;
}

FourierTermsSP fourier_terms(double n0, double film_n, C substrate, double lambda_nm, double mu) {
  const FilmAngleTerms t = film_angle_terms(n0, film_n, substrate, lambda_nm, mu);
  // phase_per_nm = 4π q_f/λ = 2π (OPD/d)/λ, with q_f = n_f cosθ_f real for a lossless film.
  const double opd_per_nm = t.phase_per_nm.real() * lambda_nm / (2 * kPi);
  return {series_terms(t.r01s, t.r12s, opd_per_nm), series_terms(t.r01p, t.r12p, opd_per_nm)};
}

double fourier_reflectance(const FourierTerms& t, double lambda_nm, double d_nm, int orders) {
  const double phi = 2 * kPi * t.opd_per_nm * d_nm / lambda_nm + t.phase;
  double r = t.c0, cm = t.c1;
  for (int m = 1; m <= orders; ++m, cm *= t.rho) r += 2 * cm * std::cos(m * phi);
  return r;
}

Vec3 bb_sensitivity(double opd_nm, double shift) {
  const double x = opd_nm * 1e-9;
  return {(lobe_fourier(kX[0], x, shift) + lobe_fourier(kX[1], x, shift)) / kNorm, lobe_fourier(kY, x, shift) / kNorm,
          lobe_fourier(kZ, x, shift) / kNorm};
}

Vec3 bb_cmf_fit(double lambda_nm) {
  const double l = lambda_nm * 1e-9;
  return {lobe_spectral(kX[0], l) + lobe_spectral(kX[1], l), lobe_spectral(kY, l), lobe_spectral(kZ, l)};
}

Mat3 bb_xyz_to_rgb(const ColorSpace& space) {
  return mul(inverse(rgb_to_xyz(space)), bradford(bb_sensitivity(0, 0), xyz_from_chromaticity(space.white)));
}

Vec3 belcour_barla_rgb(const RgbFilm& f, const Mat3& xyz_to_rgb, double mu, double d_nm, int orders) {
  Vec3 v{};
  for (int c = 0; c < 3; ++c) {
    const FourierTermsSP sp = fourier_terms(f.n0, f.film[c].real(), f.substrate[c], f.lambda_nm[c], mu);
    for (const FourierTerms* t : {&sp.s, &sp.p}) {
      // m = 0 is the DC term C0 (weight 1, S_c(0, 0) = 1 by bb_xyz_to_rgb); m ≥ 1 come in ± pairs (weight 2).
      double r = 0, cm = t->c0;
      for (int m = 0; m <= orders; ++m) {
        const Vec3 s = bb_sensitivity(m * t->opd_per_nm * d_nm, m * t->phase);
        const double s_c = xyz_to_rgb[c][0] * s[0] + xyz_to_rgb[c][1] * s[1] + xyz_to_rgb[c][2] * s[2];
        r += (m == 0 ? 1 : 2) * cm * s_c;
        cm = m == 0 ? t->c1 : cm * t->rho;
      }
      v[c] += 0.5 * r;
    }
  }
  return v;
}

Vec3 film_f82_tint(const FilmSpectrum& sp, const Colorimetry& c, double mu, double d_nm) {
  return f82_tint(fit_f82_tint(film_rgb(sp, c, 1, d_nm), film_rgb(sp, c, kF82Mu, d_nm)), mu);
}

CurveSummary summarise_curve(const std::vector<double>& d, const std::vector<double>& de, double threshold) {
  if (d.empty() || d.size() != de.size())
    throw std::invalid_argument("summarise_curve: thickness and ΔE00 samples differ in number or are empty");
  if (!std::is_sorted(d.begin(), d.end())) throw std::invalid_argument("summarise_curve: thicknesses must ascend");
  CurveSummary s;
  s.max = de[0], s.d_of_max_nm = d[0];
  double sum = 0;
  long above = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    sum += de[i];
    above += de[i] > threshold;
    if (de[i] > s.max) s.max = de[i], s.d_of_max_nm = d[i];
    if (!s.exceeds && de[i] > threshold) {
      s.exceeds = true;
      s.first_exceeds_nm = i == 0 ? d[0] : d[i - 1] + (threshold - de[i - 1]) / (de[i] - de[i - 1]) * (d[i] - d[i - 1]);
    }
  }
  s.mean = sum / static_cast<double>(d.size());
  s.fraction_above = static_cast<double>(above) / static_cast<double>(d.size());
  return s;
}

}  // namespace nk
