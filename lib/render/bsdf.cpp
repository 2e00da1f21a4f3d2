#include "bsdf.h"

#include "microfacet.h"
#include "warp.h"

namespace nkr {

float fresnel_dielectric(float cos_i, float eta) {
  const float sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1;  // total internal reflection
  const float cos_t = std::sqrt(1 - sin2_t);
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

bool sample_bsdf(const Material& m, const MetalLibrary& metals, V3 wo, bool entering, P2 u, float u1, BsdfSample& out) {
  if (wo.z <= 0) return false;
  switch (m.type) {
    case MaterialType::diffuse: {
      const V3 wi = square_to_cosine_hemisphere(u);
      if (wi.z <= 0) return false;
      out = {wi, m.albedo, cosine_hemisphere_pdf(wi.z), false};
      return true;
    }
    case MaterialType::conductor: {
      if (m.roughness < kMirrorRoughness) {
        out = {{-wo.x, -wo.y, wo.z}, metals.fresnel(m.metal, wo.z), 1, true};
        return true;
      }
      const Ggx g{m.roughness};
      const V3 h = g.sample_visible(wo, u);
      const float oh = dot(wo, h);
      if (oh <= 0) return false;
      const V3 wi = reflect(wo, h);
      if (wi.z <= 0) return false;
      // weight = F D G2 / (4 wo.z) / pdf = F G2 / G1(wo)
      out = {wi, metals.fresnel(m.metal, oh) * (g.g2(wo, wi) / g.g1(wo)), g.pdf_reflect(wo, h), false};
      return true;
    }
    case MaterialType::dielectric: {
      const float eta = entering ? m.ior : 1 / m.ior;
      const float f = fresnel_dielectric(wo.z, eta);
      if (u1 < f) {
        out = {{-wo.x, -wo.y, wo.z}, {1, 1, 1}, 1, true};
        return true;
      }
      const float sin2_t = (1 - wo.z * wo.z) / (eta * eta), cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
      const V3 wi = V3{-wo.x, -wo.y, 0} / eta + V3{0, 0, -cos_t};
      const float scale = 1 / (eta * eta);  // radiance is compressed into the denser medium (Veach 1997 §5.2)
      out = {normalize(wi), {scale, scale, scale}, 1, true};
      return true;
    }
  }
  return false;
}

V3 eval_bsdf(const Material& m, const MetalLibrary& metals, V3 wo, V3 wi, float& pdf) {
  pdf = 0;
  if (wo.z <= 0 || wi.z <= 0) return {};
  if (m.type == MaterialType::diffuse) {
    pdf = cosine_hemisphere_pdf(wi.z);
    return m.albedo * (wi.z / kPi);
  }
  if (m.type == MaterialType::conductor && m.roughness >= kMirrorRoughness) {
    const Ggx g{m.roughness};
    const V3 h = normalize(wo + wi);
    const float oh = dot(wo, h);
    if (oh <= 0) return {};
    pdf = g.pdf_reflect(wo, h);
    return metals.fresnel(m.metal, oh) * (g.d(h) * g.g2(wo, wi) / (4 * wo.z));
  }
  return {};
}

}  // namespace nkr
