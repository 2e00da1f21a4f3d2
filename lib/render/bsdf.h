// Scattering at a hit: Lambertian diffuse, conductors (mirror or GGX, Fresnel from the metal's LUT at
// the microfacet's cos θ), and smooth dielectrics. Directions are local to the shading frame, z up,
// wo on the z > 0 side.
#pragma once
#include "fresnel.h"
#include "material.h"
#include "metal_library.h"
#include "sampler.h"
#include "vecmath.h"

namespace nkr {

struct BsdfSample {
  V3 wi;
  Color weight;  // f cos θi / pdf
  float pdf;     // solid-angle density; meaningless when specular
  bool specular;
};

// A conductor rougher than this is sampled with next-event estimation; smoother is a mirror.
constexpr float kMirrorRoughness = 1e-3f;

// Whether next-event estimation is off for this material: specular (glass, mirrors) or stochastic (the
// random-walk conductor, whose density cannot be evaluated for MIS).
bool is_smooth(const Material& m, const MetalLibrary& metals);

// `entering`: wo is on the outside of a dielectric (only dielectrics care).
bool sample_bsdf(const Material& m, const MetalLibrary& metals, V3 wo, bool entering, P2 u, float u1, BsdfSample& out);

// f cos θi for a non-smooth material, and the density sample_bsdf has for wi.
Color eval_bsdf(const Material& m, const MetalLibrary& metals, V3 wo, V3 wi, float& pdf);

// Unpolarised reflectance of a smooth dielectric, eta = n_transmitted / n_incident: the compiler's own formula.
using nk::fresnel_dielectric;

}  // namespace nkr
