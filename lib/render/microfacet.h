// The renderer's GGX: a float view of lib/microfacet/ggx.h (the one GGX, which the albedo tables and the random
// walk use too) on the renderer's vectors, in the local shading frame (z = normal).
#pragma once
#include "ggx.h"
#include "sampler.h"
#include "vecmath.h"
#include "warp.h"

namespace nkr {

struct Ggx {
  float alpha;

  static nk::ggx::Vec3<float> v(V3 w) { return {w.x, w.y, w.z}; }
  float d(V3 h) const { return nk::ggx::d(v(h), alpha); }
  float lambda(V3 w) const { return nk::ggx::lambda(v({w.x, w.y, std::abs(w.z)}), alpha); }  // Λ(|cos θ|)
  float g1(V3 w) const { return nk::ggx::g1(v({w.x, w.y, std::abs(w.z)}), alpha); }
  float g2(V3 wo, V3 wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }  // height-correlated

  // A microfacet normal visible from wo, distributed as G1(wo) max(0, wo·h) D(h) / wo.z.
  V3 sample_visible(V3 wo, P2 u) const {
    const P2 disk = square_to_disk(u);  // through the disk, so that disk-based samplers keep their structure
    const nk::ggx::Vec3<float> h = nk::ggx::sample_visible(v(wo), alpha, disk.x, disk.y);
    return {h.x, h.y, h.z};
  }
  // Density of wi = reflect(wo, h) under visible-normal sampling: G1(wo) D(h) / (4 wo.z).
  float pdf_reflect(V3 wo, V3 h) const { return nk::ggx::pdf_reflected(v(wo), v(h), alpha); }
};

}  // namespace nkr
