// What RGB renderers use instead of the exact spectral integral for a film over a metal, so that the report
// can measure what each costs against it (film_lut.h's film_rgb):
// - the Airy sum at three wavelengths, one per channel (the naive RGB renderer);
// - Belcour & Barla 2017's spectrally antialiased closed form, with 2 or 3 reflection orders;
// - the F82-tint "metal with a tinted edge" fitted per thickness.
// And the summary the report prints: where a ΔE00 curve first exceeds a threshold.
#pragma once
#include <array>
#include <complex>
#include <vector>

#include "lut.h"
#include "thin_film.h"

namespace nk {

// ---- Three wavelengths ---------------------------------------------------------------------------------

// A film and its substrate reduced to one wavelength per RGB channel: the indices at λ_c, linearly
// interpolated on the spectrum's grid (the same 630, 532, 465 nm as cheap_models.h's sample_ior).
struct RgbFilm {
  double n0 = 1;
  std::array<double, 3> lambda_nm{};
  std::array<std::complex<double>, 3> film{}, substrate{};
};
RgbFilm sample_film(const FilmSpectrum&, const std::array<double, 3>& lambda_nm = {630, 532, 465});

// R_c = the exact Airy reflectance at λ_c, taken as channel c's value: what an RGB renderer computes
// when it runs the thin-film formula once per channel with per-channel indices.
Vec3 three_wavelength_rgb(const RgbFilm&, double mu, double d_nm);

// ---- Belcour & Barla 2017 ------------------------------------------------------------------------------

// The Airy reflectance of one polarisation as a Fourier series in the round-trip phase Φ (Belcour & Barla,
// "A Practical Extension to Microfacet Theory for the Modeling of Varying Iridescence", SIGGRAPH 2017, §4):
//   R(Φ) = C0 + 2 Σ_{m≥1} C_m cos(mΦ),  C0 = R01 + R_s,  C_m = (R_s − T01) ρ^m,
//   R_s = T01² R12 / (1 − ρ²),  ρ = sqrt(R01 R12),  T01 = 1 − R01,  Φ = 2π OPD/λ + φ,
// with OPD = 2 n_f d cosθ_f and φ = arg r10 + arg r12. Exact (all orders) for a lossless film below its
// critical angle, where r10 = −r01 is real and t01 t10 = T01.
struct FourierTerms {
  double c0, c1;      // C0 and C_1 (C_m = C_1 ρ^{m−1})
  double rho;         // ρ
  double phase;       // φ, radians
  double opd_per_nm;  // OPD / d = 2 n_f cosθ_f (dimensionless)
};
struct FourierTermsSP {
  FourierTerms s, p;
};
// Terms at one angle for a film of real index n_f (the model has no absorbing film: any k_f is ignored)
// over a substrate n + ik, from an ambient n0 < n_f.
FourierTermsSP fourier_terms(double n0, double film_n, std::complex<double> substrate, double lambda_nm, double mu);

// The series summed to `orders` at one wavelength (monochromatic: no spectral averaging), for the tests.
double fourier_reflectance(const FourierTerms&, double lambda_nm, double d_nm, int orders);

// Belcour & Barla's Gaussian fits of the CIE 1931 x̄ ȳ z̄ (their supplemental code; x̄ has two lobes) in the
// Fourier domain: S(x, ψ) = ∫ cos(2π x ν + ψ) s(ν) dν over frequency ν = 1/λ, for an optical path x in nm,
// normalised by their 1.0685e-7 (∫ ȳ dλ in metres), so that S(0, 0) ≈ (1, 1, 1): equal-energy white.
Vec3 bb_sensitivity(double opd_nm, double shift);
// The same fits as functions of wavelength, s(1/λ)/λ² (what they approximate x̄(λ), ȳ(λ), z̄(λ) by).
Vec3 bb_cmf_fit(double lambda_nm);

// XYZ of the fits' white S(0, 0) → linear RGB of `space`: Bradford from that white to the space's, so that a
// perfect reflector is (1, 1, 1), as the LUT maps its illuminant's white (Colorimetry::xyz_to_rgb).
Mat3 bb_xyz_to_rgb(const ColorSpace& space);

// The closed form with orders m = 1..orders (MaterialX and glTF's KHR_materials_iridescence keep 2, the
// paper's code and Cycles 3), as RGB renderers run it: channel c uses the indices at λ_c (RgbFilm, film
// k ignored) for its Fresnel terms, and row c of xyz_to_rgb applied to the XYZ sensitivities.
//   R_c = Σ_{s,p} ½ [C0 + Σ_m 2 C_m S_c(m OPD, m φ)],  S_c = (xyz_to_rgb · S_xyz)_c.
Vec3 belcour_barla_rgb(const RgbFilm&, const Mat3& xyz_to_rgb, double mu, double d_nm, int orders);

// ---- F82-tint ------------------------------------------------------------------------------------------

// The film forced into a bare-metal model, one fit per thickness: F0 = the exact colour at μ = 1, the tint
// fitted to the exact colour at μ = 1/7 (cheap_models.h), then evaluated at μ. At μ = 1 it returns F0,
// exact by construction.
Vec3 film_f82_tint(const FilmSpectrum&, const Colorimetry&, double mu, double d_nm);

// ---- Summaries -----------------------------------------------------------------------------------------

// A ΔE00 curve over thickness: where it first exceeds `threshold` (linear interpolation between the last
// sample at or below and the first above; d[0] if the curve starts above), its mean and maximum.
struct CurveSummary {
  bool exceeds = false;
  double first_exceeds_nm = 0;  // meaningful when exceeds
  double mean = 0, max = 0, d_of_max_nm = 0;
  double fraction_above = 0;  // the share of the samples above threshold
};
// d ascending, the same length as de (≥ 1), else std::invalid_argument.
CurveSummary summarise_curve(const std::vector<double>& d_nm, const std::vector<double>& de, double threshold = 1);

}  // namespace nk
