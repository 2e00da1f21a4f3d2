#include "rough_tables.h"

#include <algorithm>
#include <cmath>

#include "ciede2000.h"
#include "lut.h"

namespace nk {

Vec3 lut_at(const std::vector<Vec3>& lut, AngleParam p, double cos_theta) {
  const double c = std::clamp(cos_theta, 0.0, 1.0), last = static_cast<double>(lut.size() - 1);
  const double t = p == AngleParam::cos_theta ? (1 - c) * last : std::acos(c) * (2 / M_PI) * last;
  const size_t i = std::min(static_cast<size_t>(t), lut.size() - 2);
  const double f = t - static_cast<double>(i);
  const Vec3 &a = lut[i], &b = lut[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

AlbedoTables albedo_tables(const Recipe& r) { return albedo_tables(make_albedo_grid(r.rough_mu, r.rough_r), 1); }

AlbedoTables albedo_tables(const AlbedoGrid& grid, int threads) {
  const AlbedoTable t = make_albedo_table(grid, threads);
  return {t.mu_count, t.r_count, t.e, t.e_avg};
}

namespace {

// E_F of one cell: Σ_n weight_n lut_at(cos_h_n) per channel, each channel one sequential sum in node order
// (tabulate_rgb's sums, without its std::function).
Vec3 cell_e_f(const AlbedoQuadrature& q, const std::vector<Vec3>& lut, AngleParam p) {
  double s0 = 0, s1 = 0, s2 = 0;
  for (size_t n = 0; n < q.weight.size(); ++n) {
    const Vec3 f = lut_at(lut, p, q.cos_h[n]);
    const double w = q.weight[n];
    s0 += w * f[0], s1 += w * f[1], s2 += w * f[2];
  }
  return {s0, s1, s2};
}

// F_avg per wavelength, hemispherical_average's 64-node sum with the wavelengths side by side (the loop over them
// vectorises; each is still one sequential sum over the nodes).
std::vector<double> f_avg_per_wavelength(const std::vector<FresnelMedium>& media) {
  const GaussLegendre& g = gauss_legendre(64);
  std::vector<double> sum(media.size(), 0.0);
  for (size_t i = 0; i < g.x.size(); ++i) {
    const double w = g.w[i], x = g.x[i];
    for (size_t l = 0; l < media.size(); ++l)
      sum[l] += w * FresnelMedium::reflectance(media[l].eta2_re, media[l].eta2_im, x) * x;
  }
  for (double& v : sum) v *= 2;
  return sum;
}

// The RGB F_avg: the exact integral at the 64 nodes (one spectral pass for the three channels), then each
// channel's sum as hemispherical_average forms it.
Vec3 f_avg_rgb(const std::vector<FresnelMedium>& media, const Colorimetry& c) {
  const GaussLegendre& g = gauss_legendre(64);
  std::vector<Vec3> rgb(g.x.size());
  spectral_rgb_block(media, c, g.x.data(), static_cast<int>(g.x.size()), rgb.data());
  Vec3 f;
  for (int ch = 0; ch < 3; ++ch) {
    size_t i = 0;
    f[ch] = hemispherical_average_of([&](double) { return rgb[i++][ch]; }, 64);
  }
  return f;
}

}  // namespace

RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo) {
  RoughTables t;
  t.e_f.reserve(grid.cells.size());
  for (const AlbedoQuadrature& q : grid.cells) t.e_f.push_back(cell_e_f(q, lut, r.param));
  t.f_avg = f_avg_rgb(media, c);
  // Kulla-Conty's F_ms is not linear in F: per wavelength first, then the colour integral.
  const std::vector<double> f_avg_l = f_avg_per_wavelength(media);
  for (int i = 0; i < albedo.r_count; ++i) {
    const double e_avg = albedo.e_avg[i];
    Vec3 xyz{0, 0, 0};
    for (size_t l = 0; l < media.size(); ++l) {
      const double f = kulla_conty_fms(f_avg_l[l], e_avg);
      xyz[0] += f * c.weights.x[l], xyz[1] += f * c.weights.y[l], xyz[2] += f * c.weights.z[l];
    }
    t.f_ms.push_back(mul(c.xyz_to_rgb, xyz));
    t.f_ms_rgb.push_back(
        {kulla_conty_fms(t.f_avg[0], e_avg), kulla_conty_fms(t.f_avg[1], e_avg), kulla_conty_fms(t.f_avg[2], e_avg)});
    t.f_ms_de.push_back(delta_e_rgb(t.f_ms.back(), t.f_ms_rgb.back(), c.space));
  }
  return t;
}

}  // namespace nk
