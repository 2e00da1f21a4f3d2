#include "bvh.h"

#include <numeric>

namespace nkr {
namespace {

V3 vmin(V3 a, V3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
V3 vmax(V3 a, V3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
V3 centroid(const Triangle& t) { return (t.a + t.b + t.c) / 3; }

bool slab(const Bvh::Node& n, const Ray& r, V3 inv, float tmax) {
  float t0 = 0, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    float tn = (n.lo[a] - r.o[a]) * inv[a], tf = (n.hi[a] - r.o[a]) * inv[a];
    if (tn > tf) std::swap(tn, tf);
    t0 = std::max(t0, tn), t1 = std::min(t1, tf * 1.0000004f);  // widened: robust against rounding (Ize 2013)
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

Bvh::Bvh(std::vector<Triangle> triangles) : tris(std::move(triangles)) {
  if (tris.empty()) return;
  nodes.reserve(2 * tris.size());
  nodes.push_back({{}, {}, 0, static_cast<int>(tris.size())});
  std::vector<int> stack{0};
  while (!stack.empty()) {
    Node& node = nodes[stack.back()];
    const int index = stack.back();
    stack.pop_back();
    node.lo = {1e30f, 1e30f, 1e30f}, node.hi = {-1e30f, -1e30f, -1e30f};
    V3 clo = node.lo, chi = node.hi;
    for (int i = node.first; i < node.first + node.count; ++i) {
      node.lo = vmin(node.lo, vmin(tris[i].a, vmin(tris[i].b, tris[i].c)));
      node.hi = vmax(node.hi, vmax(tris[i].a, vmax(tris[i].b, tris[i].c)));
      clo = vmin(clo, centroid(tris[i])), chi = vmax(chi, centroid(tris[i]));
    }
    if (node.count <= 4) continue;
    const V3 ext = chi - clo;
    const int axis = ext.x > ext.y && ext.x > ext.z ? 0 : ext.y > ext.z ? 1 : 2;
    const int first = node.first, count = node.count, mid = first + count / 2;
    std::nth_element(tris.begin() + first, tris.begin() + mid, tris.begin() + first + count,
                     [&](const Triangle& a, const Triangle& b) { return centroid(a)[axis] < centroid(b)[axis]; });
    const int child = static_cast<int>(nodes.size());
    nodes[index].first = child, nodes[index].count = 0;
    nodes.push_back({{}, {}, first, mid - first});
    nodes.push_back({{}, {}, mid, first + count - mid});
    stack.push_back(child), stack.push_back(child + 1);
  }
}

bool Bvh::intersect(const Ray& ray, float tmax, Hit& h) const {
  if (tris.empty()) return false;
  const V3 inv{1 / ray.d.x, 1 / ray.d.y, 1 / ray.d.z};
  int stack[64], top = 0;
  stack[top++] = 0;
  bool hit = false;
  while (top > 0) {
    const Node& n = nodes[stack[--top]];
    if (!slab(n, ray, inv, tmax)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i)
        if (tris[i].intersect(ray, tmax, h)) hit = true, tmax = h.t;
    } else if (top < 62) {
      stack[top++] = n.first, stack[top++] = n.first + 1;
    }
  }
  return hit;
}

}  // namespace nkr
