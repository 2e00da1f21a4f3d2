// The GGX / Trowbridge-Reitz microfacet distribution with Smith masking-shadowing, in the local
// shading frame (z = normal). Walter et al. 2007; visible-normal sampling after Heitz 2018 (JCGT 7(4)).
#pragma once
#include "sampler.h"
#include "vecmath.h"
#include "warp.h"

namespace nkr {

struct Ggx {
  float alpha;

  float d(V3 h) const {  // D(h) = α² / (π ((α² − 1) cos²θh + 1)²)
    const float a2 = alpha * alpha, c2 = h.z * h.z, t = (a2 - 1) * c2 + 1;
    return a2 / (kPi * t * t);
  }
  float lambda(V3 w) const {  // Smith Λ(w) = (−1 + sqrt(1 + α² tan²θ)) / 2
    const float c2 = w.z * w.z;
    if (c2 <= 0) return 1e30f;
    const float tan2 = std::max(0.0f, 1 - c2) / c2;
    return 0.5f * (-1 + std::sqrt(1 + alpha * alpha * tan2));
  }
  float g1(V3 w) const { return 1 / (1 + lambda(w)); }
  float g2(V3 wo, V3 wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }  // height-correlated

  // A microfacet normal visible from wo, distributed as G1(wo) max(0, wo·h) D(h) / wo.z.
  V3 sample_visible(V3 wo, P2 u) const {
    const V3 vh = normalize(V3{alpha * wo.x, alpha * wo.y, wo.z});
    const float len2 = vh.x * vh.x + vh.y * vh.y;
    const V3 t1 = len2 > 0 ? V3{-vh.y, vh.x, 0} / std::sqrt(len2) : V3{1, 0, 0};
    const V3 t2 = cross(vh, t1);
    const P2 disk = square_to_disk(u);  // through the disk, so that disk-based samplers keep their structure
    const float p1 = disk.x, s = 0.5f * (1 + vh.z);
    const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * disk.y;
    const V3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
    return normalize(V3{alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)});
  }
  // Density of wi = reflect(wo, h) under visible-normal sampling: G1(wo) D(h) / (4 wo.z).
  float pdf_reflect(V3 wo, V3 h) const { return g1(wo) * d(h) / (4 * wo.z); }
};

}  // namespace nkr
