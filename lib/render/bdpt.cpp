#include "bdpt.h"

#include <mutex>
#include <optional>

#include "scene.h"

namespace nkr {
namespace {

// s = 0: camera vertex t − 1 is on a light.
Color hit_light(const PathContext& c, const Vertex* light, const Vertex* cam, int t) {
  const Vertex& pt = cam[t - 1];
  if (!nonzero(pt.le)) return {};
  const Vertex sampled;
  const float w = pt.light < 0 ? 1 : mis_weight(c, light, 0, cam, t, sampled);
  return pt.beta * pt.le * w;
}

// t = 1, light tracing: light vertex s − 1 seen through a lens point; false when it does not reach the film.
bool light_tracing(const PathContext& c, const Vertex* light, int si, const Vertex* cam, Sampler& sampler, int width,
                   int height, Splat& splat) {
  const Scene& s = c.s;
  const P2 u = sampler.get2d(Dim::lens_point);
  const Vertex& qs = light[si - 1];
  if (qs.delta) return false;
  Vertex sampled;
  sampled.type = Vertex::kCamera, sampled.p = s.camera.lens_point(u);
  P2 raster;
  if (!s.camera.raster(sampled.p, qs.p, c.aspect, raster)) return false;
  const V3 d = sampled.p - qs.p;
  const float d2 = dot(d, d);
  const V3 w = d / std::sqrt(d2);
  // We / pdf with pdf = d² / (cos θ · lens area) per unit solid angle at qs (pbrt-v3's Sample_Wi).
  const float cos_cam = dot(w, normalize(s.camera.position - s.camera.look_at));
  const float we = s.camera.importance(-w, c.aspect) * cos_cam * s.camera.lens_area() / d2;
  const Color contrib = qs.beta * bsdf_f(s, qs, w, true) * (std::abs(dot(w, qs.ns)) * we);
  if (!nonzero(contrib) || !visible(s, qs, sampled)) return false;
  const int px = std::min(width - 1, static_cast<int>(raster.x * width)),
            py = std::min(height - 1, static_cast<int>(raster.y * height));
  splat = {static_cast<uint32_t>(py * width + px), contrib * mis_weight(c, light, si, cam, 1, sampled)};
  return true;
}

// s = 1, next-event estimation from camera vertex t − 1, with the path tracer's light sampling.
Color next_event(const PathContext& c, const Vertex* light, const Vertex* cam, int t, Sampler& sampler) {
  const Scene& s = c.s;
  const Vertex& pt = cam[t - 1];
  const float u_pick = sampler.get1d(Dim::light_pick);
  const P2 u = sampler.get2d(Dim::light_point);
  if (pt.delta) return {};
  const V3 x = pt.p + pt.ng * kRayEpsilon;
  LightSample ls;
  if (!sample_light(s, x, u_pick, u, ls)) return {};
  const Color contrib = pt.beta * bsdf_f(s, pt, ls.wi, false) * ls.le * (std::abs(dot(ls.wi, pt.ns)) / ls.pdf);
  if (!nonzero(contrib) || s.occluded({x, ls.wi}, ls.dist * (1 - 1e-4f))) return {};
  Vertex sampled;
  sampled.type = Vertex::kLight, sampled.le = ls.le;
  if (ls.light < 0) {  // the environment map, at infinity
    sampled.infinite = true, sampled.light = c.emitters.env;
    sampled.p = x + ls.wi, sampled.ng = sampled.ns = -ls.wi;
  } else {
    sampled.light = ls.light, sampled.p = ls.p, sampled.ng = sampled.ns = ls.n;
  }
  sampled.pdf_fwd = pdf_light_origin(c, sampled);
  return contrib * mis_weight(c, light, 1, cam, t, sampled);
}

// s, t ≥ 2: light vertex s − 1 joined to camera vertex t − 1.
Color connect(const PathContext& c, const Vertex* light, int si, const Vertex* cam, int t) {
  const Vertex &qs = light[si - 1], &pt = cam[t - 1];
  if (qs.delta || pt.delta) return {};
  const V3 w = normalize(pt.p - qs.p);
  const Color contrib = qs.beta * bsdf_f(c.s, qs, w, true) * bsdf_f(c.s, pt, -w, false) * pt.beta * geometry(qs, pt);
  if (!nonzero(contrib) || !visible(c.s, qs, pt)) return {};
  const Vertex sampled;
  return contrib * mis_weight(c, light, si, cam, t, sampled);
}

Color radiance(const PathContext& c, const Ray& ray, Sampler& sampler, int width, int height,
               std::vector<Splat>& splats, std::vector<StrategyRecord>* record) {
  const Scene& s = c.s;
  const IntegratorSettings& settings = c.set;
  thread_local std::vector<Vertex> cam_path, light_path;  // reused: no allocation per sample
  cam_path.resize(settings.max_depth + 2), light_path.resize(settings.max_depth + 1);
  Vertex *cam = cam_path.data(), *light = light_path.data();
  Color l{0, 0, 0};
  const int nc = camera_subpath(c, ray, sampler, cam, l);
  if (record && nonzero(l)) record->push_back({0, nc + 1, l});  // the escaped uniform environment
  const int nl = light_subpath(c, sampler, light);
  auto keep = [&](int si, int ti, Color v) {
    if (!finite(v) || !nonzero(v)) return false;
    if (record) record->push_back({si, ti, v});
    return true;
  };
  // Next-event estimation (s = 1) draws its own light point: it needs no light subpath (an environment map
  // alone has none).
  const int s_max = std::max(nl, s.light_count() > 0 ? 1 : 0);
  for (int t = 1; t <= nc; ++t)
    for (int si = 0; si <= s_max; ++si) {
      const int depth = si + t - 2;
      if ((si == 1 && t == 1) || depth < 0 || depth > settings.max_depth || !c.uses(si, t)) continue;
      if (cam[t - 1].infinite && si > 0) break;  // the environment vertex ends the path: only s = 0
      if (t == 1) {                              // si ≥ 2
        Splat splat;
        if (light_tracing(c, light, si, cam, sampler, width, height, splat) && keep(si, 1, splat.l))
          splats.push_back(splat);
        continue;
      }
      const Color v = si == 0   ? hit_light(c, light, cam, t)
                      : si == 1 ? next_event(c, light, cam, t, sampler)
                                : connect(c, light, si, cam, t);
      if (keep(si, t, v)) l += v;
    }
  return finite(l) ? l : Color{0, 0, 0};
}

class Bdpt final : public PixelIntegrator {
 public:
  Bdpt(const IntegratorSettings& settings, Strategies strategies)
      : PixelIntegrator(bdpt_layout(settings)), settings_(settings), strategies_(strategies) {}

