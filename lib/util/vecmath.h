// Small float vector maths for the renderer: value types, free functions, nothing hidden.
#pragma once
#include <algorithm>
#include <cmath>

#include "numbers.h"

namespace nkr {

constexpr float kPi = static_cast<float>(nk::kPi);  // the one π, rounded to float

// A point of the unit square (or the disk): what samplers hand out.
struct P2 {
  float x, y;
};

struct V3 {
  float x = 0, y = 0, z = 0;
  float operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
inline V3 operator*(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(float s, V3 a) { return a * s; }
inline V3 operator/(V3 a, float s) { return a * (1 / s); }
inline V3& operator+=(V3& a, V3 b) { return a = a + b; }
inline V3& operator*=(V3& a, V3 b) { return a = a * b; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline float length(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 normalize(V3 a) { return a / length(a); }
inline float max_component(V3 a) { return std::max({a.x, a.y, a.z}); }
inline bool finite(V3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
inline V3 reflect(V3 wo, V3 n) { return 2 * dot(wo, n) * n - wo; }  // wo points away from the surface

// An orthonormal basis around a unit normal (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
struct Frame {
  V3 s, t, n;
  explicit Frame(V3 n_) : n(n_) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1 / (sign + n.z), b = n.x * n.y * a;
    s = {1 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
  }
  V3 to_local(V3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  V3 to_world(V3 v) const { return s * v.x + t * v.y + n * v.z; }
};

struct Ray {
  V3 o, d;
};

}  // namespace nkr
