#include "random_walk.h"

#include <algorithm>
#include <cmath>

#include "ggx.h"

namespace nkr {

// ggx.h's signed Λ (HHdD16's convention, Λ(w) = −1 − Λ(−w) below the horizon, keeps (1 + Λ(w)) w.z the area
// of microsurface visible from w, so one formula serves both sides of the walk), with |w.z| floored at 1e-10 so
// that it stays finite at the horizon (Λ ~ 5e9 α there: a ray that hits at once).
float ggx_lambda(V3 w, float alpha) {
  const float z = std::copysign(std::max(std::abs(w.z), 1e-10f), w.z);
  return nk::ggx::lambda_signed(nk::ggx::Vec3<float>{w.x, w.y, z}, alpha);
}

// HHdD16 "sampleHeight", in c = C1(h): a ray going up from c0 escapes with probability
// G1(w, h0) = c0^Λ, else hits at c = c0 / (1 − u)^(1/Λ); a ray going down (Λ ≤ −1) always hits, at
// c = c0 (1 − u)^(1/|Λ|). Both invert the CDF of the first hit height along the ray.
float sample_height(V3 w, float c0, float alpha, float u) {
  if (w.z == 0 || c0 == 0) return c0;  // the limits Λ → ∞ (horizontal ray) and c0 → 0 (the bottom): hit at once
  const float lambda = ggx_lambda(w, alpha);
  if (w.z > 0) {
    if (1 - u <= std::pow(c0, lambda)) return kEscapedHeight;  // Λ = 0 (straight up) always escapes
    return std::min(1.0f, c0 / std::pow(1 - u, 1 / lambda));
  }
  return c0 * std::pow(1 - u, -1 / lambda);
}

// ggx.h's visible normals (Heitz 2018, JCGT 7(4), Listing 1), which serve wi from either side: the case HHdD16
// needs, visible normals from −w for an upward ray w that hits the microsurface, needs no extra code (the
// paper's code uses Heitz 2014's slope sampling, which also covers θ ∈ [0, π]). The disk point is polar.
V3 sample_visible_normal(V3 wi, float alpha, float u1, float u2) {
  const float r = std::sqrt(u1), phi = 2 * kPi * u2;
  const nk::ggx::Vec3<float> m =
      nk::ggx::sample_visible(nk::ggx::Vec3<float>{wi.x, wi.y, wi.z}, alpha, r * std::cos(phi), r * std::sin(phi));
  return {m.x, m.y, m.z};
}

}  // namespace nkr
