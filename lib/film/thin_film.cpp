#include "thin_film.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nk {
namespace {

using C = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// A lossless film at its own critical angle (q_f = 0, possible only when n_f < n0) makes the Airy form
// 0/0 although r is finite there (r depends on q_f only through q_f², analytically), and near it the form
// loses ε/|q_f| to cancellation. Within δ of it we therefore use q_f = iδ instead: that costs
// O((k0 d δ)²) + O(ε/δ), at most 7e-11 in r for d ≤ 2 µm (tested).
constexpr double kCriticalStep = 1e-6;

// q = N cosθ = sqrt(N² − n0² sin²θ0) (Snell), written (N² − n0²) + (n0 cosθ0)²: exact for N = n0 and
// accurate at grazing incidence, where 1 − cos² would cancel.
C normal_component(C index, double n0, double q0) {
  const C q = std::sqrt((index * index - n0 * n0) + q0 * q0);
  // The principal root already has Im ≥ 0 when k ≥ 0; a negative zero imaginary part (lossless medium
  // past its critical angle) can flip it, so pick the decaying branch explicitly.
  return q.imag() < 0 ? -q : q;
}

// The film's q, stepped off its critical angle (kCriticalStep).
C film_component(C film, double n0, double q0) {
  const C q = normal_component(film, n0, q0);
  return std::abs(q) < kCriticalStep ? C(0, kCriticalStep) : q;
}

// Interface amplitudes from medium i into medium j: the Fresnel formulae, Born & Wolf, Principles of Optics
// §1.5.2 (§14.2 for absorbing media), written with q = N cosθ and ε = N² (p multiplied through by N_i N_j).
C fresnel_rs(C qi, C qj) { return (qi - qj) / (qi + qj); }
C fresnel_rp(C ei, C qi, C ej, C qj) { return (ej * qi - ei * qj) / (ej * qi + ei * qj); }
C fresnel_ts(C qi, C qj) { return 2.0 * qi / (qi + qj); }
C fresnel_tp(C ni, C ei, C qi, C nj, C ej, C qj) { return 2.0 * ni * nj * qi / (ej * qi + ei * qj); }

// exp(2iβ) = exp(i φ d) with φ = 4π q_f/λ; Im φ ≥ 0, so the factor never grows with d.
C round_trip(C phase_per_nm, double d) {
  const double decay = std::exp(-phase_per_nm.imag() * d), angle = phase_per_nm.real() * d;
  return {decay * std::cos(angle), decay * std::sin(angle)};
}

// Airy sum of all reflections in the film, Born & Wolf §1.6.4 (§14.4 for absorbing layers; Heavens, Optical
// Properties of Thin Solid Films, 1955):
// r = (r01 + r12 e^{2iβ}) / (1 + r01 r12 e^{2iβ}).
C airy(C r01, C r12, C e) { return (r01 + r12 * e) / (1.0 + r01 * r12 * e); }

// The same, squared magnitude only, with r01 r12 precomputed: no complex division on the LUT path, and the
// products written out because std::complex's operator* carries a NaN-recovery branch (C99 Annex G).
double airy_reflectance(C r01, C r12, C r0112, C e) {
  const double num_re = r01.real() + r12.real() * e.real() - r12.imag() * e.imag();
  const double num_im = r01.imag() + r12.real() * e.imag() + r12.imag() * e.real();
  const double den_re = 1 + r0112.real() * e.real() - r0112.imag() * e.imag();
  const double den_im = r0112.real() * e.imag() + r0112.imag() * e.real();
  return (num_re * num_re + num_im * num_im) / (den_re * den_re + den_im * den_im);
}

double clamp_cos(double cos_i) { return std::clamp(cos_i, 0.0, 1.0); }

}  // namespace

FilmAngleTerms film_angle_terms(double n0, C film, C substrate, double lambda_nm, double cos_i) {
  const double q0 = n0 * clamp_cos(cos_i);
  const C q1 = film_component(film, n0, q0);
  const C q2 = normal_component(substrate, n0, q0);
  const C e0 = n0 * n0, e1 = film * film, e2 = substrate * substrate;
  FilmAngleTerms t;
  t.r01s = fresnel_rs(q0, q1);
  t.r12s = fresnel_rs(q1, q2);
  t.r0112s = t.r01s * t.r12s;
  t.r01p = fresnel_rp(e0, q0, e1, q1);
  t.r12p = fresnel_rp(e1, q1, e2, q2);
  t.r0112p = t.r01p * t.r12p;
  t.phase_per_nm = 4 * kPi * q1 / lambda_nm;
  return t;
}

