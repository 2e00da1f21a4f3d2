// Surface materials of the renderer, as plain data. The scattering they do is in bsdf.h.
#pragma once
#include <string>

#include "color.h"
#include "lanes.h"
#include "nk_lut.h"
#include "vecmath.h"

namespace nkr {

enum class MaterialType { diffuse, conductor, dielectric };

struct Material {
  MaterialType type = MaterialType::diffuse;
  Color albedo{0.8f, 0.8f, 0.8f};  // diffuse reflectance
  Color emission{0, 0, 0};         // radiance emitted (on the side the normal faces, for quads)
  int metal = -1;                  // conductor: index into the MetalLibrary
  float roughness = 0;             // conductor: GGX α (0: perfect mirror)
  float ior = 1.5f;                // dielectric: real index (with a dataset: its n_d, what RGB transport uses)
  int dispersion = -1;             // dielectric: index into Scene::dielectrics of its "ior_dataset"; -1: constant
  float scratches = 0;             // conductor: density of procedural scratches (0: none)
  // Coated conductors (a metal compiled with a film): the film's thickness in nm, constant, or a linear ramp
  // from film_nm at film_from to film_nm_to at film_to (clamped beyond). film_nm < 0: the bare metal.
  float film_nm = -1, film_nm_to = -1;
  V3 film_from{}, film_to{};
  bool film_ramp = false;
  float film_at(V3 p) const {
    if (!film_ramp) return film_nm;
    const V3 axis = film_to - film_from;
    const float t = std::clamp(dot(p - film_from, axis) / dot(axis, axis), 0.0f, 1.0f);
    return film_nm + t * (film_nm_to - film_nm);
  }
  // Spectral transport: the spectra of albedo and emission (enable_spectral_transport fits them).
  RgbSpectrum albedo_spectrum, emission_spectrum;
  bool emits() const { return nonzero(emission); }
};

}  // namespace nkr
