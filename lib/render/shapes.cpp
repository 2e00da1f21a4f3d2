#include "shapes.h"

namespace nkr {

bool Sphere::intersect(const Ray& ray, float tmax, Hit& h) const {
  // In double, with the robust quadratic of Haines et al. (Ray Tracing Gems ch. 7): the discriminant from
  // the chord, not b² − c, so that huge spheres (smallpt's walls, r = 1e5) stay accurate.
  const double ox = double(ray.o.x) - c.x, oy = double(ray.o.y) - c.y, oz = double(ray.o.z) - c.z, dx = ray.d.x,
               dy = ray.d.y, dz = ray.d.z;
  const double b = ox * dx + oy * dy + oz * dz;
  const double qx = ox - b * dx, qy = oy - b * dy, qz = oz - b * dz;
  const double rr = static_cast<double>(r) * r, disc = rr - (qx * qx + qy * qy + qz * qz);
  if (disc < 0) return false;
  const double s = std::sqrt(disc), q = b > 0 ? -b - s : -b + s;
  const double cc = ox * ox + oy * oy + oz * oz - rr;
  double t0 = q, t1 = q != 0 ? cc / q : q;
  if (t0 > t1) std::swap(t0, t1);
  const double t = t0 > kRayEpsilon ? t0 : t1;
  if (t <= kRayEpsilon || t >= tmax) return false;
  h.t = static_cast<float>(t);
  h.p = ray.o + h.t * ray.d;  // near the origin, where float is precise; relative to c it would not be
  const double nx = ox + t * dx, ny = oy + t * dy, nz = oz + t * dz, inv = 1 / std::sqrt(nx * nx + ny * ny + nz * nz);
  const V3 outward{static_cast<float>(nx * inv), static_cast<float>(ny * inv), static_cast<float>(nz * inv)};
  h.front = dot(outward, ray.d) < 0;
  h.n = h.front ? outward : -outward;
  h.material = material;
  h.light = light;
  h.dpdu = normalize(cross(V3{0, 1, 0}, outward) + V3{1e-6f, 0, 0});
  h.ns = h.n;
  return true;
}

Quad::Quad(V3 p_, V3 u_, V3 v_, int m) : p(p_), u(u_), v(v_), material(m) {
  const V3 nn = cross(u, v);
  area = length(nn);
  n = area > 0 ? nn / area : V3{0, 0, 1};
  w = area > 0 ? nn / dot(nn, nn) : V3{0, 0, 0};
}

bool Quad::intersect(const Ray& ray, float tmax, Hit& h) const {
  if (area <= 0) return false;  // a degenerate quad is not there
  const float denom = dot(n, ray.d);
  if (std::abs(denom) < 1e-9f) return false;
  const float t = dot(n, p - ray.o) / denom;
  if (t <= kRayEpsilon || t >= tmax) return false;
  const V3 x = ray.o + t * ray.d, d = x - p;
  const float a = dot(w, cross(d, v)), b = dot(w, cross(u, d));
  if (a < 0 || a > 1 || b < 0 || b > 1) return false;
  h.t = t;
  h.p = x;
  h.front = denom < 0;
  h.n = h.front ? n : -n;
  h.material = material;
  h.light = light;
  h.dpdu = normalize(u);
  h.ns = h.n;
  return true;
}

bool Triangle::intersect(const Ray& ray, float tmax, Hit& h) const {
  // Möller & Trumbore 1997.
  const V3 e1 = b - a, e2 = c - a, pv = cross(ray.d, e2);
  const float det = dot(e1, pv);
  if (std::abs(det) < 1e-12f) return false;
  const float inv = 1 / det;
  const V3 tv = ray.o - a;
  const float u = dot(tv, pv) * inv;
  if (u < 0 || u > 1) return false;
  const V3 qv = cross(tv, e1);
  const float v = dot(ray.d, qv) * inv;
  if (v < 0 || u + v > 1) return false;
  const float t = dot(e2, qv) * inv;
  if (t <= kRayEpsilon || t >= tmax) return false;
  const V3 n = normalize(cross(e1, e2));
  h.t = t;
  h.p = ray.o + t * ray.d;
  h.front = dot(n, ray.d) < 0;
  h.n = h.front ? n : -n;
  h.material = material;
  h.light = -1;
  h.dpdu = normalize(e1);
  h.ns = h.n;
  if (smooth) {
    // Phong-interpolated normal (Phong 1975). Vertex normals should face the geometric normal's side; where
    // the interpolated one does not (a mesh with inverted `vn`), it is flipped so the shading frame stays on
    // the surface's side (pbrt-v4's Triangle makes the two agree too, turning the geometric one instead).
    const float w = 1 - u - v;
    const V3 blend = w * na + u * nb + v * nc;
    V3 ns = dot(blend, blend) > 1e-12f ? normalize(blend) : n;  // opposed vertex normals can cancel
    if (dot(ns, n) < 0) ns = -ns;
    h.ns = h.front ? ns : -ns;
    const V3 tangent = w * ta + u * tb + v * tc;
    if (dot(tangent, tangent) > 0) h.dpdu = normalize(tangent);
  }
  return true;
}

}  // namespace nkr
