#include "path_tracer.h"

#include "bsdf.h"
#include "pixel_integrator.h"
#include "surface_hit.h"

namespace nkr {
namespace {

// Next-event estimation at surface point p (offset) with shading frame `frame`, for a path of throughput
// beta: the light's contribution weighed against BSDF sampling. Draws Dim::light_pick and Dim::light_point whether it
// is used or not, so that every bounce draws the same dimensions.
Color next_event(const Scene& s, const SurfaceHit& sh, const Hit& h, const Frame& frame, V3 wo, V3 p, Color beta,
                 Sampler& sampler) {
  const float u_pick = sampler.get1d(Dim::light_pick);
  const P2 u_light = sampler.get2d(Dim::light_point);
  if (is_smooth(sh.m, s.metals) || s.light_count() == 0) return {};
  LightSample ls;
  if (!sample_light(s, p, u_pick, u_light, ls)) return {};
  float pdf;
  const Color f = eval_bsdf(sh.m, s.metals, wo, frame.to_local(ls.wi), pdf);
  if (nonzero(f) && dot(ls.wi, h.n) > 0 && !s.occluded({p, ls.wi}, ls.dist * (1 - 1e-4f)))
    return beta * f * ls.le * (power_heuristic(ls.pdf, pdf) / ls.pdf);
  return {};
}

class PathTracer final : public PixelIntegrator {
 public:
  explicit PathTracer(const IntegratorSettings& settings) : settings_(settings) {}

 private:
  Color li(const Scene& s, const RenderSettings&, const Ray& camera_ray, Sampler& sampler,
           std::vector<Splat>&) const override;
  IntegratorSettings settings_;
};

Color PathTracer::li(const Scene& s, const RenderSettings&, const Ray& camera_ray, Sampler& sampler,
                     std::vector<Splat>&) const {
  Ray ray = camera_ray;
  Color l{0, 0, 0}, beta{1, 1, 1};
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
        l += beta * environment_radiance(s);  // uniform: found by BSDF sampling only
      }
      break;
    }
    const SurfaceHit sh = resolve_hit(s, h, -ray.d);
    if (sh.emitting) {
      float w = 1;
      if (!specular && h.light >= 0) w = power_heuristic(bsdf_pdf, light_pdf(s, h.light, prev_p, ray.d, h.t));
      l += beta * sh.m.emission * w;
    }
    if (depth >= settings_.max_depth) break;

    const Frame frame(sh.ns);
    const V3 wo = frame.to_local(-ray.d);
    const V3 p = h.p + h.n * kRayEpsilon;  // offset along the geometric normal, towards the viewer
    l += next_event(s, sh, h, frame, wo, p, beta, sampler);

    const P2 u = sampler.get2d(Dim::bsdf_dir);
    const float u1 = sampler.get1d(Dim::bsdf_pick);
    BsdfSample bs;
    if (!sample_bsdf(sh.m, s.metals, wo, h.front, u, u1, bs)) break;
    const V3 wi = frame.to_world(bs.wi);
    beta *= bs.weight;
    specular = bs.specular;
    bsdf_pdf = bs.pdf;
    prev_p = p;
    // Only glass may send the path below the surface; a reflection that a bumped shading normal tilted
    // under the geometric one is absorbed rather than leaked through.
    const bool below = dot(wi, h.n) < 0;
    if (below && sh.m.type != MaterialType::dielectric) break;
    ray = {below ? h.p - h.n * kRayEpsilon : p, wi};

    const float u_rr = sampler.get1d(Dim::roulette);
    if (depth + 1 >= settings_.rr_depth) {
      const float q = std::min(0.95f, max_component(beta));
      if (u_rr >= q) break;
      beta = beta / q;
    }
  }
  return finite(l) ? l : Color{0, 0, 0};
}

}  // namespace

std::unique_ptr<Integrator> make_path_tracer(const IntegratorSettings& settings) {
  return std::make_unique<PathTracer>(settings);
}

}  // namespace nkr
