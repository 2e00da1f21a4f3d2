#include "cheap_models.h"

#include <cmath>
#include <functional>

#include "ciede2000.h"

namespace nk {

Vec3 schlick(const Vec3& f0, double mu) {
  const double w = std::pow(1 - mu, 5);
  return {f0[0] + (1 - f0[0]) * w, f0[1] + (1 - f0[1]) * w, f0[2] + (1 - f0[2]) * w};
}

F82Tint fit_f82_tint(const Vec3& f0, const Vec3& f82) {
  F82Tint m{f0, f82, {}, {}};
  const Vec3 s = schlick(f0, kF82Mu);
  const double basis = kF82Mu * std::pow(1 - kF82Mu, 6);
  for (int c = 0; c < 3; ++c) m.tint[c] = f82[c] / s[c], m.a[c] = (s[c] - f82[c]) / basis;
  return m;
}

Vec3 f82_tint(const F82Tint& m, double mu) {
  const Vec3 s = schlick(m.f0, mu);
  const double basis = mu * std::pow(1 - mu, 6);
  return {s[0] - m.a[0] * basis, s[1] - m.a[1] * basis, s[2] - m.a[2] * basis};
}

RgbIor project_ior(const Resampled& nk, const Colorimetry& c) {
  Vec3 xn{0, 0, 0}, xk{0, 0, 0};
  for (size_t i = 0; i < nk.n.size(); ++i) {
    const double w[3] = {c.weights.x[i], c.weights.y[i], c.weights.z[i]};
    for (int j = 0; j < 3; ++j) xn[j] += nk.n[i] * w[j], xk[j] += nk.k[i] * w[j];
  }
  return {mul(c.xyz_to_rgb, xn), mul(c.xyz_to_rgb, xk)};
}

RgbIor sample_ior(const Resampled& nk, const WavelengthGrid& grid) {
  RgbIor r{};
  for (int c = 0; c < 3; ++c) {
    const double t = (kRgbWavelengthsNm[c] - grid.start_nm) / grid.step_nm;
    const int i = std::min(grid.size() - 2, static_cast<int>(t));
    const double u = t - i;
    r.n[c] = nk.n[i] + u * (nk.n[i + 1] - nk.n[i]);
    r.k[c] = nk.k[i] + u * (nk.k[i + 1] - nk.k[i]);
  }
  return r;
}

Vec3 rgb_ior_fresnel(const RgbIor& ior, double n0, double mu) {
  Vec3 f{};
  // A projected n can fall below zero in a channel (a spectrum is not a colour); clamp to a physical index.
  for (int c = 0; c < 3; ++c)
    f[c] = FresnelMedium(std::max(ior.n[c], 1e-3), std::max(ior.k[c], 0.0), n0).reflectance(mu);
  return f;
}

namespace {
// The angles the errors are taken at: θ = 0°, 0.5°, ..., 90°.
constexpr int kErrorAngles = 181;
double error_mu(int i) { return i == kErrorAngles - 1 ? 0.0 : std::cos(0.5 * i * M_PI / 180); }

// delta_e_rgb(model, exact) at every angle, with the exact values' CIELAB found once for the four models.
struct ExactLabs {
  Mat3 m;
  Vec3 white;
  std::vector<Lab> lab;
  ExactLabs(const std::vector<Vec3>& exact, const ColorSpace& s)
      : m(rgb_to_xyz(s)), white(xyz_from_chromaticity(s.white)) {
    for (const Vec3& v : exact) lab.push_back(of(v));
  }
  Lab of(const Vec3& rgb) const { return xyz_to_lab(mul(m, rgb), white); }
};

ModelError error_over_angle(const std::function<Vec3(double)>& model, const ExactLabs& exact) {
  ModelError e;
  for (int i = 0; i < kErrorAngles; ++i) {
    const double deg = 0.5 * i, de = ciede2000(exact.of(model(error_mu(i))), exact.lab[i]);
    e.mean_de += de;
    if (de > e.max_de) e.max_de = de, e.angle_of_max_deg = deg;
    if (deg <= 60) e.max_de_below_60 = std::max(e.max_de_below_60, de);
  }
  e.mean_de /= kErrorAngles;
  return e;
}
}  // namespace

CheapModels evaluate_cheap_models(const std::vector<FresnelMedium>& media, const Resampled& nk, const Colorimetry& c,
                                  const WavelengthGrid& grid, double n0) {
  CheapModels m;
  // Every angle in one block call: each angle's value is the one spectral_rgb gives it alone.
  std::vector<double> mus(kErrorAngles);
  for (int i = 0; i < kErrorAngles; ++i) mus[i] = error_mu(i);
  std::vector<Vec3> exact(kErrorAngles);
  spectral_rgb_block(media, c, mus.data(), kErrorAngles, exact.data());
  const ExactLabs labs(exact, c.space);
  const Vec3 f0 = exact[0];
  m.f82 = fit_f82_tint(f0, spectral_rgb(media, c, kF82Mu));
  m.projected = project_ior(nk, c);
  m.sampled = sample_ior(nk, grid);
  m.schlick_error = error_over_angle([&](double mu) { return schlick(f0, mu); }, labs);
  m.f82_error = error_over_angle([&](double mu) { return f82_tint(m.f82, mu); }, labs);
  m.projected_error = error_over_angle([&](double mu) { return rgb_ior_fresnel(m.projected, n0, mu); }, labs);
  m.sampled_error = error_over_angle([&](double mu) { return rgb_ior_fresnel(m.sampled, n0, mu); }, labs);
  return m;
}

}  // namespace nk
