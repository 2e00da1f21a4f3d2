#include "path_vertex.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "bsdf.h"
#include "lanes.h"
#include "surface_hit.h"
#include "warp.h"

namespace nkr {
namespace {

float light_area(const Scene& s, int l) {
  const Light& light = s.lights[l];
  if (light.kind == Light::quad) return s.quads[light.shape].area;
  const float r = s.spheres[light.shape].r;
  return 4 * kPi * r * r;
}

// Shading normals make the adjoint BSDF differ from the BSDF (Veach 1997 §5.3, eq. 5.19): the factor that
// importance (light paths) carries through a vertex, wo towards the light, wi the new direction.
float shading_correction(const Vertex& v, V3 wo, V3 wi) {
  const float den = std::abs(dot(wo, v.ng)) * std::abs(dot(wi, v.ns));
  return den > 0 ? std::abs(dot(wo, v.ns)) * std::abs(dot(wi, v.ng)) / den : 0;
}

// Ray origins are offset along the geometric normal to the side the ray leaves on, as in the path tracer.
V3 offset(const Vertex& v, V3 d) {
  if (v.type == Vertex::kCamera) return v.p;
  return v.p + v.ng * (dot(d, v.ng) > 0 ? kRayEpsilon : -kRayEpsilon);
}

}  // namespace

namespace {

// Luminance-weighted power of light l (see EmitterChoice).
double light_power(const Scene& s, int l) { return luminance(s.lights[l].emission) * kPi * light_area(s, l); }

struct Box {
  V3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  void add(V3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void add(const Box& b) { add(b.lo), add(b.hi); }
  bool empty() const { return !(lo.x <= hi.x); }
  EmitterChoice::Aim sphere() const {  // the box's bounding sphere (a point: radius 1e-3)
    if (empty()) return {{0, 0, 0}, 1e-3f};
    return {(lo + hi) * 0.5f, std::max(1e-3f, 0.5f * length(hi - lo))};
  }
};

Box sphere_box(const Sphere& sp) { return {sp.c - V3{sp.r, sp.r, sp.r}, sp.c + V3{sp.r, sp.r, sp.r}}; }
Box quad_box(const Quad& q) {
  Box b;
  b.add(q.p), b.add(q.p + q.u), b.add(q.p + q.v), b.add(q.p + q.u + q.v);
  return b;
}

// The scene's bounding box, from its shapes (meshes by their BVH's root).
Box scene_box(const Scene& s) {
  Box b;
  for (const Sphere& sp : s.spheres) b.add(sphere_box(sp));
  for (const Quad& q : s.quads) b.add(quad_box(q));
  for (const Bvh& m : s.meshes)
    if (!m.nodes.empty()) b.add(m.nodes[0].lo), b.add(m.nodes[0].hi);
  return b;
}

// The boxes of the non-diffuse shapes: each sphere and quad, and of each mesh its non-diffuse triangles.
std::vector<Box> non_diffuse_boxes(const Scene& s) {
  auto glossy = [&](int m) {
    return m >= 0 && m < static_cast<int>(s.materials.size()) && s.materials[m].type != MaterialType::diffuse;
  };
  std::vector<Box> boxes;
  for (const Sphere& sp : s.spheres)
    if (glossy(sp.material)) boxes.push_back(sphere_box(sp));
  for (const Quad& q : s.quads)
    if (glossy(q.material)) boxes.push_back(quad_box(q));
  for (const Bvh& m : s.meshes) {
    Box b;
    for (const Triangle& t : m.tris)
      if (glossy(t.material)) b.add(t.a), b.add(t.b), b.add(t.c);
    if (!b.empty()) boxes.push_back(b);
  }
  if (boxes.size() > EmitterChoice::kMaxAims) {  // one sphere around them all: line_density stays cheap
    Box all;
    for (const Box& b : boxes) all.add(b);
    boxes = {all};
  }
  return boxes;
}

}  // namespace

EmitterChoice EmitterChoice::of(const Scene& s, float scene_fraction) {
  if (!(scene_fraction > 0 && scene_fraction <= 1))
    throw std::invalid_argument("--env-scene-fraction: expected a number in (0, 1], got " +
                                std::to_string(scene_fraction));
  EmitterChoice e;
  std::vector<double> power;
  for (size_t l = 0; l < s.lights.size(); ++l) power.push_back(light_power(s, static_cast<int>(l)));
  if (s.environment_map && s.environment_map->emits()) {
    const Aim all = scene_box(s).sphere();
    e.center = all.center, e.radius = all.radius;
    e.pdf_pos = 1 / (kPi * e.radius * e.radius);
    e.env = static_cast<int>(power.size());
    power.push_back(kPi * e.radius * e.radius * s.environment_map->radiance_integral());
    if (scene_fraction < 1)
      for (const Box& b : non_diffuse_boxes(s)) {
        e.aims.push_back(b.sphere());
        e.aim_area += kPi * e.aims.back().radius * e.aims.back().radius;
        e.aim_cdf.push_back(e.aim_area);
      }
    for (float& x : e.aim_cdf) x /= e.aim_area;
    if (!e.aim_cdf.empty()) e.aim_cdf.back() = 1;
    e.scene_fraction = e.aims.empty() ? 1 : scene_fraction;
  }
  double total = 0;
  for (double& p : power) total += p = std::isfinite(p) && p > 0 ? p : 0;
  for (size_t i = 0; i < power.size(); ++i) {  // no power at all (black emitters): uniform
    const double p = total > 0 ? power[i] / total : 1.0 / power.size();
    e.cdf.push_back(static_cast<float>((i > 0 ? e.cdf.back() : 0) + p));
  }
  if (!e.cdf.empty()) e.cdf.back() = 1;
  return e;
}

// The big disk's term needs no test: every line through a point of the scene passes within R of its centre,
// and only such lines reach this (from a vertex on a surface). An aim's disk of radius r, chosen with
// probability (1 − f) π r² / A, has density 1 / (π r²) on the lines it covers: (1 − f) / A for each.
float EmitterChoice::line_density(V3 x, V3 w) const {
  float d = scene_fraction * pdf_pos;
  if (scene_fraction >= 1) return d;
  int covering = 0;
  for (const Aim& a : aims) {
    const V3 q = x - a.center, perp = q - w * dot(q, w);
    covering += dot(perp, perp) < a.radius * a.radius;
  }
  return d + (1 - scene_fraction) * covering / aim_area;
}

int EmitterChoice::sample(float u, float& p) const {
  const int n = static_cast<int>(cdf.size());
  int l = static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
  l = std::min(l, n - 1);
  while (l > 0 && prob(l) <= 0) --l;  // never a light of zero probability (u at a cdf step)
  p = prob(l);
  return l;
}

// The light's choice, then a uniform point on it; the environment: its choice, then its direction.
float pdf_light_origin(const PathContext& c, const Vertex& x0) {
  const float pick = c.emitters.prob(x0.light);
  if (x0.infinite) return pick * c.s.environment_map->pdf(-x0.ng);
  return pick / light_area(c.s, x0.light);
}

V3 direction(const Vertex& a, const Vertex& b) {
  if (b.infinite) return -b.ng;
  if (a.infinite) return a.ng;
  return normalize(b.p - a.p);
}

// A solid-angle density at `from` towards `to` as a density per unit area at `to` (pbrt-v3's ConvertDensity).
float to_area(float pdf, const Vertex& from, const Vertex& to) {
  if (to.infinite) return pdf;
  const V3 d = to.p - from.p;
  const float d2 = dot(d, d);
  if (!(d2 > 0)) return 0;
  if (to.type != Vertex::kCamera) pdf *= std::abs(dot(to.ng, d)) / std::sqrt(d2);
  return pdf / d2;
}

// Emission leaves an area light cosine-distributed about its normal (pdf cos θ / π); the environment's light
// subpaths start on a disk perpendicular to its direction, of the mixture's density (pbrt-v3's PdfLight).
float pdf_emit(const PathContext& c, const Vertex& light, const Vertex& to) {
  if (light.infinite)
    return c.emitters.line_density(to.p, light.ng) * (to.type == Vertex::kCamera ? 1 : std::abs(dot(to.ng, light.ng)));
  const V3 d = normalize(to.p - light.p);
  const float cos = dot(light.ng, d);
  return cos > 0 ? to_area(cos / kPi, light, to) : 0;
}

// The BSDF f (no cosine) at surface vertex v for scattering between v.wo and wi (unit, world).
Color bsdf_f(const Scene& s, const Vertex& v, V3 wi, bool importance) {
  if (v.delta || dot(wi, v.ng) <= 0) return {};  // every connectible BSDF here reflects only
  if (v.m.type == MaterialType::diffuse) {       // Lambert without the frame: most vertices in a room are
    if (!(dot(wi, v.ns) > 0 && dot(v.wo, v.ns) > 0)) return {};
    const Color f = v.m.albedo * (1 / kPi);
    return importance ? f * shading_correction(v, v.wo, wi) : f;
  }
  const Frame frame(v.ns);
  const V3 lo = frame.to_local(v.wo), li = frame.to_local(wi);
  if (li.z <= 0) return {};
  float pdf;
  Color f = eval_bsdf(v.m, s.metals, lo, li, pdf) / li.z;  // eval_bsdf is f cos θi
  if (importance) f = f * shading_correction(v, v.wo, wi);
  return f;
}

// Solid-angle density with which surface vertex v (reached from `prev`) samples direction wn (unit).
float pdf_dir(const PathContext& c, const Vertex& v, const Vertex& prev, V3 wn) {
  if (v.delta) return 1;  // as the walk counts a specular direction (a merge asks it of the merged vertex's)
  if (dot(wn, v.ng) <= 0) return 0;
  if (v.m.type == MaterialType::diffuse) {  // cos θ / π, as eval_bsdf has it, without the frame
    const float cos = dot(wn, v.ns);
    return cos > 0 && dot(direction(v, prev), v.ns) > 0 ? cos / kPi : 0;
  }
  const Frame frame(v.ns);
  float p = 0;
  eval_bsdf(v.m, c.s.metals, frame.to_local(direction(v, prev)), frame.to_local(wn), p);
  return p;
}

// Density per unit area at `next` with which vertex v (reached from `prev`) samples next (pbrt-v3's Vertex::Pdf).
float pdf(const PathContext& c, const Vertex& v, const Vertex* prev, const Vertex& next) {
  if (v.type == Vertex::kLight) return pdf_emit(c, v, next);
  const V3 wn = direction(v, next);
  const float p = v.type == Vertex::kCamera ? c.s.camera.pdf_dir(wn, c.aspect) : pdf_dir(c, v, *prev, wn);
  return to_area(p, v, next);
}

// Cosines at both ends over the squared distance (the geometry term; shading normals at surfaces).
float geometry(const Vertex& a, const Vertex& b) {
  const V3 d = b.p - a.p;
  const float d2 = dot(d, d);
  if (!(d2 > 0)) return 0;
  const V3 w = d / std::sqrt(d2);
  auto cosine = [](const Vertex& v, V3 w) {
    return v.type == Vertex::kCamera ? 1 : std::abs(dot(v.type == Vertex::kLight ? v.ng : v.ns, w));
  };
  return cosine(a, w) * cosine(b, w) / d2;
}

bool visible(const Scene& s, const Vertex& a, const Vertex& b) {
  const V3 oa = offset(a, b.p - a.p), ob = offset(b, a.p - b.p), d = ob - oa;
  const float dist = length(d);
  return dist > 0 && !s.occluded({oa, d / dist}, dist * (1 - 1e-4f));
}

namespace {

// The dimensions a walk draws at each vertex: the camera's and the light's subpaths have their own, so that
// a structured sampler serves each vertex of each subpath from one set whatever the other's length.
struct WalkDims {
  Dim dir, pick, roulette;
};
constexpr WalkDims kCameraWalk{Dim::bsdf_dir, Dim::bsdf_pick, Dim::roulette};
constexpr WalkDims kLightWalk{Dim::light_bsdf_dir, Dim::light_bsdf_pick, Dim::light_roulette};

// Whether the sample's own wavelengths are down to the hero (a dispersive refraction terminated the others).
bool hero_only() {
  const PathSpectrum* own = own_path_spectrum();
  return own && own->hero_only;
}

// Extends a subpath from path[n − 1] along `ray` (pbrt-v3's RandomWalk): beta is its throughput, pdf_dir the
// solid-angle density of ray's direction. Returns the vertex count. A camera path escaping to an emitting map
// ends on an environment vertex (its radiance weighed by mis_weight like any light's); the uniform environment
// goes to `escaped` with weight 1 (only camera paths find it).
int walk(const PathContext& c, Ray ray, Sampler& sampler, Color beta, float pdf_dir, bool importance, Vertex* path,
         int n, int max_n, Color& escaped) {
  const Scene& s = c.s;
  const WalkDims& dims = importance ? kLightWalk : kCameraWalk;
  const float beta0 = max_component(beta);  // Russian roulette looks at the throughput relative to the start
  int bounces = 0;
  while (n < max_n) {
    Hit h;
    if (!s.intersect(ray, 1e30f, h)) {
      if (importance) break;
      if (c.emitters.env >= 0) {
        Vertex& v = path[n++];
        v = Vertex{};
        v.type = Vertex::kLight, v.infinite = true, v.light = c.emitters.env;
        v.p = ray.o + ray.d, v.ng = v.ns = -ray.d, v.beta = beta, v.le = s.environment_map->eval(ray.d);
        v.pdf_fwd = pdf_dir;  // per unit solid angle (to_area)
        v.hero_only = hero_only();
      } else if (!s.environment_map) {
        escaped += beta * environment_radiance(s);
      }
      break;
    }
    Vertex& v = path[n];
    Vertex& prev = path[n - 1];
    const SurfaceHit sh = resolve_hit(s, h, -ray.d);
    v = Vertex{};
    v.m = sh.m, v.ns = sh.ns, v.material = h.material;
    v.p = h.p, v.ng = h.n, v.front = h.front, v.wo = -ray.d, v.beta = beta;
    v.pdf_fwd = to_area(pdf_dir, prev, v);
    v.hero_only = hero_only();
    // Only outsides of listed lights are reachable by light sampling, the rest is found by camera paths alone
    // (light = -1: weight 1).
    if (!importance && sh.emitting) {
      v.le = v.m.emission;
      v.light = h.front ? h.light : -1;
    }
    ++n;
    if (n >= max_n) break;

    const Frame frame(v.ns);
    const V3 wo = frame.to_local(v.wo);
    const P2 u = sampler.get2d(dims.dir);
    const float u1 = sampler.get1d(dims.pick);
    BsdfSample bs;
    if (!sample_bsdf(v.m, s.metals, wo, h.front, u, u1, bs)) break;
    const V3 wi = frame.to_world(bs.wi);
    const bool below = dot(wi, h.n) < 0;
    if (below && v.m.type != MaterialType::dielectric) break;  // as the path tracer: no leaks through bumps
    if (importance) {
      // Importance is not compressed by refraction (Veach 1997 §5.2): only radiance carries the 1/η².
      beta *= v.m.type == MaterialType::dielectric ? Color{1, 1, 1} : bs.weight * shading_correction(v, v.wo, wi);
    } else {
      beta *= bs.weight;
    }
    float pdf_rev = 0;
    if (bs.specular) {
      // A specular direction's density is a delta that every strategy sampling it shares: it counts as 1 per
      // unit solid angle both ways (SmallVCM's convention), so that the next vertex's density per unit area
      // is the segment's cos / d², not a 0 that MIS would read as 1 per unit area in the scene's units.
      v.delta = true, pdf_dir = 1, pdf_rev = 1;
    } else {
      pdf_dir = bs.pdf;
      eval_bsdf(v.m, s.metals, bs.wi, wo, pdf_rev);
    }
    prev.pdf_rev = to_area(pdf_rev, v, prev);
    ray = {below ? h.p - h.n * kRayEpsilon : h.p + h.n * kRayEpsilon, wi};
    if (++bounces >= c.set.rr_depth) {
      const float q = std::min(0.95f, max_component(beta) / beta0);
      if (sampler.get1d(dims.roulette) >= q) break;
      beta = beta / q;
    } else {
      sampler.get1d(dims.roulette);  // keep the dimension count per vertex fixed
    }
  }
  return n;
}

// A point on a light, uniform by area, with its outward normal.
void sample_light_point(const Scene& s, int l, P2 u, V3& p, V3& n) {
  const Light& light = s.lights[l];
  if (light.kind == Light::quad) {
    const Quad& q = s.quads[light.shape];
    p = q.p + u.x * q.u + u.y * q.v, n = q.n;
    return;
  }
  // Uniform on the sphere: z uniform in [−1, 1] (Archimedes' hat-box theorem), φ uniform.
  const Sphere& sp = s.spheres[light.shape];
  const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u.y;
  n = {r * std::cos(phi), r * std::sin(phi), z};
  p = sp.c + sp.r * n;
}

}  // namespace

int camera_subpath(const PathContext& c, const Ray& ray, Sampler& sampler, Vertex* path, Color& escaped) {
  path[0] = Vertex{};
  path[0].type = Vertex::kCamera, path[0].p = ray.o, path[0].beta = {1, 1, 1};
  const int max_n = c.set.max_depth + 2;  // the camera and max_depth + 1 hits
  return walk(c, ray, sampler, {1, 1, 1}, c.s.camera.pdf_dir(ray.d, c.aspect), false, path, 1, max_n, escaped);
}

namespace {

// A light subpath from the environment map (pbrt-v3's InfiniteAreaLight::Sample_Le): a direction wi (towards
// the sky) from the map's distribution, u_dir, then the disk (u_disk_pick: the whole scene's or an aim's, see
// EmitterChoice) and an origin uniform on it, u_disk, perpendicular to wi, the ray leaving along −wi from
// outside the scene's bounding sphere.
int environment_subpath(const PathContext& c, Sampler& sampler, float pick, float u_disk_pick, P2 u_dir, P2 u_disk,
                        Vertex* path) {
  const EmitterChoice& e = c.emitters;
  V3 wi;
  Color le;
  float pdf_dir;
  if (!c.s.environment_map->sample(u_dir, wi, le, pdf_dir)) return 0;
  EmitterChoice::Aim disk{e.center, e.radius};
  float out = e.radius;  // how far along wi the disk is from its centre: every shape is behind it
  if (u_disk_pick >= e.scene_fraction) {
    const float u = (u_disk_pick - e.scene_fraction) / (1 - e.scene_fraction);
    const auto it = std::upper_bound(e.aim_cdf.begin(), e.aim_cdf.end(), u);
    const size_t i = std::min(e.aims.size() - 1, static_cast<size_t>(it - e.aim_cdf.begin()));
    disk = e.aims[i], out = e.radius + length(disk.center - e.center);
  }
  const P2 d = square_to_disk(u_disk);
  Vertex& v = path[0];
  v = Vertex{};
  v.type = Vertex::kLight, v.infinite = true, v.light = e.env, v.le = le;
  v.p = disk.center + Frame(wi).to_world(V3{d.x * disk.radius, d.y * disk.radius, out}), v.ng = v.ns = -wi;
  v.pdf_fwd = pick * pdf_dir;  // per unit solid angle
  v.beta = le / v.pdf_fwd;
  // Le cos θ / (p_pick p_pos p_dir): the disk is perpendicular to the ray, cos θ = 1; p_pos the mixture's.
  const Color beta = le / (pick * e.line_density(v.p, v.ng) * pdf_dir);
  Color unused;
  const int n = walk(c, {v.p, v.ng}, sampler, beta, pdf_dir, true, path, 1, c.set.max_depth + 1, unused);
  if (n > 1) path[1].pdf_fwd = pdf_emit(c, path[0], path[1]);  // per unit area of the disk, projected
  return n;
}

}  // namespace

int light_subpath(const PathContext& c, Sampler& sampler, Vertex* path) {
  const Scene& s = c.s;
  const float u_pick = sampler.get1d(Dim::emit_pick);
  const P2 u_pos = sampler.get2d(Dim::emit_point), u_dir = sampler.get2d(Dim::emit_dir);
  if (c.emitters.cdf.empty()) return 0;
  float pick;
  const int l = c.emitters.sample(u_pick, pick);
  if (l == c.emitters.env) {
    // u_pick within the map's share of the cdf, rescaled to [0, 1): uniform, and chooses its disk.
    const float lo = l > 0 ? c.emitters.cdf[l - 1] : 0;
    const float u_disk = std::clamp((u_pick - lo) / pick, 0.0f, 0x1.fffffep-1f);
    return environment_subpath(c, sampler, pick, u_disk, u_pos, u_dir, path);
  }
  Vertex& v = path[0];
  v = Vertex{};
  v.type = Vertex::kLight, v.light = l, v.le = emitted(s.lights[l]);
  sample_light_point(s, l, u_pos, v.p, v.ng);
  v.ns = v.ng;
  v.pdf_fwd = pdf_light_origin(c, v);
  const V3 local = square_to_cosine_hemisphere(u_dir);
  if (!(local.z > 0)) return 1;
  const V3 d = Frame(v.ng).to_world(local);
  v.beta = v.le / v.pdf_fwd;
  // Le cos θ / (p_pos p_dir) with p_dir = cos θ / π.
  const Color beta = v.le * (kPi / v.pdf_fwd);
  Color unused;
  return walk(c, {v.p + v.ng * kRayEpsilon, d}, sampler, beta, local.z / kPi, true, path, 1, c.set.max_depth + 1,
              unused);
}

// Density per unit area at light vertex x0 of next-event estimation from x1 (sample_light: uniform by area on
// quads, uniform in the subtended cone on spheres).
float pdf_nee(const Scene& s, const Vertex& x0, const Vertex& x1) {
  if (x0.infinite) return environment_pdf(s, -x0.ng);
  const V3 x = x1.p + x1.ng * kRayEpsilon, d = x0.p - x;
  const float d2 = dot(d, d), dist = std::sqrt(d2);
  if (!(dist > 0)) return 0;
  const V3 wi = d / dist;
  return light_pdf(s, x0.light, x, wi, dist) * std::abs(dot(x0.ng, wi)) / d2;
}

// The MIS weight of strategy (s, t) by the power heuristic: 1 / Σ_i (p_i / p_s)², the ratios walked outwards
// from the connection (pbrt-v3's MISWeight, squared). `sampled` replaces light[0] (s = 1) or camera[0] (t = 1).
float mis_weight(const PathContext& c, const Vertex* light, int s, const Vertex* cam, int t, const Vertex& sampled) {
  if (s + t == 2) return 1;
  const Vertex* qs = s == 1 ? &sampled : s > 1 ? &light[s - 1] : nullptr;
  const Vertex* pt = t == 1 ? &sampled : &cam[t - 1];
  const Vertex* qs_minus = s > 1 ? &light[s - 2] : nullptr;
  const Vertex* pt_minus = t > 1 ? &cam[t - 2] : nullptr;
  // The reverse densities the connection gives the four vertices around it.
  const float pt_rev = s > 0 ? pdf(c, *qs, qs_minus, *pt) : pdf_light_origin(c, *pt);
  const float pt_minus_rev = !pt_minus ? 0 : s > 0 ? pdf(c, *pt, qs, *pt_minus) : pdf_emit(c, *pt, *pt_minus);
  const float qs_rev = qs ? pdf(c, *pt, pt_minus, *qs) : 0;
  const float qs_minus_rev = qs_minus ? pdf(c, *qs, pt, *qs_minus) : 0;
  // The chain gives the light vertex x0 the density a light subpath starts with (chosen by power, then
  // uniform by area, or the map's direction); strategy s = 1 draws it by next-event estimation instead (chosen
  // uniformly; the cone on spheres), k times as densely.
  const Vertex& x0 = s == 0 ? *pt : s == 1 ? sampled : light[0];
  const Vertex* x1 = s == 0 ? pt_minus : s == 1 ? pt : &light[1];
  const float origin = pdf_light_origin(c, x0);
  const float k = x1 && x1->type == Vertex::kSurface && origin > 0 ? pdf_nee(c.s, x0, *x1) / origin : 1;
  const float k2 = k * k;
  auto ratio = [](float rev, float fwd) {
    const float r = (rev != 0 ? rev : 1) / (fwd != 0 ? fwd : 1);  // a density the walk left 0 stands for 1 (pbrt's remap0)
    return r * r;
  };
  float sum = 0, r = 1;
  for (int i = t - 1; i > 0; --i) {  // strategy s + t − i
    const float rev = i == t - 1 ? pt_rev : i == t - 2 ? pt_minus_rev : cam[i].pdf_rev;
    r *= ratio(rev, cam[i].pdf_fwd);
    if (!(i != t - 1 && cam[i].delta) && !cam[i - 1].delta && c.uses(s + t - i, i)) sum += s + t - i == 1 ? r * k2 : r;
  }
  r = 1;
  for (int i = s - 1; i >= 0; --i) {  // strategy i
    const Vertex& v = i == s - 1 ? *qs : light[i];
    const float rev = i == s - 1 ? qs_rev : i == s - 2 ? qs_minus_rev : light[i].pdf_rev;
    r *= ratio(rev, v.pdf_fwd);
    const bool delta = i != s - 1 && v.delta, delta_before = i > 0 && light[i - 1].delta;  // area lights are not delta
    if (!delta && !delta_before && c.uses(i, s + t - i)) sum += i == 1 ? r * k2 : r;
  }
  if (s == 1 && k2 > 0) sum /= k2;  // every other strategy against the true density of this one
  return 1 / (1 + sum);
}

}  // namespace nkr
