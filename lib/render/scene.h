// A scene: camera, shapes, materials, emitters and an environment (uniform, or an image that is a light).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "bvh.h"
#include "camera.h"
#include "dispersion.h"
#include "environment.h"
#include "material.h"
#include "metal_library.h"
#include "shapes.h"

namespace nkr {

struct Light {
  enum Kind { quad, sphere } kind;
  int shape;  // index into Scene::quads or Scene::spheres
  Color emission;
  RgbSpectrum spectrum{};  // the emission's spectrum (spectral transport)
};
// A light's emission as the current path carries it (lanes.h).
inline Color emitted(const Light& l) { return carried(l.emission, l.spectrum); }

struct Scene {
  Camera camera;
  std::vector<Material> materials;
  std::vector<Sphere> spheres;
  std::vector<Quad> quads;
  std::vector<Bvh> meshes;
  std::vector<Light> lights;
  Color environment{0, 0, 0};  // uniform radiance for rays that escape (added, never sampled), when there is no map
  // A lat-long image instead: sampled by next-event estimation as one more light after `lights`.
  std::shared_ptr<const EnvironmentMap> environment_map;
  MetalLibrary metals;
  std::vector<DielectricIor> dielectrics;  // the datasets of dispersive dielectrics (Material::dispersion)
  // Spectral transport (spectral.h), when enable_spectral_transport made it; null: RGB transport.
  std::shared_ptr<const SpectralTransport> spectral;
  RgbSpectrum environment_spectrum;  // the uniform environment's

  // Registers every emissive quad and sphere as a light for next-event estimation.
  void collect_lights();
  bool intersect(const Ray& r, float tmax, Hit& h) const;
  bool occluded(const Ray& r, float tmax) const;
  // The lights next-event estimation chooses from, uniformly: `lights`, then the environment map if it emits.
  int light_count() const {
    return static_cast<int>(lights.size()) + (environment_map && environment_map->emits() ? 1 : 0);
  }
};

// The uniform environment's radiance as the current path carries it.
inline Color environment_radiance(const Scene& s) { return carried(s.environment, s.environment_spectrum); }

// A light sample seen from a point x: which light was picked and with what probability, the point on it,
// direction, distance, radiance and solid-angle density. Integrators read the choice from here, never from
// the random number that made it, so another selection rule cannot silently break their MIS weights.
struct LightSample {
  int light = -1;  // index into Scene::lights; -1: the environment map
  float pick = 0;  // the probability of choosing this light
  V3 p, n;         // the point on the light (x + wi · dist) and its normal there (area lights only)
  V3 wi;
  float dist;
  Color le;
  float pdf;  // per unit solid angle, including the choice of the light
};

// Picks one of the light_count() lights uniformly with u_pick, then a point on it with u.
bool sample_light(const Scene& s, V3 x, float u_pick, P2 u, LightSample& out);
// Density with which sample_light would have produced direction wi from x, hitting light `l` at distance t.
float light_pdf(const Scene& s, int l, V3 x, V3 wi, float t);
// Density with which sample_light would have produced direction wi towards the environment map (0 without one).
float environment_pdf(const Scene& s, V3 wi);

// The built-in Cornell box with gold, platinum and copper spheres.
Scene default_scene(MetalLibrary metals);

}  // namespace nkr
