#include "lut.h"

#include <algorithm>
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
  Vec3 v;
  spectral_rgb_block(media, c, &cos_theta, 1, &v);
  return v;
}

// Built twice, for AVX2 (4 doubles a vector) and the baseline (SSE2, 2), the one the CPU runs chosen at load time.
// AVX2 without FMA: no multiply-add is contracted, so both give the same bits.
__attribute__((target_clones("avx2", "default"))) void spectral_rgb_block(const std::vector<FresnelMedium>& media,
                                                                          const Colorimetry& c, const double* cos_theta,
                                                                          int count, Vec3* out) {
  const double* wx = c.weights.x.data();
  const double* wy = c.weights.y.data();
  const double* wz = c.weights.z.data();
  for (int b0 = 0; b0 < count; b0 += kRgbBlock) {
    // kRgbBlock angles side by side: the loop over them vectorises, and each angle's X, Y, Z stays one sequential
    // sum over the wavelengths (lanes past `count` repeat the last angle and are dropped).
    double cs[kRgbBlock], x[kRgbBlock] = {}, y[kRgbBlock] = {}, z[kRgbBlock] = {};
    const int n = std::min(kRgbBlock, count - b0);
    for (int b = 0; b < kRgbBlock; ++b) cs[b] = cos_theta[b0 + std::min(b, n - 1)];
    for (size_t l = 0; l < media.size(); ++l) {
      const double er = media[l].eta2_re, ei = media[l].eta2_im, wxl = wx[l], wyl = wy[l], wzl = wz[l];
      for (int b = 0; b < kRgbBlock; ++b) {
        const double r = FresnelMedium::reflectance(er, ei, cs[b]);
        x[b] += r * wxl, y[b] += r * wyl, z[b] += r * wzl;
      }
    }
    for (int b = 0; b < n; ++b) out[b0 + b] = mul(c.xyz_to_rgb, Vec3{x[b], y[b], z[b]});
  }
}

std::vector<Vec3> compile_lut(const std::vector<FresnelMedium>& media, const Colorimetry& c, AngleParam p, int n,
                              int threads) {
  std::vector<Vec3> lut(static_cast<size_t>(n));
  std::vector<double> cos_theta(lut.size());
  for (int i = 0; i < n; ++i) cos_theta[static_cast<size_t>(i)] = lut_cos_theta(p, i, n);
  // Each entry is one sequential sum, so the split over threads (in blocks of angles) cannot change a bit of it.
  const size_t blocks = (lut.size() + kRgbBlock - 1) / kRgbBlock;
  parallel_for(blocks, threads, [&](size_t k) {
    const size_t b0 = k * kRgbBlock;
    spectral_rgb_block(media, c, &cos_theta[b0], static_cast<int>(std::min<size_t>(kRgbBlock, lut.size() - b0)),
                       &lut[b0]);
  });
  return lut;
}

}  // namespace nk
