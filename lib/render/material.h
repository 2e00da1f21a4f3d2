// Surface materials of the renderer, as plain data. The scattering they do is in bsdf.h.
#pragma once
#include <string>

#include "nk_lut.h"
#include "vecmath.h"

namespace nkr {

enum class MaterialType { diffuse, conductor, dielectric };

struct Material {
  MaterialType type = MaterialType::diffuse;
  V3 albedo{0.8f, 0.8f, 0.8f};  // diffuse reflectance
  V3 emission{0, 0, 0};         // radiance emitted (on the side the normal faces, for quads)
  int metal = -1;               // conductor: index into the MetalLibrary
  float roughness = 0;          // conductor: GGX α (0: perfect mirror)
  float ior = 1.5f;             // dielectric: real index
  float scratches = 0;          // conductor: density of procedural scratches (0: none)
  bool emits() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
};

}  // namespace nkr
