// The one GGX / Trowbridge-Reitz microfacet model (Walter et al. 2007), in float or double: the NDF, Smith's
// Λ, G1 and height-correlated G2 (Heitz 2014, JCGT 3(2)), and visible-normal sampling with its density
// (Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4)). The renderer (float,
// lib/render/microfacet.h), the random walk (float, lib/multiscatter) and the albedo quadrature (double,
// ggx_albedo.cpp) all use it. Local frame, z = the macro normal; α is GGX α; directions need not be unit where
// a function says "any length" (only the ratio of their components enters).
#pragma once
#include <cmath>

namespace nk::ggx {

template <typename T>
struct Vec3 {
  T x, y, z;
};

template <typename T>
Vec3<T> normalize(Vec3<T> v) {  // divides (not multiplies by 1/l): the albedo quadrature's rounding
  const T l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / l, v.y / l, v.z / l};
}

// D(h) = α² / (π ((α² − 1) cos²θh + 1)²) for a unit h, with (α² − 1) cos²θh + 1 written as α² cos²θh + sin²θh:
// near the pole at small α the first form cancels (in float, D at h = n is 3e-5 off at α = 0.02), the second
// does not, with sin²θh from the vector (h.x² + h.y²) or from the cosine as (1 − c)(1 + c).
template <typename T>
T d_of(T cos2, T sin2, T alpha) {
  const T a2 = alpha * alpha, t = a2 * cos2 + sin2;
  return a2 / (T(3.14159265358979323846) * t * t);
}
template <typename T>
T d(Vec3<T> h, T alpha) {
  return d_of(h.z * h.z, h.x * h.x + h.y * h.y, alpha);
}
template <typename T>
T d_cos(T cos_h, T alpha) {
  return d_of(cos_h * cos_h, (1 - cos_h) * (1 + cos_h), alpha);
}

// Smith Λ = (−1 + sqrt(1 + α² tan²θ)) / 2 for a direction above the horizon (z > 0) whose squared component in
// the tangent plane is xy2, any length: multiplied through by (1 + sqrt(1 + α² tan²θ)) z², it is
// α² xy2 / (2 z (z + sqrt(z² + α² xy2))), with no cancellation at small α tan θ and no overflow of tan²θ near
// the horizon. z = 0 gives +∞ (G1 = 0).
template <typename T>
T lambda(T xy2, T z, T alpha) {
  const T a2s2 = alpha * alpha * xy2;
  return a2s2 / (2 * z * (z + std::sqrt(z * z + a2s2)));
}
// Of a unit direction given by its cosine μ ∈ [0, 1], with sin²θ = (1 − μ)(1 + μ) (1 − μ is exact near the pole).
template <typename T>
T lambda_cos(T mu, T alpha) {
  return lambda(std::fmax(T(0), (1 - mu) * (1 + mu)), mu, alpha);
}
// Of a direction of any length above the horizon (w.z ≥ 0).
template <typename T>
T lambda(Vec3<T> w, T alpha) {
  return lambda(w.x * w.x + w.y * w.y, w.z, alpha);
}
// Signed for directions below the horizon as in Heitz, Hanika, d'Eon & Dachsbacher 2016 (the random walk):
// Λ(w) = −1 − Λ(−w) when w.z < 0, so that (1 + Λ(w)) w.z is the area of microsurface visible from w either way.
template <typename T>
T lambda_signed(Vec3<T> w, T alpha) {
  const T up = lambda(w.x * w.x + w.y * w.y, std::fabs(w.z), alpha);
  return w.z >= 0 ? up : -1 - up;
}

// G1 = 1 / (1 + Λ) = 2z / (z + sqrt(z² + α² xy2)): exactly 0 at z = 0, instead of 1/∞.
template <typename T>
T g1(T xy2, T z, T alpha) {
  return 2 * z / (z + std::sqrt(z * z + alpha * alpha * xy2));
}
template <typename T>
T g1_cos(T mu, T alpha) {
  return g1(std::fmax(T(0), (1 - mu) * (1 + mu)), mu, alpha);
}
template <typename T>
T g1(Vec3<T> w, T alpha) {
  return g1(w.x * w.x + w.y * w.y, w.z, alpha);
}

