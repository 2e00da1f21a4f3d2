// Generated meshes (torus, coin), smooth shading normals, OBJ normals, and their scene-file errors.
#include <gtest/gtest.h>

#include "bvh.h"
#include "input_error.h"
#include "mesh_generators.h"
#include "obj_mesh.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

constexpr double kPiD = 3.14159265358979323846;

struct Measure {
  double area = 0, volume = 0;
  V3 normal_sum;  // Σ (b − a) × (c − a): zero for a closed surface
};

Measure measure(const std::vector<Triangle>& tris, V3 origin) {
  Measure m;
  double sx = 0, sy = 0, sz = 0;
  for (const Triangle& t : tris) {
    const double ax = t.a.x - origin.x, ay = t.a.y - origin.y, az = t.a.z - origin.z;
    const double bx = t.b.x - origin.x, by = t.b.y - origin.y, bz = t.b.z - origin.z;
    const double cx = t.c.x - origin.x, cy = t.c.y - origin.y, cz = t.c.z - origin.z;
    const double ux = bx - ax, uy = by - ay, uz = bz - az, vx = cx - ax, vy = cy - ay, vz = cz - az;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    m.area += std::sqrt(nx * nx + ny * ny + nz * nz) / 2;
    // Divergence theorem: the signed volume of the tetrahedron (origin, a, b, c).
    m.volume += (ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)) / 6;
    sx += nx, sy += ny, sz += nz;
  }
  m.normal_sum = {static_cast<float>(sx), static_cast<float>(sy), static_cast<float>(sz)};
  return m;
}

// The polyhedral torus's exact volume: each of the nu wedges sweeps the tube's inscribed nv-gon along
// chords, and the Jacobian of that sweep is ρ sin(2π/nu), so V = nu sin(2π/nu) × A_polygon × ρ_centroid
// (Pappus with 2π replaced by nu sin(2π/nu)), A_polygon = (nv/2) r² sin(2π/nv), ρ_centroid = R.
double torus_mesh_volume(double R, double r, int nu, int nv) {
  return nu * std::sin(2 * kPiD / nu) * nv / 2 * r * r * std::sin(2 * kPiD / nv) * R;
}

// Its exact area: the quads are isosceles trapezoids, parallel sides 2ρ_j sin(π/nu) and 2ρ_{j+1} sin(π/nu),
// height the distance between those sides' midpoints.
double torus_mesh_area(double R, double r, int nu, int nv) {
  double a = 0;
  for (int j = 0; j < nv; ++j) {
    const double v0 = 2 * kPiD * j / nv, v1 = 2 * kPiD * (j + 1) / nv;
    const double rho0 = R + r * std::cos(v0), rho1 = R + r * std::cos(v1), z0 = r * std::sin(v0), z1 = r * std::sin(v1);
    const double h = std::hypot((rho1 - rho0) * std::cos(kPiD / nu), z1 - z0);
    a += (rho0 + rho1) * std::sin(kPiD / nu) * h;
  }
  return nu * a;
}

TEST(TorusMesh, AreaAndVolumeAreThePolyhedronsAndConvergeQuadraticallyToTheTorus) {
  const double R = 1.5, r = 0.4;
  const double area = 4 * kPiD * kPiD * R * r, volume = 2 * kPiD * kPiD * R * r * r;
  double last_area_error = 0, last_volume_error = 0;
  for (int n = 12; n <= 192; n *= 2) {
    TorusShape s;
    s.major_radius = static_cast<float>(R), s.minor_radius = static_cast<float>(r), s.segments_u = 2 * n,
    s.segments_v = n;
    const auto tris = make_torus(s, Placement{}, 0);
    ASSERT_EQ(tris.size(), static_cast<size_t>(2 * 2 * n * n));
    const Measure m = measure(tris, {});
    EXPECT_NEAR(m.area, torus_mesh_area(R, r, 2 * n, n), 2e-6 * area) << n;
    EXPECT_NEAR(m.volume, torus_mesh_volume(R, r, 2 * n, n), 2e-6 * volume) << n;
    EXPECT_LT(length(m.normal_sum), 1e-4f * static_cast<float>(area)) << "not closed at " << n;
    // Inscribed polygons: relative error ≈ (2π²/3)(1/nu² + 1/nv²) for the volume, halving h quarters it.
    const double area_error = area - m.area, volume_error = volume - m.volume;
    EXPECT_GT(area_error, 0);
    EXPECT_NEAR(volume_error / volume, 2 * kPiD * kPiD / 3 * (1.0 / (4 * n * n) + 1.0 / (n * n)),
                0.1 * volume_error / volume)
        << n;
    if (last_area_error > 0) {
      EXPECT_NEAR(last_area_error / area_error, 4, 0.3) << n;
      EXPECT_NEAR(last_volume_error / volume_error, 4, 0.3) << n;
    }
    last_area_error = area_error, last_volume_error = volume_error;
  }
  EXPECT_LT(last_volume_error / volume, 5e-4);
}

