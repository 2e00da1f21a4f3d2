#include "ciede2000.h"
#include "numbers.h"

#include <cmath>

namespace nk {

Lab xyz_to_lab(const Vec3& xyz, const Vec3& white) {
  auto f = [](double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
  const double fx = f(xyz[0] / white[0]), fy = f(xyz[1] / white[1]), fz = f(xyz[2] / white[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

double ciede2000(const Lab& p, const Lab& q) {
  const double deg = kPi / 180;
  const double c1 = std::hypot(p.a, p.b), c2 = std::hypot(q.a, q.b), cm = (c1 + c2) / 2;
  const double cm7 = std::pow(cm, 7), g = 0.5 * (1 - std::sqrt(cm7 / (cm7 + std::pow(25.0, 7))));
  const double a1 = (1 + g) * p.a, a2 = (1 + g) * q.a;
  const double cp1 = std::hypot(a1, p.b), cp2 = std::hypot(a2, q.b);
  auto hue = [&](double b, double a) {
    if (a == 0 && b == 0) return 0.0;
    const double h = std::atan2(b, a) / deg;
    return h < 0 ? h + 360 : h;
  };
  const double h1 = hue(p.b, a1), h2 = hue(q.b, a2);
  const double dl = q.l - p.l, dc = cp2 - cp1;
  double dh = 0;
  if (cp1 * cp2 != 0) {
    dh = h2 - h1;
    if (dh > 180)
      dh -= 360;
    else if (dh < -180)
      dh += 360;
  }
  const double dH = 2 * std::sqrt(cp1 * cp2) * std::sin(dh / 2 * deg);
  const double lm = (p.l + q.l) / 2, cpm = (cp1 + cp2) / 2;
  double hm = h1 + h2;
  if (cp1 * cp2 != 0) {
    if (std::abs(h1 - h2) <= 180)
      hm = (h1 + h2) / 2;
    else
      hm = h1 + h2 < 360 ? (h1 + h2 + 360) / 2 : (h1 + h2 - 360) / 2;
  }
  const double t = 1 - 0.17 * std::cos((hm - 30) * deg) + 0.24 * std::cos(2 * hm * deg) +
                   0.32 * std::cos((3 * hm + 6) * deg) - 0.20 * std::cos((4 * hm - 63) * deg);
  const double dtheta = 30 * std::exp(-std::pow((hm - 275) / 25, 2));
  const double cpm7 = std::pow(cpm, 7), rc = 2 * std::sqrt(cpm7 / (cpm7 + std::pow(25.0, 7)));
  const double sl = 1 + 0.015 * (lm - 50) * (lm - 50) / std::sqrt(20 + (lm - 50) * (lm - 50));
  const double sc = 1 + 0.045 * cpm, sh = 1 + 0.015 * cpm * t;
  const double rt = -std::sin(2 * dtheta * deg) * rc;
  return std::sqrt(std::pow(dl / sl, 2) + std::pow(dc / sc, 2) + std::pow(dH / sh, 2) + rt * (dc / sc) * (dH / sh));
}

// S_L, S_C, S_H ≥ 1 (T ≥ 1 − 0.17 − 0.24 − 0.32 − 0.20 > 0), and |R_T| ≤ R_C < 2, so the cross term R_T x y is at
// most x² + y² (x = ΔC'/S_C, y = ΔH'/S_H): ΔE00² ≤ ΔL² + 2 (ΔC'² + ΔH'²). With ΔH' = 2 √(C'₁C'₂) sin(Δh'/2),
// ΔC'² + ΔH'² = C'₁² + C'₂² − 2 C'₁C'₂ cos Δh' = |Δ(a', b)|² (the law of cosines; 0 ≤ ΔH'² ≤ that when a chroma is
// 0), and a' = (1 + G) a with 0 ≤ G ≤ 1/2 the same for both: ΔE00² ≤ ΔL² + 2 (2.25 Δa² + Δb²). The slack covers
// the rounding of both formulas (~1e-15 relative).
double ciede2000_bound(const Lab& p, const Lab& q) {
  const double dl = q.l - p.l, da = q.a - p.a, db = q.b - p.b;
  return std::sqrt(dl * dl + 2 * (2.25 * da * da + db * db)) * (1 + 1e-9) + 1e-12;
}

double delta_e_rgb(const Vec3& rgb1, const Vec3& rgb2, const ColorSpace& space) {
  const Mat3 m = rgb_to_xyz(space);
  const Vec3 white = xyz_from_chromaticity(space.white);
  return ciede2000(xyz_to_lab(mul(m, rgb1), white), xyz_to_lab(mul(m, rgb2), white));
}

}  // namespace nk
