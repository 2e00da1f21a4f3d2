#include "bsdf.h"

#include <cstring>
#include <cstdint>

#include "microfacet.h"
#include "pcg.h"
#include "random_walk.h"
#include "spectral.h"
#include "warp.h"

namespace nkr {

namespace {

// The rough conductor of Material m: GGX single scattering plus, with Multiscatter::tables, Kulla & Conty's
// lobe F_ms (1 − E(μo)) (1 − E(μi)) / (π (1 − E_avg)) from the compiled tables (r = sqrt(α), nk_lut.h's axes).
struct RoughConductor {
  const Material& m;
  const MetalLibrary& lib;
  Ggx g;
  bool ms;  // the multiple-scattering lobe is on
  float r = 0, e_o = 1, e_avg = 1;

  RoughConductor(const Material& m_, const MetalLibrary& l, V3 wo)
      : m(m_),
        lib(l),
        g{m_.roughness},
        ms(l.multiscatter == Multiscatter::tables && l.albedo.e && l.luts[m_.metal].rough) {
    if (!ms) return;
    r = std::sqrt(m.roughness);
    e_o = albedo(wo.z);
    e_avg = nklut::lerp_r(lib.albedo.e_avg, 1, 0, lib.albedo.r_count, r);
    if (e_avg > 1 - 1e-6f) ms = false;  // a mirror-like lobe loses nothing
  }
  float albedo(float mu) const {
    return nklut::bilinear(lib.albedo.e, 1, 0, lib.albedo.mu_count, lib.albedo.r_count, mu, r);
  }
  // F_ms: the compiled table's colour, or per wavelength from F_avg(λ) in spectral transport.
  Color ms_colour() const {
    if (const PathSpectrum* p = path_spectrum()) return p->transport->fms(m.metal, e_avg, *p);
    const float* f_ms = lib.luts[m.metal].rough->f_ms;
    const int n = lib.albedo.r_count;
    return {nklut::lerp_r(f_ms, 3, 0, n, r), nklut::lerp_r(f_ms, 3, 1, n, r), nklut::lerp_r(f_ms, 3, 2, n, r)};
  }
  float p_single() const { return ms ? std::clamp(e_o, 0.05f, 1.0f) : 1.0f; }  // lobe choice ∝ each lobe's white albedo

  // f cos θi, and the density of sample() for wi.
  Color eval(V3 wo, V3 wi, float& pdf) const {
    pdf = 0;
    const V3 h = normalize(wo + wi);
    const float oh = dot(wo, h);
    if (oh <= 0) return {};
    const Color single = lib.fresnel(m.metal, oh, m.film_nm) * (g.d(h) * g.g2(wo, wi) / (4 * wo.z));
    pdf = p_single() * g.pdf_reflect(wo, h);
    if (!ms) return single;
    const Color colour = ms_colour();
    const float lobe = (1 - e_o) * (1 - albedo(wi.z)) / (kPi * (1 - e_avg));  // Kulla & Conty 2017, the white lobe
    pdf += (1 - p_single()) * cosine_hemisphere_pdf(wi.z);
    return single + colour * (lobe * wi.z);
  }
};

// A walk on the microsurface (Heitz et al. 2016), seeded from the sampler's numbers so that images stay a
// function of the seed. Its Fresnel is multiplied along the walk per wavelength (spectral) or per channel.
bool sample_random_walk(const Material& m, const MetalLibrary& lib, V3 wo, P2 u, float u1, BsdfSample& out) {
  auto bits = [](float x) {
    uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    return static_cast<uint64_t>(b);
  };
  Pcg32 rng(mix64(bits(u.x) << 32 | bits(u.y)), bits(u1));
  const Walk walk = random_walk(wo, m.roughness, [&] { return rng.uniform(); });
  if (!walk.escaped) return false;
  Color weight;
  if (const PathSpectrum* p = path_spectrum()) {
    weight = p->transport->walk(m.metal, walk.cos_h.data(), walk.bounces, m.film_nm, *p);
  } else if (lib.spectral) {
    const auto v = lib.exact[m.metal].walk_rgb(walk.cos_h.data(), walk.bounces, m.film_nm);
    weight = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
  } else {
    weight = walk_weight(walk, [&](float c) { return lib.fresnel(m.metal, c, m.film_nm); });
  }
  out = {walk.wi, weight, 1, true};  // a stochastic BSDF has no density to weigh by MIS: treated as specular
  return true;
}

// A smooth dielectric's index for this scattering and the lanes that go on: its constant index and every
// lane, or for a dispersive one in spectral transport the hero wavelength's index and the hero alone (the
// sample's secondary lanes terminated: lanes.h).
void dielectric_ior(const Material& m, float& ior, Color& lanes) {
  ior = m.ior, lanes = {1, 1, 1};
  PathSpectrum* p = own_path_spectrum();
  if (m.dispersion < 0 || !p) return;
  ior = p->transport->dielectric_ior(m.dispersion, p->nm[0]);
  p->terminate_secondary();
  lanes = {1, 0, 0, 0};
}

}  // namespace

bool is_smooth(const Material& m, const MetalLibrary& metals) {
  if (m.type == MaterialType::dielectric) return true;
  if (m.type != MaterialType::conductor) return false;
  return m.roughness < kMirrorRoughness || metals.multiscatter == Multiscatter::random_walk;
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
        out = {{-wo.x, -wo.y, wo.z}, metals.fresnel(m.metal, wo.z, m.film_nm), 1, true};
        return true;
      }
      if (metals.multiscatter == Multiscatter::random_walk) return sample_random_walk(m, metals, wo, u, u1, out);
      const RoughConductor c(m, metals, wo);
      V3 wi;
      if (u1 < c.p_single()) {
        const V3 h = c.g.sample_visible(wo, u);
        if (dot(wo, h) <= 0) return false;
        wi = reflect(wo, h);
      } else {
        wi = square_to_cosine_hemisphere(u);
      }
      if (wi.z <= 0) return false;
      float pdf;
      const Color f = c.eval(wo, wi, pdf);
      if (!(pdf > 0)) return false;
      out = {wi, f / pdf, pdf, false};
      return true;
    }
    case MaterialType::dielectric: {
      float ior;
      Color lanes;
      dielectric_ior(m, ior, lanes);
      const float eta = entering ? ior : 1 / ior;
      const float f = fresnel_dielectric(wo.z, eta);
      if (u1 < f) {
        out = {{-wo.x, -wo.y, wo.z}, lanes, 1, true};
        return true;
      }
      const float sin2_t = (1 - wo.z * wo.z) / (eta * eta), cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
      const V3 wi = V3{-wo.x, -wo.y, 0} / eta + V3{0, 0, -cos_t};
      const float scale = 1 / (eta * eta);  // radiance is compressed into the denser medium (Veach 1997 §5.2)
      out = {normalize(wi), lanes * scale, 1, true};
      return true;
    }
  }
  return false;
}

Color eval_bsdf(const Material& m, const MetalLibrary& metals, V3 wo, V3 wi, float& pdf) {
  pdf = 0;
  if (wo.z <= 0 || wi.z <= 0) return {};
  if (m.type == MaterialType::diffuse) {
    pdf = cosine_hemisphere_pdf(wi.z);
    return m.albedo * (wi.z / kPi);
  }
  if (m.type == MaterialType::conductor && m.roughness >= kMirrorRoughness &&
      metals.multiscatter != Multiscatter::random_walk)
    return RoughConductor(m, metals, wo).eval(wo, wi, pdf);
  return {};
}

}  // namespace nkr
