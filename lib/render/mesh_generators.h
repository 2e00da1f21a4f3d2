// Triangle meshes made in code, with smooth vertex normals and tangents: a torus (a ring) and a coin (a
// bevelled disc with a raised rim and an embossed motif, made by displacing the mesh).
#pragma once
#include <vector>

#include "shapes.h"

namespace nkr {

// Where a generated mesh goes: its local z axis along `axis` (any length but 0), its local x axis turned
// `spin_deg` about it, its local origin at `center`.
struct Placement {
  V3 center{0, 0, 0};
  V3 axis{0, 0, 1};
  float spin_deg = 0;
};

// About the local z axis: ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), u and v each in
// `segments` equal steps. Vertices lie on the torus with its analytic normals; the tangents run along u,
// round the ring, so scratches follow its circumference as polishing marks on a band do.
struct TorusShape {
  float major_radius = 1, minor_radius = 0.25f;
  int segments_u = 96, segments_v = 32;
};
std::vector<Triangle> make_torus(const TorusShape& shape, const Placement& at, int material);

enum class CoinMotif { none, star };

// A disc about the local z axis, its faces at z = ±thickness/2 at the rim. Profile: the edge, a cylinder of
// `radius`, rounds onto each face through a quarter circle of radius `bevel`; on each face a raised rim
// `rim_width` wide stands `relief` above the field, and on the top face (+z) the motif (a five-pointed star
// in a ring of beads) rises to the rim's height, as struck coins' relief does. Vertex normals are the
// area-weighted average of the faces around each vertex (the displaced faces have no simpler closed form);
// tangents are the local x axis on the faces (scratches then lie straight across them, as on a handled
// coin) and run round the circumference on the bevel and edge.
struct CoinShape {
  float radius = 1, thickness = 0.12f, bevel = 0.03f, rim_width = 0.08f, relief = 0.015f;
  CoinMotif motif = CoinMotif::star;
  int segments = 256;   // round the circumference
  int face_rings = 64;  // from the centre of a face to the bevel
};
std::vector<Triangle> make_coin(const CoinShape& shape, const Placement& at, int material);

// The height of the coin's top face above its field (0 … relief) at local (x, y), |(x, y)| ≤ radius − bevel.
float coin_relief(const CoinShape& shape, float x, float y, bool top);

}  // namespace nkr
