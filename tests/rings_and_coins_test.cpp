// scenes/rings_and_coins.json end to end: it loads with the studio environment nkenv makes (written here
// from the same generator, where the scene expects it), and each coin's face renders in its metal's hue.
#include <gtest/gtest.h>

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

// The mean colour of the 3 × 3 pixels round the pixel that world point p projects to (through the lens centre).
V3 around(const Image& img, const Scene& s, V3 p) {
  P2 r{0.5f, 0.5f};
  EXPECT_TRUE(s.camera.raster(s.camera.position, p, static_cast<float>(img.width) / img.height, r));
  const int cx = static_cast<int>(r.x * img.width), cy = static_cast<int>(r.y * img.height);
  V3 sum{0, 0, 0};
  for (int y = cy - 1; y <= cy + 1; ++y)
    for (int x = cx - 1; x <= cx + 1; ++x) sum += img.at(x, y);
  return sum / 9.0f;
}

TEST(RingsAndCoins, LoadsWithTheStudioAndEachCoinHasItsMetalsHue) {
  nk::test::ScratchDir dir("rings_and_coins");
  fs::create_directories(dir / "scenes"), fs::create_directories(dir / "out/env");
  fs::copy_file(std::string(TESTS_DIR) + "/../scenes/rings_and_coins.json", dir / "scenes/rings_and_coins.json");
  const nk::WavelengthGrid grid;
  const LatLongImage studio = make_studio(StudioSettings{}, analytic_observer(grid), grid);  // nkenv's defaults
  nk::write_exr_rgb(dir / "out/env/studio.exr", Imf::Header(studio.width, studio.height), studio.rgb);
  const Scene s = load_scene_file(dir / "scenes/rings_and_coins.json", compiled_metals());
  ASSERT_TRUE(s.environment_map);
  RenderSettings rs;
  rs.width = 160, rs.height = 90, rs.spp = 32, rs.threads = 2;
  RenderStats stats;
  const Image img = render(s, rs, stats);
  EXPECT_EQ(s.meshes.size(), 7u);  // four rings, three coins
  // The same render with copper and brass made silver: the same paths see the same studio, so the ratio of the
  // two images at a coin is its metal's reflectance over silver's, whatever part of the studio it reflects.
  Scene as_silver = s;
  const int copper = s.metals.find("copper"), brass = s.metals.find("brass"), silver = s.metals.find("silver");
  ASSERT_GE(copper, 0);
  ASSERT_GE(brass, 0);
  ASSERT_GE(silver, 0);
  for (Material& m : as_silver.materials)
    if (m.type == MaterialType::conductor && (m.metal == copper || m.metal == brass)) m.metal = silver;
  const Image ref = render(as_silver, rs, stats);
  auto ratio = [&](V3 p) {
    const V3 a = around(img, s, p), b = around(ref, s, p);
    return V3{a.x / b.x, a.y / b.y, a.z / b.z};
  };
  // The coins' face centres (scene file): copper, brass, silver.
  const V3 at_cu{-2.9f, 0.18f, 0.75f}, at_cuzn{0.9f, 0.16f, -2.75f}, at_ag{0.55f, 0.29f, 1.39f};
  // What the LUTs say for a mirror reflection at the angle the camera sees each face centre at (faces up; the
  // silver coin leans 6°): copper's and brass's Fresnel colour over silver's, per channel.
  auto expected = [&](int metal, V3 p, V3 face) {
    const float c = dot(normalize(s.camera.position - p), face);
    const Color f = s.metals.fresnel(metal, c), g = s.metals.fresnel(silver, c);
    return V3{f.r / g.r, f.g / g.g, f.b / g.b};
  };
  const V3 cu = ratio(at_cu), cuzn = ratio(at_cuzn), ag = ratio(at_ag);
  const V3 cu_lut = expected(copper, at_cu, {0, 1, 0}), cuzn_lut = expected(brass, at_cuzn, {0, 1, 0});
  for (int k = 0; k < 3; ++k) {
    // Scratches and the rough lobe (brass, α = 0.06) spread the reflection over nearby angles; gold for copper
    // would be 0.25 off in blue.
    EXPECT_NEAR(cu[k], cu_lut[k], 0.08) << "copper, channel " << k;
    EXPECT_NEAR(cuzn[k], cuzn_lut[k], 0.08) << "brass, channel " << k;
    EXPECT_FLOAT_EQ(ag[k], 1.0f) << "silver against itself, channel " << k;
  }
  // And the hues as one sees them: copper red over blue, brass yellow (red and green over blue).
  EXPECT_GT(cu.x, 1.4f * cu.z);
  EXPECT_GT(cuzn.y, 1.3f * cuzn.z);
}

}  // namespace
}  // namespace nkr
