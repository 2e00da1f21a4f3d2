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

AlbedoTables albedo_tables(const Recipe& r) {
  const AlbedoTable t = make_albedo_table(r.rough_mu, r.rough_r);
  return {t.mu_count, t.r_count, t.e, t.e_avg};
}

RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo) {
  RoughTables t;
  const auto e_f = tabulate_rgb(grid, [&](double cos_h) { return lut_at(lut, r.param, cos_h); });
  for (size_t i = 0; i < e_f[0].size(); ++i) t.e_f.push_back({e_f[0][i], e_f[1][i], e_f[2][i]});
  for (int ch = 0; ch < 3; ++ch)
    t.f_avg[ch] = hemispherical_average([&](double mu) { return spectral_rgb(media, c, mu)[ch]; });
  // Kulla-Conty's F_ms is not linear in F: per wavelength first, then the colour integral.
  std::vector<double> f_avg_l(media.size());
  for (size_t l = 0; l < media.size(); ++l)
    f_avg_l[l] = hemispherical_average([&](double mu) { return media[l].reflectance(mu); });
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