// The analytic torus normal at p: away from the nearest point of the core circle.
V3 torus_normal(V3 p, const Placement& at, float R) {
  const V3 axis = normalize(at.axis), q = p - at.center, radial = q - dot(q, axis) * axis;
  return normalize(q - R * normalize(radial));
}

TEST(TorusMesh, RayMeetsItAtTheClosedFormDistances) {
  // In the torus's plane at height z0, the line meets (ρ − R)² + z0² = r² at ρ = R ± √(r² − z0²).
  const float R = 1, r = 0.3f, z0 = 0.1f, phi = 0.1234f;
  TorusShape s{R, r, 512, 256};
  const Placement at{};
  const Bvh bvh(make_torus(s, at, 0));
  const V3 d{std::cos(phi), std::sin(phi), 0};
  const float w = std::sqrt(r * r - z0 * z0), expected[4] = {3 - R - w, 3 - R + w, 3 + R - w, 3 + R + w};
  // The mesh lies inside the torus by at most the sagittas R(1 − cos(π/nu)) + r(1 − cos(π/nv)) ≈ 3e-5.
  Ray ray{-3.0f * d + V3{0, 0, z0}, d};
  float travelled = 0;
  for (int k = 0; k < 4; ++k) {
    Hit h;
    ASSERT_TRUE(bvh.intersect(ray, 1e30f, h)) << k;
    travelled += h.t;
    EXPECT_NEAR(travelled, expected[k], 1.5e-4f) << k;
    EXPECT_EQ(h.front, k % 2 == 0) << k;  // entering, leaving, entering, leaving
    EXPECT_NEAR(length(h.ns), 1, 1e-6f);
    EXPECT_GT(dot(h.ns, -d), 0) << "the shading normal faces the ray";
    const V3 analytic = torus_normal(h.p, at, R);
    EXPECT_GT(std::abs(dot(h.ns, analytic)), 0.99999f) << k;
    ray.o = h.p + ray.d * 1e-3f, travelled += 1e-3f;
  }
  Hit h;
  EXPECT_FALSE(bvh.intersect(ray, 1e30f, h));
}

TEST(TorusMesh, InterpolatedNormalsAreAnalyticAtVerticesUnitInsideAndTangentsRunRoundTheRing) {
  const float R = 0.8f, r = 0.2f;
  TorusShape s{R, r, 48, 16};
  const Placement at{{0.3f, -1, 2}, {1, 2, -0.5f}, 30};
  const auto tris = make_torus(s, at, 0);
  const V3 axis = normalize(at.axis);
  for (const Triangle& t : tris) {
    for (auto [p, n] : {std::pair{t.a, t.na}, std::pair{t.b, t.nb}, std::pair{t.c, t.nc}}) {
      ASSERT_NEAR(length(n), 1, 1e-6f);
      ASSERT_GT(dot(n, torus_normal(p, at, R)), 1 - 1e-6f);
    }
  }
  for (size_t i = 0; i < tris.size(); i += 37) {
    const Triangle& t = tris[i];
    const V3 outward = torus_normal((t.a + t.b + t.c) / 3, at, R);
    // Near vertex a the interpolated normal is a's (the analytic one there); at the centroid, unit.
    for (const V3 target : {0.998f * t.a + 0.001f * t.b + 0.001f * t.c, (t.a + t.b + t.c) / 3}) {
      Hit h;
      const V3 o = target + 0.5f * outward;
      ASSERT_TRUE(t.intersect({o, normalize(target - o)}, 1e30f, h)) << i;
      EXPECT_NEAR(length(h.ns), 1, 1e-6f);
      EXPECT_GT(dot(h.ns, h.n), 0.97f) << "within the facets' turning angle";
      const float along = dot(h.dpdu, axis),
                  across = dot(h.dpdu, normalize(h.p - at.center - dot(h.p - at.center, axis) * axis));
      EXPECT_NEAR(along, 0, 1e-5f);
      EXPECT_NEAR(across, 0, 0.07f) << "round the ring, not across it";
    }
    Hit h;
    const V3 near_a = 0.998f * t.a + 0.001f * t.b + 0.001f * t.c, o = near_a + 0.5f * outward;
    ASSERT_TRUE(t.intersect({o, normalize(near_a - o)}, 1e30f, h));
    EXPECT_GT(dot(h.ns, torus_normal(t.a, at, R)), 1 - 2e-5f) << i;
  }
}