 private:
  Color li(const Scene& s, const RenderSettings& rs, const Ray& ray, Sampler& sampler,
           std::vector<Splat>& splats) const override {
    const float aspect = static_cast<float>(rs.width) / rs.height;
    // The context (its EmitterChoice allocates) is made once, for the first render's scene and film; another
    // render of the same integrator with others makes its own per sample.
    std::call_once(once_, [&] { context_.emplace(PathContext{s, settings_, aspect, strategies_}); });
    if (&context_->s == &s && context_->aspect == aspect)
      return radiance(*context_, ray, sampler, rs.width, rs.height, splats, nullptr);
    return bdpt_radiance(s, ray, sampler, settings_, rs.width, rs.height, splats, nullptr, strategies_);
  }
  IntegratorSettings settings_;
  Strategies strategies_;
  mutable std::once_flag once_;
  mutable std::optional<PathContext> context_;
};

}  // namespace

Color bdpt_radiance(const Scene& s, const Ray& ray, Sampler& sampler, const IntegratorSettings& settings, int width,
                    int height, std::vector<Splat>& splats, std::vector<StrategyRecord>* record,
                    Strategies strategies) {
  return radiance(PathContext{s, settings, static_cast<float>(width) / height, strategies}, ray, sampler, width, height,
                  splats, record);
}

SampleLayout bdpt_layout(const IntegratorSettings& settings) {
  // The camera subpath as the path tracer lays it out (its next-event estimation at camera vertex t is the
  // path tracer's at bounce t − 2); the light subpath's dimensions after all of them, interleaved likewise.
  SampleLayout l = SampleLayout::path_tracer();
  const uint32_t vertices = static_cast<uint32_t>(settings.max_depth) + 2;
  const uint32_t base2 = 2 + 2 * vertices, base1 = 3 * vertices;
  l[Dim::emit_point] = {base2, 0}, l[Dim::emit_dir] = {base2 + 1, 0};
  l[Dim::light_bsdf_dir] = {base2 + 2, 2}, l[Dim::lens_point] = {base2 + 3, 2};
  l[Dim::emit_pick] = {base1, 0}, l[Dim::light_bsdf_pick] = {base1 + 1, 2}, l[Dim::light_roulette] = {base1 + 2, 2};
  return l;
}

std::unique_ptr<Integrator> make_bdpt(const IntegratorSettings& settings, Strategies strategies) {
  return std::make_unique<Bdpt>(settings, strategies);
}

}  // namespace nkr
