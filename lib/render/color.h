// The colour light transport carries: radiance, throughput, reflectance, emission and BSDF weights, as a
// bundle of four lanes. In RGB transport (the default, and the product) lanes r, g, b are linear RGB in the
// scene's working space (the metals' space, sRGB unless the LUTs say otherwise) and w is unused; in spectral
// transport (spectral.h) the four lanes are the path's four hero-rotated wavelengths. Integrators multiply
// Colors the same way in both; only the places that make a colour (lanes.h: carried) and the film look at
// which transport it is. A type apart from V3, which is positions and directions. The image a render returns
// stays float RGB.
#pragma once
#include <algorithm>
#include <cmath>

#include "vecmath.h"

namespace nkr {

struct Color {
  float r = 0, g = 0, b = 0, w = 0;
  Color() = default;
  // Three numbers: w copies g, so that a grey {a, a, a} (the white a path starts with, a glass's weight) is
  // that grey in all four lanes of spectral transport too. In RGB transport w then never exceeds the
  // channels (max_component, nonzero and finite see the same as over r, g, b: RGB images are unchanged).
  Color(float r_, float g_, float b_) : r(r_), g(g_), b(b_), w(g_) {}
  Color(float r_, float g_, float b_, float w_) : r(r_), g(g_), b(b_), w(w_) {}
  float operator[](int i) const { return i == 0 ? r : i == 1 ? g : i == 2 ? b : w; }
};

inline Color operator+(Color a, Color b) { return {a.r + b.r, a.g + b.g, a.b + b.b, a.w + b.w}; }
inline Color operator-(Color a, Color b) { return {a.r - b.r, a.g - b.g, a.b - b.b, a.w - b.w}; }
inline Color operator*(Color a, Color b) { return {a.r * b.r, a.g * b.g, a.b * b.b, a.w * b.w}; }
inline Color operator*(Color a, float s) { return {a.r * s, a.g * s, a.b * s, a.w * s}; }
inline Color operator*(float s, Color a) { return a * s; }
inline Color operator/(Color a, float s) { return a * (1 / s); }
inline Color& operator+=(Color& a, Color b) { return a = a + b; }
inline Color& operator*=(Color& a, Color b) { return a = a * b; }
inline float max_component(Color c) { return std::max({c.r, c.g, c.b, c.w}); }
inline bool finite(Color c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.w);
}
inline bool nonzero(Color c) { return c.r > 0 || c.g > 0 || c.b > 0 || c.w > 0; }  // some lane carries light
// Rec. 709 / sRGB luminance weights (of an RGB colour: lanes r, g, b).
inline float luminance(Color c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// Where a colour comes as three numbers from outside transport (a scene file's array, an image's pixel).
inline Color to_color(V3 v) { return {v.x, v.y, v.z}; }

}  // namespace nkr
