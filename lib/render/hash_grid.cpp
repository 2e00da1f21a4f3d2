#include "hash_grid.h"

namespace nkr {

uint32_t HashGrid::bucket(int x, int y, int z) const {
  // The three large primes of Teschner et al. 2003.
  const uint32_t h = (static_cast<uint32_t>(x) * 73856093u) ^ (static_cast<uint32_t>(y) * 19349663u) ^
                     (static_cast<uint32_t>(z) * 83492791u);
  return h % static_cast<uint32_t>(start_.size() - 1);
}

void HashGrid::build(const std::vector<V3>& points, float cell) {
  inv_cell_ = 1 / cell;
  points_ = points;
  start_.assign(std::max<size_t>(1, points.size()) + 1, 0);
  std::vector<uint32_t> of(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    of[i] = bucket(coord(points[i].x), coord(points[i].y), coord(points[i].z));
    ++start_[of[i] + 1];
  }
  for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  indices_.resize(points.size());
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) indices_[fill[of[i]]++] = static_cast<uint32_t>(i);
}

}  // namespace nkr
