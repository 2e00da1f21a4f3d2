// The geometry the renderer intersects: spheres, parallelogram quads, and triangle meshes (bvh.h).
#pragma once
#include <vector>

#include "vecmath.h"

namespace nkr {

struct Hit {
  float t;
  V3 p, n;     // geometric normal, facing the side the ray came from
  bool front;  // the ray hit the side the shape's normal points to
  int material;
  int light = -1;  // index into Scene::lights if this surface emits
  V3 dpdu;         // a tangent, for scratch orientation
  // The shading normal, on h.n's side: interpolated vertex normals on smooth meshes, else h.n. Shade with it;
  // offset rays and test sides with h.n.
  V3 ns;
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
  V3 n;  // unit normal
  float area;
  V3 w;  // n / |u × v|, for the barycentric test
  Quad(V3 p_, V3 u_, V3 v_, int m);
  bool intersect(const Ray& ray, float tmax, Hit& h) const;
};

// A triangle; its geometric normal is (b − a) × (c − a). With `smooth`, it carries unit vertex normals
// (na, nb, nc), interpolated barycentrically for shading, and vertex tangents for scratches.
struct Triangle {
  V3 a, b, c;
  int material = 0;
  bool smooth = false;
  V3 na, nb, nc;
  V3 ta, tb, tc;  // tangents (any length, not along the normal); when not smooth, b − a is used
  Triangle() = default;
  Triangle(V3 a_, V3 b_, V3 c_, int m) : a(a_), b(b_), c(c_), material(m) {}
  bool intersect(const Ray& ray, float tmax, Hit& h) const;
};

}  // namespace nkr
