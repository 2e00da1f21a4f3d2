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
inline SurfaceHit resolve_hit(const Scene& s, const Hit& h, V3 wo) {
  SurfaceHit r{s.materials[h.material], h.ns, false};
  if (r.m.film_ramp) r.m.film_nm = r.m.film_at(h.p), r.m.film_ramp = false;
  if (r.m.type == MaterialType::conductor && r.m.scratches > 0)
    r.ns = scratched_normal(h.ns, h.dpdu, h.p, r.m.scratches);
  if (dot(r.ns, wo) <= 0) r.ns = h.n;
  r.m.albedo = carried(r.m.albedo, r.m.albedo_spectrum), r.m.emission = carried(r.m.emission, r.m.emission_spectrum);
  r.emitting = r.m.emits() && (h.front || h.light < 0 || s.lights[h.light].kind == Light::sphere);
  return r;
}

}  // namespace nkr
