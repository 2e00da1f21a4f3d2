#include "integrator.h"

#include <stdexcept>

#include "bsdf.h"
#include "scratches.h"

namespace nkr {
const char* integrator_name(IntegratorSettings::Method m) {
  switch (m) {
    case IntegratorSettings::Method::bdpt:
      return "bdpt";
    case IntegratorSettings::Method::path_light:
      return "path+light";
    default:
      return "path";
  }
}

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names{"path", "bdpt", "path+light"};
  return names;
}

IntegratorSettings::Method parse_integrator(const std::string& name) {
  for (auto m :
       {IntegratorSettings::Method::path, IntegratorSettings::Method::bdpt, IntegratorSettings::Method::path_light})
    if (name == integrator_name(m)) return m;
  throw std::invalid_argument("unknown integrator '" + name + "': expected path, bdpt or path+light");
}

V3 radiance(const Scene& s, Ray ray, Sampler& sampler, const IntegratorSettings& settings) {
  V3 l{0, 0, 0}, beta{1, 1, 1};
  bool specular = true;  // the camera ray counts as specular: emitters it sees are added fully
  float bsdf_pdf = 0;
  V3 prev_p{};
  for (int depth = 0;; ++depth) {
    Hit h;
    if (!s.intersect(ray, 1e30f, h)) {
      if (s.environment_map) {  // a light like the others: weighed against next-event estimation's density
        const float w = specular ? 1 : power_heuristic(bsdf_pdf, environment_pdf(s, ray.d));
        l += beta * s.environment_map->eval(ray.d) * w;
      } else {
        l += beta * s.environment;  // uniform: found by BSDF sampling only
      }
      break;
    }
    // A film whose thickness varies over the surface is looked up at this hit's thickness.
    const Material* material = &s.materials[h.material];
    Material at_hit;
    if (material->film_ramp) {
      at_hit = *material;
      at_hit.film_nm = material->film_at(h.p), at_hit.film_ramp = false;
      material = &at_hit;
    }
    const Material& m = *material;
    // Quads emit on the side their normal faces; spheres and meshes on both (from inside a sphere only
    // BSDF sampling can find it, and light_pdf is then 0, so the weight below is 1).
    const bool emitting_side = h.front || h.light < 0 || s.lights[h.light].kind == Light::sphere;
    if (m.emits() && emitting_side) {
      float w = 1;
      if (!specular && h.light >= 0) w = power_heuristic(bsdf_pdf, light_pdf(s, h.light, prev_p, ray.d, h.t));
      l += beta * m.emission * w;
    }
    if (depth >= settings.max_depth) break;

    // Shade with the shading normal (smooth meshes' interpolated one), bumped by scratches. Where it faces
    // away from the viewer (near a smooth mesh's silhouette, or a deep bump) the geometric normal is used
    // instead: a frame with wo below it has no valid BSDF, and this keeps such pixels lit, never black.
    V3 n = h.ns;
    if (m.type == MaterialType::conductor && m.scratches > 0) n = scratched_normal(h.ns, h.dpdu, h.p, m.scratches);
    if (dot(n, -ray.d) <= 0) n = h.n;
    const Frame frame(n);
    const V3 wo = frame.to_local(-ray.d);
    const V3 p = h.p + h.n * kRayEpsilon;  // offset along the geometric normal, towards the viewer

    if (!is_smooth(m, s.metals) && s.light_count() > 0) {  // next-event estimation
      const float u_pick = sampler.next1();
      const P2 u_light = sampler.next2();
      LightSample ls;
      if (sample_light(s, p, u_pick, u_light, ls)) {
        float pdf;
        const V3 f = eval_bsdf(m, s.metals, wo, frame.to_local(ls.wi), pdf);
        if ((f.x > 0 || f.y > 0 || f.z > 0) && dot(ls.wi, h.n) > 0 && !s.occluded({p, ls.wi}, ls.dist * (1 - 1e-4f)))
          l += beta * f * ls.le * (power_heuristic(ls.pdf, pdf) / ls.pdf);
      }
    } else {
      sampler.next1(), sampler.next2();  // keep the dimension count per bounce fixed
    }

    const P2 u = sampler.next2();
    const float u1 = sampler.next1();
    BsdfSample bs;
    if (!sample_bsdf(m, s.metals, wo, h.front, u, u1, bs)) break;
    const V3 wi = frame.to_world(bs.wi);
    beta *= bs.weight;
    specular = bs.specular;
    bsdf_pdf = bs.pdf;
    prev_p = p;
    // Only glass may send the path below the surface; a reflection that a bumped shading normal tilted
    // under the geometric one is absorbed rather than leaked through.
    const bool below = dot(wi, h.n) < 0;
    if (below && m.type != MaterialType::dielectric) break;
    ray = {below ? h.p - h.n * kRayEpsilon : p, wi};

    if (depth + 1 >= settings.rr_depth) {
      const float q = std::min(0.95f, max_component(beta));
      if (sampler.next1() >= q) break;
      beta = beta / q;
    } else {
      sampler.next1();
    }
  }
  return finite(l) ? l : V3{0, 0, 0};
}

}  // namespace nkr