std::complex<double> film_round_trip(std::complex<double> phase_per_nm, double thickness_nm) {
  return round_trip(phase_per_nm, thickness_nm);
}

double reflectance_at(const FilmAngleTerms& t, double thickness_nm) {
  const C e = round_trip(t.phase_per_nm, thickness_nm);
  return 0.5 * (airy_reflectance(t.r01s, t.r12s, t.r0112s, e) + airy_reflectance(t.r01p, t.r12p, t.r0112p, e));
}

Amplitudes amplitudes_at(const FilmAngleTerms& t, double thickness_nm) {
  const C e = round_trip(t.phase_per_nm, thickness_nm);
  return {airy(t.r01s, t.r12s, e), airy(t.r01p, t.r12p, e)};
}

Amplitudes film_amplitudes(const FilmStack& s, double lambda_nm, double cos_i) {
  return amplitudes_at(film_angle_terms(s.n0, s.film, s.substrate, lambda_nm, cos_i), s.thickness_nm);
}

double film_reflectance(const FilmStack& s, double lambda_nm, double cos_i) {
  const Amplitudes r = film_amplitudes(s, lambda_nm, cos_i);
  return 0.5 * (std::norm(r.rs) + std::norm(r.rp));
}

// Transmission amplitude through the film, Born & Wolf §1.6.4: t = t01 t12 e^{iβ} / (1 + r01 r12 e^{2iβ}),
// and the transmitted power fraction Re(q2)/q0 |t|² for either polarisation (B&W §1.5.3, real n0 and N_s;
// for p this holds for the electric amplitude because |H| = N|E| in each medium).
PolarisedPower film_transmittance_sp(const FilmStack& s, double lambda_nm, double cos_i) {
  if (s.substrate.imag() != 0) throw std::invalid_argument("film_transmittance needs a non-absorbing substrate");
  const double q0 = s.n0 * clamp_cos(cos_i);
  if (q0 == 0) return {0, 0};
  const C n0 = s.n0, n1 = s.film, n2 = s.substrate;
  const C q1 = film_component(n1, s.n0, q0);
  const C q2 = normal_component(n2, s.n0, q0);
  const C e0 = n0 * n0, e1 = n1 * n1, e2 = n2 * n2;
  const C half = std::exp(C(0, 2 * kPi * s.thickness_nm / lambda_nm) * q1);  // e^{iβ}, one crossing
  const C full = half * half;
  const C ts = fresnel_ts(q0, q1) * fresnel_ts(q1, q2) * half / (1.0 + fresnel_rs(q0, q1) * fresnel_rs(q1, q2) * full);
  const C tp = fresnel_tp(n0, e0, q0, n1, e1, q1) * fresnel_tp(n1, e1, q1, n2, e2, q2) * half /
               (1.0 + fresnel_rp(e0, q0, e1, q1) * fresnel_rp(e1, q1, e2, q2) * full);
  const double flux = q2.real() / q0;  // ratio of normal energy fluxes per |E|², zero for an evanescent q2
  return {flux * std::norm(ts), flux * std::norm(tp)};
}

double film_transmittance(const FilmStack& s, double lambda_nm, double cos_i) {
  const PolarisedPower t = film_transmittance_sp(s, lambda_nm, cos_i);
  return 0.5 * (t.s + t.p);
}

std::vector<FilmAngleTerms> film_angle_terms(const FilmSpectrum& sp, double cos_i) {
  const size_t n = sp.lambda_nm.size();
  if (sp.film.size() != n || sp.substrate.size() != n)
    throw std::invalid_argument("FilmSpectrum: film, substrate and lambda_nm differ in length");
  std::vector<FilmAngleTerms> terms(n);
  for (size_t i = 0; i < n; ++i)
    terms[i] = film_angle_terms(sp.n0, sp.film[i], sp.substrate[i], sp.lambda_nm[i], cos_i);
  return terms;
}

std::vector<double> film_reflectance_spectrum(const FilmSpectrum& sp, double thickness_nm, double cos_i) {
  const std::vector<FilmAngleTerms> terms = film_angle_terms(sp, cos_i);
  std::vector<double> r(terms.size());
  for (size_t i = 0; i < terms.size(); ++i) r[i] = reflectance_at(terms[i], thickness_nm);
  return r;
}

}  // namespace nk
