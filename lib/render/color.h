// The colour light transport carries: radiance, throughput, reflectance, emission and BSDF weights, as linear
// RGB in the scene's working space (the metals' space, sRGB unless the LUTs say otherwise). A type apart from
// V3, which is positions and directions, so that transport can later be made generic over its colour type (a
// bundle of hero wavelengths) without the two being confused. The image a render returns stays float RGB.
#pragma once
#include <algorithm>
#include <cmath>

#include "vecmath.h"

namespace nkr {

struct Color {
  float r = 0, g = 0, b = 0;
  float operator[](int i) const { return i == 0 ? r : i == 1 ? g : b; }
};

inline Color operator+(Color a, Color b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Color operator-(Color a, Color b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
inline Color operator*(Color a, Color b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
inline Color operator*(Color a, float s) { return {a.r * s, a.g * s, a.b * s}; }
inline Color operator*(float s, Color a) { return a * s; }
inline Color operator/(Color a, float s) { return a * (1 / s); }
inline Color& operator+=(Color& a, Color b) { return a = a + b; }
inline Color& operator*=(Color& a, Color b) { return a = a * b; }
inline float max_component(Color c) { return std::max({c.r, c.g, c.b}); }
inline bool finite(Color c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }
inline bool nonzero(Color c) { return c.r > 0 || c.g > 0 || c.b > 0; }  // some channel carries light
// Rec. 709 / sRGB luminance weights.
inline float luminance(Color c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// Where a colour comes as three numbers from outside transport (a scene file's array, an image's pixel).
inline Color to_color(V3 v) { return {v.x, v.y, v.z}; }

}  // namespace nkr
