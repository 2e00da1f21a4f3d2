// What every integrator makes of a ray's hit, in one place (as Tungsten's makeLocalScatterEvent): the
// material at the hit point, the shading normal and whether the hit emits towards the viewer.
#pragma once
#include "material.h"
#include "scene.h"
#include "scratches.h"

namespace nkr {

struct SurfaceHit {
  Material m;     // the hit's material; a film whose thickness varies over the surface at this hit's thickness
  V3 ns;          // the shading normal, facing wo (see resolve_hit)
  bool emitting;  // the material emits and wo is on an emitting side
};

// `wo`: unit, from the hit towards the viewer. The shading normal is the interpolated one (smooth meshes),
// bumped by scratches on conductors; where it faces away from wo (near a smooth mesh's silhouette, or a deep
// bump) the geometric normal is used instead: a frame with wo below it has no valid BSDF, and this keeps such
// pixels lit, never black. Quads emit on the side their normal faces; spheres and meshes on both (from inside
// a sphere only BSDF sampling can find it, and light_pdf is then 0).
// Scene material `material` as it is at point p: a varying film at p's thickness, the colours carried in the
// path's lanes (what resolve_hit does to it; vcm.cpp remakes a stored vertex's material with it).
inline Material resolve_material(const Scene& s, int material, V3 p) {
  Material m = s.materials[material];
  if (m.film_ramp) m.film_nm = m.film_at(p), m.film_ramp = false;
  m.albedo = carried(m.albedo, m.albedo_spectrum), m.emission = carried(m.emission, m.emission_spectrum);
  return m;
}

inline SurfaceHit resolve_hit(const Scene& s, const Hit& h, V3 wo) {
  SurfaceHit r{resolve_material(s, h.material, h.p), h.ns, false};
  if (r.m.type == MaterialType::conductor && r.m.scratches > 0)
    r.ns = scratched_normal(h.ns, h.dpdu, h.p, r.m.scratches);
  if (dot(r.ns, wo) <= 0) r.ns = h.n;
  r.emitting = r.m.emits() && (h.front || h.light < 0 || s.lights[h.light].kind == Light::sphere);
  return r;
}

}  // namespace nkr
