#include "image_compare.h"

#include <cmath>

namespace nkr {

double rmse(const Image& a, const Image& ref) {
  double se = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) se += (a.rgb[i] - ref.rgb[i]) * static_cast<double>(a.rgb[i] - ref.rgb[i]);
  return std::sqrt(se / a.rgb.size());
}

double relative_mse(const Image& a, const Image& ref) {
  double s = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = a.rgb[i] - ref.rgb[i], r = ref.rgb[i];
    s += d * d / (r * r + 0.01);
  }
  return s / a.rgb.size();
}

Image crop_grid(const std::vector<const Image*>& images, Crop c, int zoom, int gap) {
  const int cw = c.w * zoom, ch = c.h * zoom, n = static_cast<int>(images.size());
  Image out{n * cw + (n - 1) * gap, ch, {}};
  out.rgb.assign(static_cast<size_t>(out.width) * out.height * 3, 0.0f);
  for (int k = 0; k < n; ++k)
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x) {
        const int sx = std::min(images[k]->width - 1, c.x + x / zoom),
                  sy = std::min(images[k]->height - 1, c.y + y / zoom);
        const V3 v = images[k]->at(sx, sy);
        float* p = &out.rgb[(static_cast<size_t>(y) * out.width + k * (cw + gap) + x) * 3];
        p[0] = v.x, p[1] = v.y, p[2] = v.z;
      }
  return out;
}

double loglog_slope(const std::vector<double>& n, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace nkr
