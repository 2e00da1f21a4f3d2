// Exact reflectance of one thin film on a semi-infinite substrate (a measured metal or a dielectric),
// summing all multiple reflections inside the film with their phases: the Airy formula.
//
//   ambient, real index n0 | film N_f = n_f + i k_f, thickness d | substrate N_s = n + i k
//
// r = (r01 + r12 e^{2iβ}) / (1 + r01 r12 e^{2iβ}), Born & Wolf, Principles of Optics §1.6.4 and §14.4.
//
// Conventions, shared by every function here:
// - Time dependence exp(−iωt): a plane wave is exp(i(k·r − ωt)), so N = n + ik with k ≥ 0 absorbs, and the
//   film's round-trip factor is exp(+2iβ), β = 2π d N_f cosθ_f / λ, with |exp(2iβ)| ≤ 1.
// - Normal components q_j = N_j cosθ_j = sqrt(N_j² − n0² sin²θ0) (Snell: N sinθ is the same in every layer),
//   on the branch Im q_j ≥ 0: transmitted and evanescent waves decay away from the interface they leave.
// - p amplitudes use Born & Wolf's convention, r_p = (N_j cosθ_i − N_i cosθ_j)/(N_j cosθ_i + N_i cosθ_j),
//   so r_p = −r_s at normal incidence, as in fresnel.h. Reflectances do not depend on this choice.
// - λ is the vacuum wavelength in nm, d ≥ 0 in nm, cos_i the cosine of the angle of incidence in the
//   ambient, clamped to [0, 1]. At grazing incidence (cos_i = 0) R = 1, as in FresnelMedium.
// - A lossless film exactly at (or within ~1e-6 in q_f of) its own critical angle, n_f = n0 sinθ0, is a
//   removable 0/0 of the Airy form; it is stepped off and stays accurate to ~1e-10 in r (thin_film.cpp).
#pragma once
#include <complex>
#include <vector>

namespace nk {

struct FilmStack {
  double n0;                       // ambient, real
  std::complex<double> film;       // n_f + i k_f
  double thickness_nm;             // d ≥ 0
  std::complex<double> substrate;  // n + i k
};

struct Amplitudes {
  std::complex<double> rs, rp;  // complex reflection amplitudes, p in Born & Wolf's convention
};

// Everything about one (wavelength, angle) that does not depend on d: the two interfaces' Fresnel amplitudes
// and the film's phase rate. Varying d then costs one complex exponential and a few multiplies.
struct FilmAngleTerms {
  std::complex<double> r01s, r12s, r0112s;  // ambient→film, film→substrate, and their product (s)
  std::complex<double> r01p, r12p, r0112p;  // the same for p
  std::complex<double> phase_per_nm;        // 4π q_f / λ: exp(2iβ) = exp(i · phase_per_nm · d)
};

// The d-independent terms for one wavelength and angle.
FilmAngleTerms film_angle_terms(double n0, std::complex<double> film, std::complex<double> substrate, double lambda_nm,
                                double cos_i);

// The round-trip phase factor exp(i phase_per_nm d) that reflectance_at uses (an exp and a sincos).
std::complex<double> film_round_trip(std::complex<double> phase_per_nm, double thickness_nm);

// Unpolarised R = (|r_s|² + |r_p|²)/2 from precomputed terms, in real arithmetic (the LUT hot path).
double reflectance_at(const FilmAngleTerms& terms, double thickness_nm);

// Complex amplitudes from precomputed terms.
Amplitudes amplitudes_at(const FilmAngleTerms& terms, double thickness_nm);

Amplitudes film_amplitudes(const FilmStack& stack, double lambda_nm, double cos_i);

// Unpolarised reflectance, computed from film_amplitudes (complex division), independently of reflectance_at.
double film_reflectance(const FilmStack& stack, double lambda_nm, double cos_i);

struct PolarisedPower {
  double s, p;  // fractions of the incident power, per polarisation
};

// Transmittance into a non-absorbing substrate (imag(substrate) must be 0, else std::invalid_argument),
// T = Re(q_s)/q_0 |t|² per polarisation, from the Airy sum of transmission amplitudes (not from 1 − R). The
// film may absorb: 1 − R − T is then its absorptance. Zero past the substrate's critical angle and at grazing.
PolarisedPower film_transmittance_sp(const FilmStack& stack, double lambda_nm, double cos_i);
double film_transmittance(const FilmStack& stack, double lambda_nm, double cos_i);  // (T_s + T_p)/2

// The indices of film and substrate on a wavelength grid (e.g. the CIE 360–830 nm, 1 nm grid).
struct FilmSpectrum {
  std::vector<std::complex<double>> film, substrate;
  std::vector<double> lambda_nm;
  double n0 = 1;
};

// The d-independent terms at every grid wavelength for one angle; throws std::invalid_argument when the
// three vectors differ in length.
std::vector<FilmAngleTerms> film_angle_terms(const FilmSpectrum& spectrum, double cos_i);

// R(λ) at every grid wavelength for one thickness and angle. For a table over many thicknesses, call
// film_angle_terms(spectrum, cos_i) once per angle and reflectance_at per thickness instead.
std::vector<double> film_reflectance_spectrum(const FilmSpectrum& spectrum, double thickness_nm, double cos_i);

}  // namespace nk
