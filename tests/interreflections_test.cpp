// scenes/interreflections.json (docs/studies/rgb-transport-cost.md): it loads with the studio environment and
// its bowl, and the bowl (scenes/bowl.obj, scripts/make_bowl.py) is the shell it says, its normals consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "environment_generators.h"
#include "image_io.h"
#include "metal_library.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

namespace fs = std::filesystem;

TEST(Interreflections, LoadsAndTheBowlIsAConsistentShell) {
  nk::test::ScratchDir dir("interreflections");
  fs::create_directories(dir / "scenes"), fs::create_directories(dir / "out/env");
  for (const char* f : {"interreflections.json", "bowl.obj"})
    fs::copy_file(std::string(TESTS_DIR) + "/../scenes/" + f, dir / (std::string("scenes/") + f));
  const nk::WavelengthGrid grid;
  const LatLongImage studio = make_studio(StudioSettings{}, analytic_observer(grid), grid);  // nkenv's defaults
  nk::write_exr_rgb(dir / "out/env/studio.exr", Imf::Header(studio.width, studio.height), studio.rgb);
  const Scene s = load_scene_file(dir / "scenes/interreflections.json", compiled_metals());
  ASSERT_TRUE(s.environment_map);
  ASSERT_EQ(s.meshes.size(), 4u);  // the bowl, three rings
  EXPECT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.quads.size(), 3u);  // the floor, two mirrors
  // The bowl: 64 × 16 segments, two shells of 64 cap triangles and 15 × 64 quads, and 64 rim quads.
  const std::vector<Triangle>& bowl = s.meshes[0].tris;
  EXPECT_EQ(bowl.size(), 2u * (64 + 15 * 64 * 2) + 64 * 2);
  const float scale = 0.85f, inner = scale * 1.0f, outer = scale * 1.06f;
  const V3 centre{1.2f, outer, -0.9f};  // the shells' centre: translate + the outer radius up
  int inward = 0, outward = 0;
  for (const Triangle& t : bowl) {
    ASSERT_TRUE(t.smooth);
    const V3 face = cross(t.b - t.a, t.c - t.a);
    for (const auto& [p, n] : {std::pair{t.a, t.na}, std::pair{t.b, t.nb}, std::pair{t.c, t.nc}}) {
      const float d = length(p - centre);
      EXPECT_GE(d, inner - 1e-4f);
      EXPECT_LE(d, outer + 1e-4f);
      EXPECT_LE(p.y, centre.y + 1e-4f);  // a bowl opening up
      EXPECT_GT(dot(face, n), 0) << "winding against the normal";
      EXPECT_NEAR(length(n), 1.0f, 1e-3f);
      if (std::abs(d - inner) < 1e-3f) inward += dot(n, centre - p) > 0.999f * d;
      if (std::abs(d - outer) < 1e-3f && n.y < 0.999f) outward += dot(n, p - centre) > 0.999f * d;
    }
  }
  EXPECT_GT(inward, 3 * 1900);  // every inner-shell corner's normal points at the centre
  EXPECT_GT(outward, 3 * 1900);
  RenderSettings rs;
  rs.width = 48, rs.height = 30, rs.spp = 2, rs.threads = 2;
  RenderStats stats;
  const Image img = render(s, rs, stats);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) ASSERT_TRUE(std::isfinite(img.at(x, y).x + img.at(x, y).y + img.at(x, y).z));
}

}  // namespace
}  // namespace nkr
