// The stochastic multiple-scattering GGX conductor of Heitz, Hanika, d'Eon & Dachsbacher 2016 ("Multiple-
// Scattering Microfacet BSDFs with the Smith Model", SIGGRAPH; "HHdD16" below): a random walk on the Smith
// microsurface with uncorrelated heights (uniform in [−1, 1], the paper's standard choice; the BSDF does not
// depend on that choice, since heights enter only through their CDF) and GGX slopes. It is exact for that
// model at any number of bounces, up to the bounce cap below.
//
// Why the walk takes no Fresnel: its geometry does not depend on wavelength but its Fresnel does, and the
// product of per-wavelength reflectances along a path is not the product of their RGB averages. So the walk
// traces the geometry once and returns the exit direction and, per bounce, the cosine at which Fresnel
// applies; the caller multiplies Fresnel along that list per wavelength (spectral ground truth) or per RGB
// channel (walk_weight below). With F ≡ 1, wi is distributed as f_ms(wo, wi) cos θi / albedo(wo), and the
// albedo is 1: a walk always escapes, unless it reaches the cap.
//
// Conventions: local frame, z = macro normal; wo points away from the surface (wo.z > 0), as in bsdf.cpp;
// alpha is GGX α (the renderer's Material::roughness). A ray never escapes downwards: the masking of a
// downward ray at any height, C1(h)^Λ with Λ ≤ −1, is zero, i.e. it hits the microsurface with probability 1
// (the uncorrelated microsurface is opaque), so for a conductor the walk ends only when a ray escapes upwards.
#pragma once
#include <array>
#include <limits>

#include "vecmath.h"

namespace nkr {

constexpr int kMaxBounces = 64;  // a walk that would need more is ended and counted as absorbed

struct Walk {
  V3 wi;                                   // exit direction, unit, wi.z > 0 (valid when escaped)
  bool escaped = false;                    // false: the bounce cap was reached (absorbed)
  int bounces = 0;                         // reflections made; cos_h[0 .. bounces) are valid
  std::array<float, kMaxBounces> cos_h{};  // per bounce: cos between the ray's reverse and the microfacet normal
};

// The pieces of the walk, each usable on its own (and tested on its own).

// Smith Λ for GGX (Heitz 2014), signed for downward directions as in HHdD16: Λ(w) = −1 − Λ(−w) when w.z < 0.
float ggx_lambda(V3 w, float alpha);

// HHdD16 "sampleHeight" (its reference code): where a ray leaving height c0 in direction w next hits, by
// inverting the masking-weighted CDF of that height, or kEscapedHeight if it leaves the microsurface. Heights
// are carried as their CDF value c = C1(h) ∈ [0, 1] (for the uniform heights, h = 2c − 1): the walk depends on
// heights only through C1, and float keeps its relative precision near c = 0, where h = 2c − 1 would round to
// the bottom (−1) for c < 3e-8 and trap the walk there (seen once in 1e7 walks before this choice).
constexpr float kEscapedHeight = std::numeric_limits<float>::infinity();
float sample_height(V3 w, float c0, float alpha, float u);

// A GGX normal visible from wi (unit, either hemisphere), density max(0, wi·m) D(m) / ((1 + Λ(wi)) wi.z).
V3 sample_visible_normal(V3 wi, float alpha, float u1, float u2);

// Trace one walk. rng() must return a uniform float in [0, 1), e.g. [&] { return pcg.uniform(); }.
template <class Rng>
Walk random_walk(V3 wo, float alpha, Rng&& rng) {
  Walk walk;
  V3 w = -wo;   // the ray's direction of travel
  float c = 1;  // its height, as C1(h): it enters from above the whole microsurface
  for (;;) {
    c = sample_height(w, c, alpha, rng());
    if (c == kEscapedHeight) {
      walk.wi = normalize(w);
      walk.escaped = true;
      return walk;
    }
    if (walk.bounces == kMaxBounces) return walk;  // absorbed (none in 1e8 walks at α = 1)
    const float u1 = rng(), u2 = rng();            // sequenced: the order of the numbers is the walk's seed
    const V3 m = sample_visible_normal(-w, alpha, u1, u2);
    const float cos_h = std::clamp(dot(-w, m), 0.0f, 1.0f);  // ≥ 0 for a visible normal, clamped for rounding
    walk.cos_h[walk.bounces++] = cos_h;
    w = 2 * cos_h * m + w;  // the conductor reflects the ray about m: reflect(−w, m)
  }
}

// The caller-side product: Π_b F(cos_h[b]) for a Fresnel returning a float (one wavelength) or a V3 (RGB), zero
// for an absorbed walk. A walk from wo.z > 0 has at least one bounce (the incoming ray always hits); a walk
// with none (wo.z ≤ 0, outside the contract) gets zero too.
template <class Fresnel>
auto walk_weight(const Walk& walk, Fresnel&& fresnel) {
  auto weight = fresnel(walk.cos_h[0]);
  for (int b = 1; b < walk.bounces; ++b) weight *= fresnel(walk.cos_h[b]);
  return walk.escaped && walk.bounces > 0 ? weight : weight * 0.0f;
}

}  // namespace nkr