CoinShape test_coin() {
  CoinShape c;
  c.radius = 1, c.thickness = 0.12f, c.bevel = 0.03f, c.rim_width = 0.08f, c.relief = 0.015f, c.segments = 256,
  c.face_rings = 96;
  return c;
}

Hit hit_coin(const Bvh& bvh, V3 o, V3 d) {
  Hit h;
  EXPECT_TRUE(bvh.intersect({o, d}, 1e30f, h)) << o.x << " " << o.y << " " << o.z;
  return h;
}

TEST(CoinMesh, SilhouetteThicknessBevelAndReliefHaveTheirDimensions) {
  const CoinShape c = test_coin();
  const auto tris = make_coin(c, Placement{}, 0);
  const Bvh bvh(tris);
  V3 lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
  float max_rho = 0;
  for (const Triangle& t : tris)
    for (const V3 p : {t.a, t.b, t.c}) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)},
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      max_rho = std::max(max_rho, std::hypot(p.x, p.y));
    }
  EXPECT_NEAR(max_rho, 1, 1e-6f);
  EXPECT_NEAR(lo.z, -0.06f, 1e-6f);
  EXPECT_NEAR(hi.z, 0.06f, 1e-6f);
  const Measure m = measure(tris, {});
  EXPECT_LT(length(m.normal_sum), 1e-4f) << "a closed surface";
  // Volume: below the cylinder π R² T round it; above it less the most the field can sink inside the rim on
  // both faces (2 π 0.89² × relief) and the four bevel corners' rings ((1 − π/4) b² each, at radius < R).
  EXPECT_LT(m.volume, kPiD * 0.12);
  EXPECT_GT(m.volume, kPiD * 0.12 - 2 * kPiD * 0.89 * 0.89 * 0.015 - 2 * 2 * kPiD * (1 - kPiD / 4) * 0.03 * 0.03);

  const V3 down{0, 0, -1}, up{0, 0, 1}, in{-1, 0, 0};
  // The rim's plateau, flat at the full half-thickness, both faces; its normal is the axis.
  Hit h = hit_coin(bvh, {0.95f, 0.01f, 1}, down);
  EXPECT_NEAR(1 - h.t, 0.06f, 1e-5f);
  EXPECT_GT(h.ns.z, 0.9999f);
  h = hit_coin(bvh, {0.95f, 0.01f, -1}, up);
  EXPECT_NEAR(h.t - 1, -0.06f, 1e-5f);
  EXPECT_LT(h.ns.z, -0.9999f);
  // The field, sunk by the relief: between the star's points (r < 0.62 × 0.89) and the beads.
  const float step = 2 * kPi / 36, field_phi = 0.5f * step + 0.1f * step;
  h = hit_coin(bvh, {0.7f * std::cos(field_phi), 0.7f * std::sin(field_phi), 1}, down);
  EXPECT_NEAR(1 - h.t, 0.045f, 1e-5f);
  // The star at the centre rises to the rim's height on the top face only.
  h = hit_coin(bvh, {0.01f, 0.02f, 1}, down);
  EXPECT_NEAR(1 - h.t, 0.06f, 1e-5f);
  h = hit_coin(bvh, {0.01f, 0.02f, -1}, up);
  EXPECT_NEAR(h.t - 1, -0.045f, 1e-5f);
  // The edge at mid-thickness: radius 1 less at most the chord's sagitta 1 − cos(π/256) = 7.5e-5.
  h = hit_coin(bvh, {2, 0.003f, 0}, in);
  EXPECT_NEAR(2 - h.t, 1, 1e-4f);
  EXPECT_GT(h.ns.x, 0.9999f);
  // Across the bevel, a quarter circle of radius 0.03 about (0.97, ±0.03): at height z, x = 0.97 + √(b² − (z − 0.03)²).
  for (const float z : {0.04f, 0.05f, 0.055f, -0.05f}) {
    const float dz = std::abs(z) - 0.03f, x = 0.97f + std::sqrt(0.03f * 0.03f - dz * dz);
    h = hit_coin(bvh, {2, 0.001f, z}, in);
    EXPECT_NEAR(2 - h.t, x, 2e-4f) << z;
    // The normal there points from the circle's centre, to within the facets' 7.5° steps (half of it at most).
    const V3 analytic = normalize(V3{x - 0.97f, 0, dz * (z > 0 ? 1 : -1)});
    EXPECT_GT(dot(h.ns, analytic), std::cos(0.5f * 7.5f * kPi / 180)) << z;
  }
}

