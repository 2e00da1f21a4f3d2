// A uniform grid of cell size `cell` hashed into a table of as many buckets as points (Teschner et al. 2003's
// spatial hashing, as SmallVCM's HashGrid): the points are sorted into buckets by a counting sort, so a query
// visits the buckets of the cells its ball overlaps (8 when cell = 2 r, as vcm builds it), and the order it finds
// points in is fixed by the build order alone, whatever thread builds or queries it.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "vecmath.h"

namespace nkr {

class HashGrid {
 public:
  // Points keep their indices into `points`; cell > 0.
  void build(const std::vector<V3>& points, float cell);
  // f(i) for every point i within distance r (≤ cell) of p, each once, in a fixed order.
  template <typename F>
  void for_each_near(V3 p, float r, F&& f) const;
  size_t bytes() const {  // the grid's own memory (the points' copy, the sorted indices, the bucket table)
    return points_.size() * sizeof(V3) + indices_.size() * sizeof(uint32_t) + start_.size() * sizeof(uint32_t);
  }

 private:
  uint32_t bucket(int x, int y, int z) const;
  int coord(float v) const { return static_cast<int>(std::floor(v * inv_cell_)); }
  float inv_cell_ = 1;
  std::vector<V3> points_;
  std::vector<uint32_t> indices_;  // point indices, grouped by bucket
  std::vector<uint32_t> start_;    // bucket b holds indices_[start_[b], start_[b + 1])
};

template <typename F>
void HashGrid::for_each_near(V3 p, float r, F&& f) const {
  if (points_.empty()) return;
  // Distinct cells may share a bucket: each bucket is visited once, in ascending order.
  uint32_t buckets[27];
  int n = 0;
  const int x0 = coord(p.x - r), y0 = coord(p.y - r), z0 = coord(p.z - r);
  const int x1 = coord(p.x + r), y1 = coord(p.y + r), z1 = coord(p.z + r);
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y)
      for (int z = z0; z <= z1; ++z) {
        const uint32_t b = bucket(x, y, z);
        int i = n;
        while (i > 0 && buckets[i - 1] > b) --i;
        if (i > 0 && buckets[i - 1] == b) continue;
        for (int j = n; j > i; --j) buckets[j] = buckets[j - 1];
        buckets[i] = b, ++n;
      }
  const float r2 = r * r;
  for (int k = 0; k < n; ++k)
    for (uint32_t j = start_[buckets[k]]; j < start_[buckets[k] + 1]; ++j) {
      const uint32_t i = indices_[j];
      const V3 d = points_[i] - p;
      if (dot(d, d) <= r2) f(i);
    }
}

}  // namespace nkr
