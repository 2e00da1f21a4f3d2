// Statistics of rendered images shared by the integrator tests: region means, per-pixel variance from two
// independent renders, and the block test that two sets of renders converge to the same image.
#pragma once
#include <vector>

#include "image.h"

namespace nkr::test {

// Mean of channel-averaged pixels over the rectangle [x0, x1) × [y0, y1).
inline double region_mean(const Image& img, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const V3 v = img.at(x, y);
      sum += (v.x + v.y + v.z) / 3;
    }
  return sum / ((x1 - x0) * (y1 - y0));
}

// Per-pixel variance of one render, estimated from two independent renders a, b: E[(a − b)²] / 2.
inline double pixel_variance(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = a.at(x, y)[c] - b.at(x, y)[c];
        sum += d * d / 2;
      }
  return sum / (3.0 * (x1 - x0) * (y1 - y0));
}

// The mean over the b × b blocks of an n × n image of (mean_p − mean_q)² / (var_p + var_q), each side's block
// mean taken over its renders and its variance the sample variance over them divided by their count. Each
// term is about F(1, 2k − 2)-distributed (mean 1.5 for k = 4); a bias of a few per cent gives tens.
inline double block_chi2(const std::vector<Image>& p, const std::vector<Image>& q, int n, int b) {
  auto stats = [&](const std::vector<Image>& r, int x, int y, double& var) {
    const double k = static_cast<double>(r.size());
    double sum = 0, sum2 = 0;
    for (const Image& img : r) {
      const double m = region_mean(img, x, y, x + b, y + b);
      sum += m, sum2 += m * m;
    }
    const double mean = sum / k;
    var = (sum2 / k - mean * mean) / (k - 1);
    return mean;
  };
  double chi2 = 0;
  int blocks = 0;
  for (int y = 0; y < n; y += b)
    for (int x = 0; x < n; x += b, ++blocks) {
      double vp, vq;
      const double mp = stats(p, x, y, vp), mq = stats(q, x, y, vq);
      chi2 += (mp - mq) * (mp - mq) / (vp + vq + 1e-10);
    }
  return chi2 / blocks;
}

}  // namespace nkr::test