TEST(CoinMesh, ReliefHeightsAreTheRimTheStarAndTheField) {
  const CoinShape c = test_coin();
  EXPECT_FLOAT_EQ(coin_relief(c, 0.95f, 0, true), c.relief);  // rim
  EXPECT_FLOAT_EQ(coin_relief(c, 0, 0.3f, true), c.relief);   // inside the star, a point at +y
  EXPECT_FLOAT_EQ(coin_relief(c, 0, 0.3f, false), 0);         // the bottom face has no motif
  EXPECT_FLOAT_EQ(coin_relief(c, 0, -0.3f, true), 0);         // between two points of the star
}

// Scenes of one square (two triangles) lit by a white environment, in OBJ files with and without normals.
std::string square_obj(const char* normals) {
  std::string obj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";
  if (*normals) return obj + "vn " + normals + "\nf 1//1 2//1 3//1 4//1\n";
  return obj + "f 1 2 3 4\n";
}

Image render_square(const nk::test::ScratchDir& dir, const char* name, const char* normals) {
  nk::test::write_file(dir.path, std::string(name) + ".obj", square_obj(normals));
  const std::string scene =
      R"({"camera": {"position": [0.3, 0.2, 4], "look_at": [0, 0, 0], "fov": 40}, "environment": [1, 1, 1],
    "objects": [{"type": "mesh", "file": ")" +
      std::string(name) + R"(.obj", "material": {"type": "diffuse", "albedo": [0.25, 0.5, 0.75]}}]})";
  const Scene s =
      load_scene_file(nk::test::write_file(dir.path, std::string(name) + ".json", scene), compiled_metals());
  RenderSettings rs;
  rs.width = 24, rs.height = 24, rs.spp = 4;
  RenderStats stats;
  return render(s, rs, stats);
}

TEST(SmoothNormals, FlatMeshWithVertexNormalsRendersAsTheFlatOneAndAsTheClosedForm) {
  // A diffuse plane under a uniform environment of radiance 1 sees only the environment: L = albedo, exactly.
  const nk::test::ScratchDir dir("smooth_square");
  const Image flat = render_square(dir, "flat", ""), smooth = render_square(dir, "smooth", "0 0 1");
  const Image inverted = render_square(dir, "inverted", "0 0 -3");  // flipped to the geometric side (and normalised)
  for (size_t i = 0; i < flat.rgb.size(); ++i)
    for (const Image* other : {&smooth, &inverted}) ASSERT_NEAR(other->rgb[i], flat.rgb[i], 1e-5f) << i;
  // The square covers the middle of the image (a 2.9-unit-high view at distance 4) and none of its corners.
  for (int y = 6; y < 18; ++y)
    for (int x = 6; x < 18; ++x) {
      const V3 f = smooth.at(x, y);
      ASSERT_NEAR(f.x, 0.25f, 1e-5f);
      ASSERT_NEAR(f.y, 0.5f, 1e-5f);
      ASSERT_NEAR(f.z, 0.75f, 1e-5f);
    }
  EXPECT_NEAR(smooth.at(0, 0).x, 1, 1e-5f);
}

TEST(ObjNormals, FacesWithNormalsAreSmoothOthersFlatAndBadIndicesNameTheLine) {
  const nk::test::ScratchDir dir("obj_normals");
  const std::string path = nk::test::write_file(dir.path, "m.obj",
                                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nvn 0.6 0 0.8\nvn 0 0.6 0.8\n"
                                                "f 1//1 2//2 3//3\nf 1/1 2 3\n");
  const auto tris = load_obj(path, 0, 2, {0, 0, 1});
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_TRUE(tris[0].smooth);
  EXPECT_FALSE(tris[1].smooth);
  EXPECT_FLOAT_EQ(tris[0].na.z, 1);  // normalised
  EXPECT_FLOAT_EQ(tris[0].nb.x, 0.6f);
  // At barycentric (u, v) = (0.25, 0.5) the shading normal is the normalised blend of the three.
  Hit h;
  const V3 target = 0.25f * tris[0].b + 0.5f * tris[0].c + 0.25f * tris[0].a;
  ASSERT_TRUE(tris[0].intersect({target + V3{0, 0, 1}, {0, 0, -1}}, 1e30f, h));
  const V3 blend = normalize(0.25f * V3{0, 0, 1} + 0.25f * V3{0.6f, 0, 0.8f} + 0.5f * V3{0, 0.6f, 0.8f});
  EXPECT_NEAR(h.ns.x, blend.x, 1e-5f);
  EXPECT_NEAR(h.ns.y, blend.y, 1e-5f);
  EXPECT_NEAR(h.ns.z, blend.z, 1e-5f);
  EXPECT_EQ(h.n.z, 1);  // the geometric normal stays the facet's
  for (const auto& [text, expect] :
       {std::pair{"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n", ":5: normal index 2 out of range"},
        std::pair{"v 0 0 0\nvn 0 0 0\n", ":2: expected a normal of non-zero length"}}) {
    const std::string bad = nk::test::write_file(dir.path, "bad.obj", text);
    try {
      load_obj(bad, 0, 1, {});
      ADD_FAILURE() << "accepted " << text;
    } catch (const nk::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad + expect), std::string::npos) << e.what();
    }
  }
}

