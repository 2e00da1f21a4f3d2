#include "scene.h"

#include <stdexcept>

#include "warp.h"

namespace nkr {

void Scene::collect_lights() {
  lights.clear();
  for (size_t i = 0; i < quads.size(); ++i) {
    const Material& m = materials[quads[i].material];
    quads[i].light = -1;
    if (m.emits() && quads[i].area > 0)
      quads[i].light = static_cast<int>(lights.size()),
      lights.push_back({Light::quad, static_cast<int>(i), m.emission});
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Material& m = materials[spheres[i].material];
    spheres[i].light = -1;
    if (m.emits() && spheres[i].r > 0)
      spheres[i].light = static_cast<int>(lights.size()),
      lights.push_back({Light::sphere, static_cast<int>(i), m.emission});
  }
}

bool Scene::intersect(const Ray& r, float tmax, Hit& h) const {
  bool hit = false;
  for (const Sphere& s : spheres)
    if (s.intersect(r, tmax, h)) hit = true, tmax = h.t;
  for (const Quad& q : quads)
    if (q.intersect(r, tmax, h)) hit = true, tmax = h.t;
  for (const Bvh& b : meshes)
    if (b.intersect(r, tmax, h)) hit = true, tmax = h.t;
  return hit;
}

bool Scene::occluded(const Ray& r, float tmax) const {
  Hit h;
  for (const Sphere& s : spheres)
    if (s.intersect(r, tmax, h)) return true;
  for (const Quad& q : quads)
    if (q.intersect(r, tmax, h)) return true;
  for (const Bvh& b : meshes)
    if (b.intersect(r, tmax, h)) return true;
  return false;
}

namespace {
// cos of the half-angle a sphere subtends from x; negative when x is inside it.
float sphere_cos_max(const Sphere& s, V3 x) {
  const float d2 = dot(s.c - x, s.c - x);
  if (d2 <= s.r * s.r) return -1;
  return std::sqrt(std::max(0.0f, 1 - s.r * s.r / d2));
}
}  // namespace

bool sample_light(const Scene& s, V3 x, float u_pick, P2 u, LightSample& out) {
  const int n = s.light_count();
  if (n == 0) return false;
  const int l = std::min(n - 1, static_cast<int>(u_pick * n));
  out.pick = 1 / static_cast<float>(n);
  if (l == static_cast<int>(s.lights.size())) {  // the environment map, at infinity
    float pdf;
    if (!s.environment_map->sample(u, out.wi, out.le, pdf)) return false;
    out.light = -1, out.dist = 1e30f, out.pdf = pdf / n;
    return true;
  }
  out.light = l;
  const Light& light = s.lights[l];
  if (light.kind == Light::quad) {
    const Quad& q = s.quads[light.shape];
    const V3 y = q.p + u.x * q.u + u.y * q.v, d = y - x;
    const float dist2 = dot(d, d), dist = std::sqrt(dist2);
    if (dist <= 0) return false;
    const V3 wi = d / dist;
    const float cos_l = -dot(q.n, wi);  // quads emit on the side their normal faces
    if (cos_l <= 0) return false;
    out.wi = wi, out.dist = dist, out.le = emitted(light), out.pdf = dist2 / (cos_l * q.area * n);
    out.p = x + wi * dist, out.n = q.n;
    return true;
  }
  // Spheres: uniform in the cone they subtend (pbrt-v3 §14.2.2), then the point where that ray meets them.
  const Sphere& sp = s.spheres[light.shape];
  const float cos_max = sphere_cos_max(sp, x);
  if (cos_max < 0) return false;
  const Frame f(normalize(sp.c - x));
  const V3 wi = f.to_world(square_to_cone(u, cos_max));
  Hit h;
  float dist;
  if (sp.intersect({x, wi}, 1e30f, h))
    dist = h.t;
  else
    dist = dot(sp.c - x, wi);  // grazing the silhouette: take the tangent point
  out.wi = wi, out.dist = dist, out.le = emitted(light), out.pdf = 1 / (2 * kPi * (1 - cos_max) * n);
  out.p = x + wi * dist, out.n = normalize(out.p - sp.c);
  return out.pdf > 0 && std::isfinite(out.pdf);
}

float light_pdf(const Scene& s, int l, V3 x, V3 wi, float t) {
  const Light& light = s.lights[l];
  const float n = static_cast<float>(s.light_count());
  if (light.kind == Light::quad) {
    const Quad& q = s.quads[light.shape];
    const float cos_l = -dot(q.n, wi);
    return cos_l > 0 ? t * t / (cos_l * q.area * n) : 0;
  }
  const float cos_max = sphere_cos_max(s.spheres[light.shape], x);
  return cos_max < 0 || cos_max >= 1 ? 0 : 1 / (2 * kPi * (1 - cos_max) * n);
}

float environment_pdf(const Scene& s, V3 wi) {
  if (!s.environment_map || !s.environment_map->emits()) return 0;
  return s.environment_map->pdf(wi) / s.light_count();
}

Scene default_scene(MetalLibrary metals) {
  Scene s;
  s.metals = std::move(metals);
  auto material = [&](Material m) {
    s.materials.push_back(m);
    return static_cast<int>(s.materials.size()) - 1;
  };
  auto diffuse = [&](Color albedo) {
    Material m;
    m.albedo = albedo;
    return material(m);
  };
  auto metal = [&](const char* name, float roughness) {
    Material m;
    m.type = MaterialType::conductor, m.metal = s.metals.find(name), m.roughness = roughness;
    if (m.metal < 0)
      throw std::runtime_error(std::string("default scene: metal '") + name + "' not in the library (" +
                               s.metals.known_names() + ")");
    return material(m);
  };
  // Albedos of the Cornell box's measured paints, reduced to sRGB (as in Mitsuba's and pbrt's versions).
  const int white = diffuse({0.725f, 0.71f, 0.68f}), red = diffuse({0.63f, 0.065f, 0.05f}),
            green = diffuse({0.14f, 0.45f, 0.091f});
  Material lamp;
  lamp.albedo = {0.78f, 0.78f, 0.78f}, lamp.emission = {17, 12, 4};
  const int light = material(lamp);
  // Box [-1, 1] × [0, 2] × [-1, 1], open towards the camera at +z; normals face the interior.
  s.quads.emplace_back(V3{-1, 0, 1}, V3{2, 0, 0}, V3{0, 0, -2}, white);                     // floor
  s.quads.emplace_back(V3{-1, 2, -1}, V3{2, 0, 0}, V3{0, 0, 2}, white);                     // ceiling
  s.quads.emplace_back(V3{-1, 0, -1}, V3{2, 0, 0}, V3{0, 2, 0}, white);                     // back wall
  s.quads.emplace_back(V3{-1, 0, 1}, V3{0, 0, -2}, V3{0, 2, 0}, red);                       // left
  s.quads.emplace_back(V3{1, 0, -1}, V3{0, 0, 2}, V3{0, 2, 0}, green);                      // right
  s.quads.emplace_back(V3{-0.25f, 1.999f, -0.25f}, V3{0.5f, 0, 0}, V3{0, 0, 0.5f}, light);  // lamp, facing down
  s.spheres.push_back({{-0.58f, 0.34f, 0.05f}, 0.34f, metal("gold", 0.0f)});
  s.spheres.push_back({{0.0f, 0.34f, -0.5f}, 0.34f, metal("platinum", 0.12f)});
  s.spheres.push_back({{0.58f, 0.34f, 0.15f}, 0.34f, metal("copper", 0.04f)});
  s.camera = Camera{};
  s.collect_lights();
  return s;
}

}  // namespace nkr