// Height-correlated Smith G2 = 1 / (1 + Λ(wo) + Λ(wi)) (Heitz 2014 §5.3), both directions above the horizon.
template <typename T>
T g2(Vec3<T> wo, Vec3<T> wi, T alpha) {
  return 1 / (1 + lambda(wo, alpha) + lambda(wi, alpha));
}

// Heitz 2018 Listing 1, with the disk point given by the caller (so that a disk-based sampler keeps its
// structure, and a quadrature can place its nodes): the normals visible from w (unit, either side) under
// GGX α. Stretched to α = 1 they project onto the disk ⊥ v as the half-disk t2 > 0 joined to the half-ellipse
// of semi-axis v.z; the remap t2 → (1 − s) sqrt(1 − t1²) + s t2, s = (1 + v.z)/2, is uniform onto it. From
// below (v.z < 0) the visible region is the half-disk minus that half-ellipse, which the same remap gives with
// s < 1/2, so the random walk's case (normals visible from a downward ray) needs no extra code. At the pole
// t1 = (0, 1, 0), the limit of w → n in the xz plane, where the albedo quadrature puts wo.
template <typename T>
struct VisibleNormals {
  T alpha, s;
  Vec3<T> v, t1, t2;  // the stretched view direction and the frame of its disk; t2.z ≥ 0 on both sides

  VisibleNormals(Vec3<T> w, T alpha_) : alpha(alpha_) {
    v = normalize(Vec3<T>{alpha * w.x, alpha * w.y, w.z});
    const T len2 = v.x * v.x + v.y * v.y;
    if (len2 > 0) {
      const T l = std::sqrt(len2);
      t1 = {-v.y / l, v.x / l, 0};
    } else {
      t1 = {0, 1, 0};
    }
    t2 = {v.y * t1.z - v.z * t1.y, v.z * t1.x - v.x * t1.z, v.x * t1.y - v.y * t1.x};  // v × t1
    s = T(0.5) * (1 + v.z);
  }
  // The normal for the point (p1, d2) of the unit disk; uniform points give the visible-normal density.
  Vec3<T> normal(T p1, T d2) const {
    const T p2 = (1 - s) * std::sqrt(std::fmax(T(0), 1 - p1 * p1)) + s * d2;
    const T lift = std::sqrt(std::fmax(T(0), 1 - p1 * p1 - p2 * p2));
    const Vec3<T> n{p1 * t1.x + p2 * t2.x + lift * v.x, p1 * t1.y + p2 * t2.y + lift * v.y,
                    p1 * t1.z + p2 * t2.z + lift * v.z};
    return normalize(Vec3<T>{alpha * n.x, alpha * n.y, std::fmax(T(0), n.z)});  // unstretch; n.z ≥ 0 but for rounding
  }
};
template <typename T>
Vec3<T> sample_visible(Vec3<T> w, T alpha, T disk_x, T disk_y) {
  return VisibleNormals<T>(w, alpha).normal(disk_x, disk_y);
}

// The density of sample_visible per steradian of h, for w above the horizon: G1(w) max(0, w·h) D(h) / w.z.
template <typename T>
T pdf_visible(Vec3<T> w, Vec3<T> h, T alpha) {
  const T wh = w.x * h.x + w.y * h.y + w.z * h.z;
  return wh > 0 ? g1(w, alpha) * wh * d(h, alpha) / w.z : T(0);
}
// The density of wi = reflect(w, h) with h from sample_visible (the Jacobian 1 / (4 w·h)): G1(w) D(h) / (4 w.z).
template <typename T>
T pdf_reflected(Vec3<T> w, Vec3<T> h, T alpha) {
  return g1(w, alpha) * d(h, alpha) / (4 * w.z);
}

}  // namespace nk::ggx
