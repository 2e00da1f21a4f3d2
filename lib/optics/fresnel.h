// Exact unpolarised Fresnel reflectance at a smooth interface from a real ambient index n0 into n + ik.
#pragma once
#include <algorithm>
#include <cmath>
#include <complex>

namespace nk {

// Reference form with complex arithmetic (Born & Wolf, Principles of Optics, §1.5 and §14.2):
// cosθt = sqrt(1 − sin²θi/η²) on the principal branch, η = (n + ik)/n0.
inline double fresnel_reference(double n, double k, double n0, double cos_i) {
  using C = std::complex<double>;
  const C eta = C(n, k) / n0;
  const double sin2 = std::max(0.0, 1 - cos_i * cos_i);
  const C cos_t = std::sqrt(C(1.0) - sin2 / (eta * eta));
  const C rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const C rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

// The same reflectance in real arithmetic, with everything that depends only on the wavelength hoisted:
// with η² = (n² − k²)/n0² + i 2nk/n0² and a + ib = sqrt(η² − sin²θ), (pbrt-v3 §8.2.1, FrConductor)
//   Rs = (a² + b² + cos² − 2a cos)/(a² + b² + cos² + 2a cos),
//   Rp = Rs (cos²(a² + b²) + sin⁴ − 2a cos sin²)/(cos²(a² + b²) + sin⁴ + 2a cos sin²).
// Dielectrics (k = 0) are included: under total internal reflection a = 0 and R = 1.
struct FresnelMedium {
  double eta2_re, eta2_im;  // η²
  FresnelMedium(double n, double k, double n0) : eta2_re((n * n - k * k) / (n0 * n0)), eta2_im(2 * n * k / (n0 * n0)) {}

  double reflectance(double cos_i) const { return reflectance(eta2_re, eta2_im, cos_i); }

  // The formula itself, without branches (selects instead), so that loops over angles or wavelengths calling it
  // vectorise; every caller gets the same operations in the same order, so the same bits.
  static double reflectance(double eta2_re, double eta2_im, double cos_i) {
    const double c2 = cos_i * cos_i, sin2 = 1 - c2;
    const double t0 = eta2_re - sin2;
    const double a2b2 = std::sqrt(t0 * t0 + eta2_im * eta2_im);
    const double h = 0.5 * (a2b2 + t0);
    const double a = std::sqrt(0.0 < h ? h : 0.0);  // std::max(0.0, h), NaN included
    const double t1 = a2b2 + c2, t2 = 2 * a * cos_i;
    const double rs = (t1 - t2) / (t1 + t2);
    const double t3 = c2 * a2b2 + sin2 * sin2, t4 = t2 * sin2;
    const double rp = rs * (t3 - t4) / (t3 + t4);
    return t1 + t2 == 0 ? 1.0 : 0.5 * (rs + rp);  // η = 1 at grazing incidence: the limit of R as θ → 90° is 1
  }
};

// A dielectric interface, relative index η = n_t/n_i > 0, cos_i ≥ 0 on the incident side (Born & Wolf §1.5,
// the real-index case of fresnel_reference): 1 under total internal reflection. A template so that the
// renderer's float arithmetic uses the same formula as the compiler's double.
template <typename T>
T fresnel_dielectric(T cos_i, T eta) {
  const T sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1;
  const T cos_t = std::sqrt(1 - sin2_t);
  const T rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return T(0.5) * (rs * rs + rp * rp);
}

// Normal incidence, ((n − n0)² + k²)/((n + n0)² + k²): the quantity FreeSnell's R(th=0) column tabulates.
inline double fresnel_normal(double n, double k, double n0 = 1) {
  return ((n - n0) * (n - n0) + k * k) / ((n + n0) * (n + n0) + k * k);
}

}  // namespace nk
