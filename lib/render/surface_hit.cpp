#include "surface_hit.h"

#include "scratches.h"

namespace nkr {

SurfaceHit resolve_hit(const Scene& s, const Hit& h, V3 wo) {
  SurfaceHit r{s.materials[h.material], h.ns, false};
  if (r.m.film_ramp) r.m.film_nm = r.m.film_at(h.p), r.m.film_ramp = false;
  if (r.m.type == MaterialType::conductor && r.m.scratches > 0)
    r.ns = scratched_normal(h.ns, h.dpdu, h.p, r.m.scratches);
  if (dot(r.ns, wo) <= 0) r.ns = h.n;
  r.emitting = r.m.emits() && (h.front || h.light < 0 || s.lights[h.light].kind == Light::sphere);
  return r;
}

}  // namespace nkr
