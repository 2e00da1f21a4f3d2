// Warps from the unit square onto the disk and the hemisphere (z up), with their densities.
#pragma once
#include "sampler.h"
#include "vecmath.h"

namespace nkr {

// Shirley & Chiu 1997 concentric map: area-preserving, low distortion.
inline P2 square_to_disk(P2 u) {
  const float a = 2 * u.x - 1, b = 2 * u.y - 1;
  if (a == 0 && b == 0) return {0, 0};
  float r, phi;
  if (std::abs(a) > std::abs(b))
    r = a, phi = (kPi / 4) * (b / a);
  else
    r = b, phi = kPi / 2 - (kPi / 4) * (a / b);
  return {r * std::cos(phi), r * std::sin(phi)};
}

// Malley's method: a uniform disk point lifted to the hemisphere is cosine-distributed, pdf cos θ / π.
inline V3 square_to_cosine_hemisphere(P2 u) {
  const P2 d = square_to_disk(u);
  return {d.x, d.y, std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y))};
}
inline float cosine_hemisphere_pdf(float cos_theta) { return cos_theta / kPi; }

// Uniform in the cone of half-angle acos(cos_max) around z, pdf 1 / (2π (1 − cos_max)): the concentric
// disk point lifted by the equal-area map z = 1 − r² (1 − cos_max) (Archimedes: area ∝ height on a sphere).
inline V3 square_to_cone(P2 u, float cos_max) {
  const P2 d = square_to_disk(u);
  const float r2 = d.x * d.x + d.y * d.y, z = 1 - r2 * (1 - cos_max);
  const float s = r2 > 0 ? std::sqrt(std::max(0.0f, 1 - z * z) / r2) : 0;
  return {d.x * s, d.y * s, z};
}

// Uniform over the hemisphere by area, pdf 1 / (2π): the same lift with cos_max = 0.
inline V3 square_to_uniform_hemisphere(P2 u) { return square_to_cone(u, 0); }

}  // namespace nkr
