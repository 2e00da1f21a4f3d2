// Procedural scratches by bump mapping: families of thin straight V-grooves in random directions,
// each tilting the shading normal across its width, as on polished metal that has been handled.
#pragma once
#include "pcg.h"
#include "vecmath.h"

namespace nkr {

inline float hash01(uint64_t a) { return static_cast<float>(mix64(a) >> 40) * 0x1p-24f; }

// `density`: scratches per unit length of each family; the perturbation depends only on the point.
inline V3 scratched_normal(V3 n, V3 tangent, V3 p, float density) {
  const V3 t = normalize(tangent - dot(tangent, n) * n), b = cross(n, t);
  V3 tilt{0, 0, 0};
  for (uint64_t family = 0; family < 6; ++family) {
    const float angle = kPi * hash01(family * 7919 + 1);
    const V3 along = std::cos(angle) * t + std::sin(angle) * b, across = cross(n, along);
    const float x = dot(p, across) * density * (0.6f + hash01(family * 104729 + 3)) + 17 * hash01(family);
    const float cell = std::floor(x), f = x - cell - 0.5f;
    const uint64_t id = static_cast<uint64_t>(static_cast<int64_t>(cell)) * 31 + family;
    if (hash01(id) > 0.35f) continue;                    // most cells hold no scratch
    const float width = 0.02f + 0.06f * hash01(id + 5);  // in cell units
    if (std::abs(f) < width) tilt += across * (f > 0 ? 0.35f : -0.35f) * (1 - std::abs(f) / width);
  }
  return normalize(n + tilt);
}

}  // namespace nkr