struct BadObject {
  const char* name;
  const char* object;
  const char* expect;
};
void PrintTo(const BadObject& b, std::ostream* os) { *os << b.name; }
class BadGeneratedMesh : public testing::TestWithParam<BadObject> {};

TEST_P(BadGeneratedMesh, NamesItsJsonPath) {
  const std::string text =
      std::string(
          R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"type": "diffuse"}}, )") +
      GetParam().object + "]}";
  try {
    load_scene_text("scene.json", text, compiled_metals());
    FAIL() << "accepted";
  } catch (const nk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(std::string("scene.json: ") + GetParam().expect), std::string::npos)
        << e.what();
  }
}

#define TORUS(fields) R"({"type": "torus", "center": [0, 0, 0], "material": {"metal": "gold"}, )" fields "}"
#define COIN(fields) R"({"type": "coin", "center": [0, 0, 0], "material": {"metal": "copper"}, )" fields "}"
INSTANTIATE_TEST_SUITE_P(
    Scenes, BadGeneratedMesh,
    testing::Values(
        BadObject{"negative_radius", TORUS(R"("major_radius": -1, "minor_radius": 0.2)"),
                  "objects[1].major_radius: expected a positive radius"},
        BadObject{"minor_ge_major", TORUS(R"("major_radius": 1, "minor_radius": 1)"),
                  "objects[1].minor_radius: expected a radius in (0, major_radius)"},
        BadObject{"few_segments", TORUS(R"("major_radius": 1, "minor_radius": 0.2, "segments": [64, 2])"),
                  "objects[1].segments[1]: expected an integer from 3 to 100000"},
        BadObject{"too_many_segments", TORUS(R"("major_radius": 1, "minor_radius": 0.2, "segments": [1000, 1000])"),
                  "objects[1].segments: expected at most 262144 segments in all"},
        BadObject{"fractional_segments", TORUS(R"("major_radius": 1, "minor_radius": 0.2, "segments": [6.5, 8])"),
                  "objects[1].segments[0]: expected an integer"},
        BadObject{"zero_axis", TORUS(R"("major_radius": 1, "minor_radius": 0.2, "axis": [0, 0, 0])"),
                  "objects[1].axis: expected a non-zero direction"},
        BadObject{"missing_radius", TORUS(R"("minor_radius": 0.2)"),
                  "objects[1].major_radius: missing, expected a number"},
        BadObject{"coin_radius", COIN(R"("radius": 0)"), "objects[1].radius: expected a positive radius"},
        BadObject{"coin_bevel", COIN(R"("radius": 1, "thickness": 0.1, "bevel": 0.06)"),
                  "objects[1].bevel: expected a radius in (0, thickness / 2]"},
        BadObject{"coin_rim", COIN(R"("radius": 1, "rim_width": 1)"),
                  "objects[1].rim_width: expected a width in [0, radius - bevel)"},
        BadObject{"coin_relief", COIN(R"("radius": 1, "thickness": 0.1, "relief": 0.05)"),
                  "objects[1].relief: expected a height in [0, thickness / 2)"},
        BadObject{"coin_motif", COIN(R"("radius": 1, "motif": "eagle")"),
                  "objects[1].motif: expected \"star\" or \"none\", got \"eagle\""},
        BadObject{"coin_field", COIN(R"("radius": 1, "diameter": 2)"), "objects[1].diameter: unknown field"}),
    [](const testing::TestParamInfo<BadObject>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace nkr
