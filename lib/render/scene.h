// A scene: camera, shapes, materials, emitters and a uniform environment.
#pragma once
#include <string>
#include <vector>

#include "bvh.h"
#include "camera.h"
#include "material.h"
#include "metal_library.h"
#include "shapes.h"

namespace nkr {

struct Light {
  enum Kind { quad, sphere } kind;
  int shape;  // index into Scene::quads or Scene::spheres
  V3 emission;
};

struct Scene {
  Camera camera;
  std::vector<Material> materials;
  std::vector<Sphere> spheres;
  std::vector<Quad> quads;
  std::vector<Bvh> meshes;
  std::vector<Light> lights;
  V3 environment{0, 0, 0};
  MetalLibrary metals;

  // Registers every emissive quad and sphere as a light for next-event estimation.
  void collect_lights();
  bool intersect(const Ray& r, float tmax, Hit& h) const;
  bool occluded(const Ray& r, float tmax) const;
};

// A light sample seen from a point: direction, distance, radiance and solid-angle density.
struct LightSample {
  V3 wi;
  float dist;
  V3 le;
  float pdf;  // per unit solid angle, including the choice of the light
};

bool sample_light(const Scene& s, V3 x, float u_pick, P2 u, LightSample& out);
// Density with which sample_light would have produced direction wi from x, hitting light `l` at distance t.
float light_pdf(const Scene& s, int l, V3 x, V3 wi, float t);

// The built-in Cornell box with gold, platinum and copper spheres.
Scene default_scene(MetalLibrary metals);

}  // namespace nkr
