// Linear interpolation in an ascending table: the one search every resampling of tabulated data uses.
#pragma once
#include <algorithm>
#include <vector>

namespace nk {

// Where `at` falls in the ascending x (two entries or more): the interval [x[i − 1], x[i]] with i the first
// index ≥ 1 whose x[i] ≥ at (clamped to the last interval), and the fraction u along it (outside [x.front(),
// x.back()] u is below 0 or above 1: callers that must not extrapolate check the range first).
struct Bracket {
  size_t i;
  double u;
};

inline Bracket bracket(const std::vector<double>& x, double at) {
  const size_t i =
      std::clamp<size_t>(static_cast<size_t>(std::lower_bound(x.begin(), x.end(), at) - x.begin()), 1, x.size() - 1);
  return {i, (at - x[i - 1]) / (x[i] - x[i - 1])};
}

inline double lerp(const std::vector<double>& y, const Bracket& b) { return y[b.i - 1] + b.u * (y[b.i] - y[b.i - 1]); }

}  // namespace nk
