#include "lut.h"

#include <cmath>
#include "parallel.h"

namespace nk {

double lut_cos_theta(AngleParam p, int i, int n) {
  const double u = static_cast<double>(i) / (n - 1);
  if (p == AngleParam::cos_theta) return 1 - u;
  return i == n - 1 ? 0.0 : std::cos(u * M_PI / 2);
}

std::vector<FresnelMedium> media_on_grid(const Resampled& nk, double ambient_ior) {
  std::vector<FresnelMedium> m;
  m.reserve(nk.n.size());
  for (size_t i = 0; i < nk.n.size(); ++i) m.emplace_back(nk.n[i], nk.k[i], ambient_ior);
  return m;
}

Vec3 spectral_rgb(const std::vector<FresnelMedium>& media, const Colorimetry& c, double cos_theta) {
  const double* wx = c.weights.x.data();
  const double* wy = c.weights.y.data();
  const double* wz = c.weights.z.data();
  double x = 0, y = 0, z = 0;
  for (size_t i = 0; i < media.size(); ++i) {
    const double r = media[i].reflectance(cos_theta);
    x += r * wx[i], y += r * wy[i], z += r * wz[i];
  }
  return mul(c.xyz_to_rgb, Vec3{x, y, z});
}

std::vector<Vec3> compile_lut(const std::vector<FresnelMedium>& media, const Colorimetry& c, AngleParam p, int n,
                              int threads) {
  std::vector<Vec3> lut(n);
  // Each entry is one sequential sum, so the split over threads cannot change a bit of the result.
  parallel_for(static_cast<size_t>(n), threads,
               [&](size_t i) { lut[i] = spectral_rgb(media, c, lut_cos_theta(p, static_cast<int>(i), n)); });
  return lut;
}

}  // namespace nk
