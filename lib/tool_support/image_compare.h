// Comparing renders with a reference: error metrics and the zoomed-crop grid of the sampler comparison.
#pragma once
#include <string>
#include <vector>

#include "image.h"

namespace nkr {

double rmse(const Image& a, const Image& ref);
// Relative MSE, mean of (a − ref)² / (ref² + 0.01) over pixels and channels (Rousselle et al. 2011).
double relative_mse(const Image& a, const Image& ref);

struct Crop {
  int x = 0, y = 0, w = 64, h = 64;
};

// The same crop of each image, magnified `zoom` times (nearest neighbour), side by side in one row with
// `gap` black pixels between them.
Image crop_grid(const std::vector<const Image*>& images, Crop c, int zoom, int gap);

// Least-squares slope of log(error) against log(n): −0.5 for Monte Carlo, steeper is faster convergence.
double loglog_slope(const std::vector<double>& n, const std::vector<double>& error);

}  // namespace nkr
