// Where a table's entries sit in a GPU texture, and what hardware bilinear filtering then returns.
// Header-only and dependency-free: the same formulas as the shader includes nkc writes (nk_lut.glsl,
// nk_lut.hlsl), so the C++ tests can check them against nklut::lookup over the emitted half textures.
//
// Every table of n entries becomes n texels, entry i's texel centre at u = (i + 0.5)/n. A fractional entry
// index t ∈ [0, n − 1] (what nk_lut.h's lookups compute) is sampled at u = (t + 0.5)/n: bilinear filtering
// there interpolates entries ⌊t⌋ and ⌊t⌋ + 1 exactly as the C++ lookup does, and t never leaves
// [0, n − 1], so the clamp-to-edge border texels are never reached and a block never bleeds into the next.
#pragma once
#include <cmath>
#include <vector>

namespace nk::gpu {

// The texture coordinate of fractional entry index t in a texture of n texels.
inline float texel_coord(float t, int n) { return (t + 0.5f) / static_cast<float>(n); }

inline float clamp01(float x) { return x > 0 ? (x < 1 ? x : 1.0f) : 0.0f; }  // NaN → 0

// Bare LUT (n entries, entry 0 normal, n − 1 grazing): the entry index of cos θ.
inline float lut_index(float cos_theta, int n, bool uniform_theta) {
  const float c = clamp01(cos_theta);
  return uniform_theta ? std::acos(c) * (2 / 3.14159265358979f) * static_cast<float>(n - 1)
                       : (1 - c) * static_cast<float>(n - 1);
}
// Rough tables (μ_j = j/(n − 1), r_i = i/(n − 1)), and the film table's axes (μ = (1 − i/(n − 1))², d uniform).
inline float uniform_index(float x, int n) { return clamp01(x) * static_cast<float>(n - 1); }
inline float film_mu_index(float cos_theta, int n) {
  return (1 - std::sqrt(clamp01(cos_theta))) * static_cast<float>(n - 1);
}

// An RGB float image as a GPU samples it: texel (x, y) at (x + 0.5, y + 0.5)/size, bilinear between the four
// nearest texel centres, coordinates outside [0.5, size − 0.5] clamped to the edge texels (CLAMP_TO_EDGE).
// Exact weights: a GPU's fixed-point sub-texel weights (8 bits on most hardware) add at most 1/512 of the
// step between neighbouring entries.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row-major, 3 per texel, row 0 first (texture coordinate v = 0)

  float texel(int x, int y, int c) const {
    x = x < 0 ? 0 : (x >= width ? width - 1 : x), y = y < 0 ? 0 : (y >= height ? height - 1 : y);
    return rgb[(static_cast<size_t>(y) * width + x) * 3 + c];
  }
  void sample(float u, float v, float out[3]) const {
    const float x = u * static_cast<float>(width) - 0.5f, y = v * static_cast<float>(height) - 0.5f;
    const float x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
    const int i = static_cast<int>(x0), j = static_cast<int>(y0);
    for (int c = 0; c < 3; ++c) {
      const float lo = texel(i, j, c) + fx * (texel(i + 1, j, c) - texel(i, j, c));
      const float hi = texel(i, j + 1, c) + fx * (texel(i + 1, j + 1, c) - texel(i, j + 1, c));
      out[c] = lo + fy * (hi - lo);
    }
  }
};

}  // namespace nk::gpu
