// The geometry the renderer intersects: spheres, parallelogram quads, and triangle meshes (bvh.h).
#pragma once
#include <vector>

#include "vecmath.h"

namespace nkr {

struct Hit {
  float t;
  V3 p, n;      // geometric normal, facing the side the ray came from
  bool front;   // the ray hit the side the shape's normal points to
  int material;
  int light = -1;  // index into Scene::lights if this surface emits
  V3 dpdu;      // a tangent, for scratch orientation
};

constexpr float kRayEpsilon = 1e-4f;

struct Sphere {
  V3 c;
  float r;
  int material;
  int light = -1;  // index into Scene::lights if it emits
  bool intersect(const Ray& ray, float tmax, Hit& h) const;
};

// The parallelogram p + a·u + b·v, a, b in [0, 1]; its normal is u × v.
struct Quad {
  V3 p, u, v;
  int material;
  int light = -1;
  V3 n;         // unit normal
  float area;
  V3 w;         // n / |u × v|, for the barycentric test
  Quad(V3 p_, V3 u_, V3 v_, int m);
  bool intersect(const Ray& ray, float tmax, Hit& h) const;
};

struct Triangle {
  V3 a, b, c;
  int material;
  bool intersect(const Ray& ray, float tmax, Hit& h) const;
};

}  // namespace nkr
