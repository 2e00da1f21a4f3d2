// What the GPU tests (tests/gles: the GLSL include on OpenGL ES; tests/vulkan: the HLSL include on lavapipe) compare
// against: random points, nk_lut.h's C++ lookups on the float tables at them with the step between neighbouring
// entries, and the worst error of a readback in units of the allowed error.
#pragma once
#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "metals.h"

namespace nk::test {

// Random points, 4 floats each: x, y, z uniform in [0, 1) (a test scales them), fixed seed; every eighth point has
// y and z on the edges 0 or 1 (normal incidence, grazing, a mirror, roughness 1), where a lookup clamps.
inline std::vector<float> random_points(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> p(static_cast<size_t>(n) * 4, 0.0f);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) p[i * 4 + c] = c > 0 && i % 8 == 0 ? static_cast<float>((i / 8 + c) % 2) : u(rng);
  return p;
}

// The C++ values at the points, 3 per point, and beside each the step between the entries blended there.
struct Reference {
  std::vector<float> value, step;
  void push(nklut::Rgb v, nklut::Rgb step_rgb) {
    for (float x : {v.r, v.g, v.b}) value.push_back(x);
    for (float s : {step_rgb.r, step_rgb.g, step_rgb.b}) step.push_back(s);
  }
};

inline nklut::Rgb abs_diff(nklut::Rgb a, nklut::Rgb b) {
  return {std::fabs(a.r - b.r), std::fabs(a.g - b.g), std::fabs(a.b - b.b)};
}
inline nklut::Rgb plus(nklut::Rgb a, nklut::Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }

inline int catalog_rows() { return static_cast<int>(std::size(nklut::catalog)); }
// The material of a point: row floor(x · rows).
inline const nklut::Lut& row_of(float x) {
  return *nklut::catalog[std::min(catalog_rows() - 1, static_cast<int>(x * catalog_rows()))];
}

// nk_lut at (row = floor(x · rows), cos θ = y): nklut::lookup, the step one entry back in cos θ.
inline Reference lut_reference(const std::vector<float>& pts) {
  Reference r;
  for (size_t i = 0; i < pts.size() / 4; ++i) {
    const nklut::Lut& lut = row_of(pts[i * 4]);
    const float dc = 1.0f / static_cast<float>(lut.meta.size - 1);
    const nklut::Rgb a = nklut::lookup(lut, pts[i * 4 + 1]);
    r.push(a, abs_diff(a, nklut::lookup(lut, std::max(0.0f, pts[i * 4 + 1] - dc))));
  }
  return r;
}

// nk_ggx_albedo (block 0, as R = G = B) and nk_rough_ef (the point's material) at (μ, r) = (y, z): nk_lut.h's
// bilinear, the step the sum of the differences to one entry back along each axis.
inline void rough_reference(const std::vector<float>& pts, Reference& e, Reference& e_f) {
  const nklut::GgxAlbedo& g = nklut::ggx_albedo;
  const float dmu = 1.0f / (g.mu_count - 1), dr = 1.0f / (g.r_count - 1);
  for (size_t i = 0; i < pts.size() / 4; ++i) {
    const float mu = pts[i * 4 + 1], r = pts[i * 4 + 2];
    auto at = [&](const float* table, int channels, float m, float rr) {
      nklut::Rgb v;
      float* out[3] = {&v.r, &v.g, &v.b};
      for (int c = 0; c < 3; ++c)
        *out[c] = nklut::bilinear(table, channels, channels == 1 ? 0 : c, g.mu_count, g.r_count, m, rr);
      return v;
    };
    auto push = [&](Reference& ref, const float* table, int channels) {
      const nklut::Rgb v = at(table, channels, mu, r);
      ref.push(v, plus(abs_diff(v, at(table, channels, mu - dmu, r)), abs_diff(v, at(table, channels, mu, r - dr))));
    };
    push(e, g.e, 1);
    push(e_f, row_of(pts[i * 4]).rough->e_f, 3);
  }
}

// nk_film of a coated material at (cos θ, d) = (y, d_min + z (d_max − d_min)): nklut::lookup_film, the step one
// entry back along each axis (the angle entries are uniform in √cos θ: one back is (√c + 1/(n−1))²).
inline Reference film_reference(const nklut::FilmLut& f, const std::vector<float>& pts) {
  Reference r;
  const float dd = static_cast<float>((f.d_max_nm - f.d_min_nm) / (f.d_count - 1));
  for (size_t i = 0; i < pts.size() / 4; ++i) {
    const float c = pts[i * 4 + 1], d = static_cast<float>(f.d_min_nm + pts[i * 4 + 2] * (f.d_max_nm - f.d_min_nm));
    const float sc = std::min(1.0f, std::sqrt(c) + 1.0f / (f.mu_count - 1));
    const nklut::Rgb a = nklut::lookup_film(f, c, d);
    r.push(a, plus(abs_diff(a, nklut::lookup_film(f, c, d - dd)), abs_diff(a, nklut::lookup_film(f, sc * sc, d))));
  }
  return r;
}

// The worst error of a GPU readback (3 floats per point) against the reference, in units of the allowed error:
// half precision (2^-11 relative, lib/gpu/README.md) on the reference plus the step between neighbouring entries
// times the GPU's sub-texel weight resolution (8 fractional bits on llvmpipe and lavapipe, as on most hardware:
// 1/256 of a step at most). NaN (a point the shader skipped) is the worst.
struct Worst {
  double ratio = 0;
  std::string where;
  int over = 0;  // values beyond the allowed error
};
inline Worst worst(const std::vector<float>& gpu, const Reference& ref, const std::vector<float>& points) {
  Worst w;
  for (size_t i = 0; i < ref.value.size(); ++i) {
    const double tol = std::ldexp(std::fabs(ref.value[i]), -11) + ref.step[i] / 256 + 1e-6;
    const double r = std::isnan(gpu[i]) ? 1e30 : std::fabs(gpu[i] - ref.value[i]) / tol;
    w.over += !(r < 1);
    if (r > w.ratio) {
      w.ratio = r;
      const size_t p = i / 3;
      w.where = "point (" + std::to_string(points[p * 4]) + ", " + std::to_string(points[p * 4 + 1]) + ", " +
                std::to_string(points[p * 4 + 2]) + ") channel " + std::to_string(i % 3) + ": GPU " +
                std::to_string(gpu[i]) + ", C++ " + std::to_string(ref.value[i]);
    }
  }
  return w;
}

}  // namespace nk::test
