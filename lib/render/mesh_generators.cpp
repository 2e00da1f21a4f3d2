#include "mesh_generators.h"

#include <array>

namespace nkr {
namespace {

// Rows of vertices round an axis, joined into a closed band of quads; optionally a pole vertex before the
// first row and after the last, joined by fans; or `wrap` joins the last row back onto the first (a torus).
// Row k, column i is vertex k * columns + i. Winding: (row, column) increasing gives the outward normal
// (next row − this row) × (next column − this column).
struct Grid {
  int columns = 0;
  std::vector<V3> p, n, t;  // n: empty until filled by the shape or by average_normals
  std::vector<std::array<int, 3>> f;
};

void join_rows(Grid& g, int rows, bool wrap) {
  const int c = g.columns;
  for (int k = 0; k + 1 < rows || (wrap && k < rows); ++k)
    for (int i = 0; i < c; ++i) {
      const int k1 = (k + 1) % rows, i1 = (i + 1) % c;
      const int a = k * c + i, b = k1 * c + i, cc = k1 * c + i1, d = k * c + i1;
      g.f.push_back({a, b, cc});
      g.f.push_back({a, cc, d});
    }
}

// Area-weighted vertex normals: the sum of the unnormalised face normals |e1 × e2| = 2 × area around it.
void average_normals(Grid& g) {
  g.n.assign(g.p.size(), V3{0, 0, 0});
  for (const auto& f : g.f) {
    const V3 fn = cross(g.p[f[1]] - g.p[f[0]], g.p[f[2]] - g.p[f[0]]);
    for (int v : f) g.n[v] += fn;
  }
  for (V3& n : g.n) n = normalize(n);
}

std::vector<Triangle> place(const Grid& g, const Placement& at, int material) {
  const Frame frame(normalize(at.axis));
  const float c = std::cos(at.spin_deg * kPi / 180), s = std::sin(at.spin_deg * kPi / 180);
  const V3 x = c * frame.s + s * frame.t, y = c * frame.t - s * frame.s;
  auto dir = [&](V3 v) { return v.x * x + v.y * y + v.z * frame.n; };
  std::vector<Triangle> tris;
  tris.reserve(g.f.size());
  for (const auto& f : g.f) {
    Triangle t{at.center + dir(g.p[f[0]]), at.center + dir(g.p[f[1]]), at.center + dir(g.p[f[2]]), material};
    if (dot(cross(t.b - t.a, t.c - t.a), cross(t.b - t.a, t.c - t.a)) == 0) continue;  // a pole's sliver
    t.smooth = true;
    t.na = dir(g.n[f[0]]), t.nb = dir(g.n[f[1]]), t.nc = dir(g.n[f[2]]);
    t.ta = dir(g.t[f[0]]), t.tb = dir(g.t[f[1]]), t.tc = dir(g.t[f[2]]);
    tris.push_back(t);
  }
  return tris;
}

float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

// Polar radius of a regular five-pointed star's outline (outer radius ro, inner ri) at angle phi, a
// point of the star at phi = π/2.
float star_radius(float ro, float ri, float phi) {
  const float sector = 2 * kPi / 5;
  float a = std::fmod(phi - kPi / 2, sector);
  if (a < 0) a += sector;
  a = std::abs(a - sector / 2);  // 0 at an inner corner, sector/2 at a point
  a = sector / 2 - a;            // angle from the point
  // The edge from the point (ro, 0) to the inner corner ri (cos(π/5), sin(π/5)); the ray at angle a meets it.
  const V3 po{ro, 0, 0}, pi{ri * std::cos(sector / 2), ri * std::sin(sector / 2), 0};
  const V3 e = pi - po, normal{e.y, -e.x, 0};
  const float d = dot(normal, po);
  return d / (normal.x * std::cos(a) + normal.y * std::sin(a));
}

}  // namespace

std::vector<Triangle> make_torus(const TorusShape& s, const Placement& at, int material) {
  Grid g;
  g.columns = s.segments_v;
  for (int k = 0; k < s.segments_u; ++k)
    for (int i = 0; i < s.segments_v; ++i) {
      const float u = 2 * kPi * k / s.segments_u, v = 2 * kPi * i / s.segments_v;
      const V3 radial{std::cos(u), std::sin(u), 0};
      const V3 n = std::cos(v) * radial + V3{0, 0, std::sin(v)};
      g.p.push_back(s.major_radius * radial + s.minor_radius * n);
      g.n.push_back(n);
      g.t.push_back({-std::sin(u), std::cos(u), 0});
    }
  join_rows(g, s.segments_u, true);
  return place(g, at, material);
}

float coin_relief(const CoinShape& s, float x, float y, bool top) {
  const float face = s.radius - s.bevel, rho = std::sqrt(x * x + y * y);
  const float inner = face - s.rim_width, ramp = 0.35f * s.rim_width;
  float h = smoothstep(inner, inner + ramp, rho);  // the rim, rising to full height on its inner side
  if (top && s.motif == CoinMotif::star && inner > 0) {
    // Relief edges are ramps a few per cent of the face wide, so the mesh resolves them.
    const float band = 0.025f * inner, phi = std::atan2(y, x);
    const float star = star_radius(0.62f * inner, 0.25f * inner, phi);
    h = std::max(h, smoothstep(star, star - band, rho));
    const int beads = 36;  // a ring of beads between the star and the rim
    const float ring = 0.83f * inner, bead = 0.022f * inner, step = 2 * kPi / beads;
    const float nearest = std::round(phi / step) * step;
    const float dx = x - ring * std::cos(nearest), dy = y - ring * std::sin(nearest);
    h = std::max(h, smoothstep(bead, 0.55f * bead, std::sqrt(dx * dx + dy * dy)));
  }
  return s.relief * h;
}

std::vector<Triangle> make_coin(const CoinShape& s, const Placement& at, int material) {
  Grid g;
  g.columns = s.segments;
  const float face = s.radius - s.bevel, half = s.thickness / 2;
  const int bevel_rows = 12;
  // Profile rows, top pole excluded: the top face outwards, the top bevel, the bottom bevel, the bottom face
  // inwards. The edge is the one band of quads between the two bevels.
  std::vector<int> rows;  // ±1: the top/bottom face at radius param; ±2: the top/bottom bevel at angle param
  std::vector<float> param;
  for (int k = 1; k <= s.face_rings; ++k) rows.push_back(1), param.push_back(face * k / s.face_rings);
  for (int k = 1; k <= bevel_rows; ++k)
    rows.push_back(2), param.push_back(kPi / 2 * (1 - float(k) / bevel_rows));  // 90° → 0°
  for (int k = 0; k < bevel_rows; ++k)
    rows.push_back(-2), param.push_back(-kPi / 2 * float(k) / bevel_rows);  // 0° → −90°
  for (int k = s.face_rings; k >= 1; --k) rows.push_back(-1), param.push_back(face * k / s.face_rings);
  auto face_point = [&](float rho, float phi, float side) {
    const float x = rho * std::cos(phi), y = rho * std::sin(phi);
    return V3{x, y, side * (half - s.relief + coin_relief(s, x, y, side > 0))};
  };
  const V3 along_x{1, 0, 0};
  g.p.push_back(face_point(0, 0, 1)), g.t.push_back(along_x);  // the top pole, vertex 0
  for (size_t k = 0; k < rows.size(); ++k)
    for (int i = 0; i < s.segments; ++i) {
      const float phi = 2 * kPi * i / s.segments;
      const V3 radial{std::cos(phi), std::sin(phi), 0}, round{-std::sin(phi), std::cos(phi), 0};
      if (std::abs(rows[k]) == 1) {
        g.p.push_back(face_point(param[k], phi, static_cast<float>(rows[k]))), g.t.push_back(along_x);
      } else {
        // The quarter circle round (face, ±(half − bevel)), angle measured from the edge's outward normal.
        const float a = param[k], zc = rows[k] > 0 ? half - s.bevel : -(half - s.bevel);
        g.p.push_back((face + s.bevel * std::cos(a)) * radial + V3{0, 0, zc + s.bevel * std::sin(a)}),
            g.t.push_back(round);
      }
    }
  g.p.push_back(face_point(0, 0, -1)), g.t.push_back(along_x);  // the bottom pole, last
  const int n_rows = static_cast<int>(rows.size()), c = s.segments, bottom = static_cast<int>(g.p.size()) - 1;
  // Shift the rows' indices by the top pole: join_rows numbers from 0.
  Grid band;
  band.columns = c;
  join_rows(band, n_rows, false);
  for (auto f : band.f) g.f.push_back({f[0] + 1, f[1] + 1, f[2] + 1});
  for (int i = 0; i < c; ++i) {
    g.f.push_back({0, 1 + i, 1 + (i + 1) % c});
    const int last = 1 + (n_rows - 1) * c;
    g.f.push_back({last + i, bottom, last + (i + 1) % c});
  }
  average_normals(g);
  return place(g, at, material);
}

}  // namespace nkr
