// `nkrender fresnel-maps`: the per-pixel ΔE00 maps, their statistics, and the subcommand end to end.
#include "fresnel_maps.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ciede2000.h"
#include "image_io.h"
#include "scene_file.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using nk::test::ScratchDir;

// XYZ of a CIELAB colour relative to `white` (CIE 15:2004 §8.2.1, inverted).
nk::Vec3 lab_to_xyz(double l, double a, double b, const nk::Vec3& white) {
  const double fy = (l + 16) / 116, fx = fy + a / 500, fz = fy - b / 200, d = 6.0 / 29;
  auto finv = [&](double t) { return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29); };
  return {white[0] * finv(fx), white[1] * finv(fy), white[2] * finv(fz)};
}

const auto run = &nk::test::run_capturing;  // exit status, and what the command printed

std::vector<float> read_map_exr(const std::string& path, int& w, int& h, std::string& quantity) {
  Imf::InputFile file(path.c_str());
  const auto box = file.header().dataWindow();
  w = box.max.x - box.min.x + 1, h = box.max.y - box.min.y + 1;
  quantity = file.header().typedAttribute<Imf::StringAttribute>("nkrender_quantity").value();
  EXPECT_NE(file.header().channels().findChannel("Y"), nullptr) << path;
  std::vector<float> v(static_cast<size_t>(w) * h);
  Imf::FrameBuffer fb;
  fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), sizeof(float) * w));
  file.setFrameBuffer(fb);
  file.readPixels(box.min.y, box.max.y);
  return v;
}

TEST(FresnelMaps, RenderAgainstItselfIsExactlyZero) {
  nkr::RenderSettings rs;
  rs.width = rs.height = 12, rs.spp = 4;
  nkr::RenderStats stats;
  const nkr::Image img = nkr::render(
      nkr::load_scene_file(std::string(TESTS_DIR) + "/scenes/mirror_gold.json", nkr::compiled_metals()), rs, stats);
  for (float d : delta_e_map(img, img, nk::color_space("srgb"), 1)) ASSERT_EQ(d, 0.0f);
}

// Sharma, Wu & Dalal (2005), Table 1, pairs 1, 17, 25 and 31: L*a*b* of both samples and their ΔE00.
TEST(FresnelMaps, SharmaPairsPlacedInAnImageGiveTheirPublishedDeltaE) {
  const double pairs[4][7] = {{50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
                              {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
                              {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
                              {90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441}};
  for (const char* space_name : {"srgb", "acescg"})
    for (double white_y : {1.0, 4.0}) {
      // The Lab white is the space's white at Y = white_y: each colour's XYZ is made relative to that white.
      const nk::ColorSpace cs = nk::color_space(space_name);
      nk::Vec3 white = nk::xyz_from_chromaticity(cs.white);
      for (double& c : white) c *= white_y;
      const nk::Mat3 to_rgb = nk::inverse(nk::rgb_to_xyz(cs));
      nkr::Image a{4, 1, {}}, b{4, 1, {}};
      for (const auto& p : pairs) {
        for (int c = 0; c < 3; ++c)
          a.rgb.push_back(static_cast<float>(nk::mul(to_rgb, lab_to_xyz(p[0], p[1], p[2], white))[c]));
        for (int c = 0; c < 3; ++c)
          b.rgb.push_back(static_cast<float>(nk::mul(to_rgb, lab_to_xyz(p[3], p[4], p[5], white))[c]));
      }
      const std::vector<float> map = delta_e_map(a, b, cs, white_y);
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(map[i], pairs[i][6], 2e-4) << space_name << ", white Y " << white_y << ", pixel " << i;
    }
}

TEST(FresnelMaps, FractionsMeanAndPercentileOfAKnownMap) {
  // Values 0, 0.5, ..., 4.5, twenty pixels each: 7 of the 10 values exceed 1 (strictly), 5 exceed 2.
  std::vector<float> map;
  for (int i = 0; i < 200; ++i) map.push_back(0.5f * (i % 10));
  const DeltaEStats s = delta_e_stats(map);
  EXPECT_EQ(s.pixels, 200u);
  EXPECT_DOUBLE_EQ(s.above1, 0.7);
  EXPECT_DOUBLE_EQ(s.above2, 0.5);
  EXPECT_DOUBLE_EQ(s.mean, 2.25);
  EXPECT_EQ(s.max, 4.5);
  // 0..999: the nearest-rank 99th percentile is the 990th smallest, 989.
  std::vector<float> ramp;
  for (int i = 0; i < 1000; ++i) ramp.push_back(static_cast<float>(i));
  EXPECT_EQ(delta_e_stats(ramp).p99, 989);
  // Masked to the even pixels of the first map: values 0, 1, 2, 3, 4, so only 2, 3, 4 exceed 1 and 3, 4 exceed 2.
  std::vector<unsigned char> even(200);
  for (int i = 0; i < 200; i += 2) even[i] = 1;
  const DeltaEStats m = delta_e_stats(map, even);
  EXPECT_EQ(m.pixels, 100u);
  EXPECT_DOUBLE_EQ(m.above1, 0.6);
  EXPECT_DOUBLE_EQ(m.above2, 0.4);
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
}

// A perfect gold mirror under a uniform white sky: every model takes the same paths (the Fresnel value does
// not steer a mirror's sampling), so the maps hold the models' errors alone. The LUT is within 2.5e-4 of the
// exact integral at every angle, a ΔE00 of order 1e-3; Schlick misses gold by up to 2.66 (README, "nkc
// report"), so lut must differ from spectral far less than schlick does.
TEST(FresnelMaps, SubcommandWritesEveryFileAndLutIsCloserThanSchlick) {
  REQUIRE_DATA();
  ScratchDir dir("fresnel_maps");
  std::string out;
  const std::string cmd = std::string(NKRENDER_EXE) + " fresnel-maps " + TESTS_DIR +
                          "/scenes/mirror_gold.json --width 16 --height 16 --spp 4 -q --out " + dir.path +
                          " --data-dir " + nk::test::data_root();
  ASSERT_EQ(run(cmd, dir, out), 0) << out;
  for (const std::string f : {"spectral", "lut", "schlick", "f82", "spectral_seed2", "delta_e_noise_floor",
                              "delta_e_lut", "delta_e_schlick", "delta_e_f82"}) {
    EXPECT_TRUE(fs::exists(dir / (f + ".exr"))) << f;
    EXPECT_TRUE(fs::exists(dir / (f + ".png"))) << f;
  }
  for (const std::string f : {"grid.png", "results.json", "results.md"}) EXPECT_TRUE(fs::exists(dir / f)) << f;

  // The map file is the ΔE00 of the two written renders, recomputed here pixel by pixel.
  int w, h, sw, sh, lw, lh;
  std::string quantity;
  const std::vector<float> map = read_map_exr(dir / "delta_e_schlick.exr", w, h, quantity);
  EXPECT_NE(quantity.find("CIEDE2000"), std::string::npos) << quantity;
  const std::vector<float> spectral = nk::read_exr_rgb(dir / "spectral.exr", sw, sh),
                           schlick = nk::read_exr_rgb(dir / "schlick.exr", lw, lh);
  ASSERT_EQ(w * h, 256);
  ASSERT_EQ(sw * sh, 256);
  const nk::ColorSpace srgb = nk::color_space("srgb");
  for (int i = 0; i < 256; ++i) {
    const nk::Vec3 p{schlick[3 * i], schlick[3 * i + 1], schlick[3 * i + 2]},
        q{spectral[3 * i], spectral[3 * i + 1], spectral[3 * i + 2]};
    ASSERT_NEAR(map[i],
                nk::ciede2000(nk::xyz_to_lab(nk::mul(nk::rgb_to_xyz(srgb), p), nk::xyz_from_chromaticity(srgb.white)),
                              nk::xyz_to_lab(nk::mul(nk::rgb_to_xyz(srgb), q), nk::xyz_from_chromaticity(srgb.white))),
                1e-4)
        << "pixel " << i;
  }

  const nlohmann::json r = nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
  const auto& m = r["models"];
  const double lut_max = m["lut"]["all_pixels"]["max"], schlick_mean = m["schlick"]["all_pixels"]["mean"],
               lut_mean = m["lut"]["all_pixels"]["mean"];
  EXPECT_LT(lut_max, 0.02);
  EXPECT_GT(schlick_mean, 0.1);
  EXPECT_LT(lut_mean * 20, schlick_mean);
  EXPECT_GT(m["schlick"]["metal_pixels"]["pixels"].get<int>(), 50);  // the sphere fills most of the frame
}

TEST(FresnelMaps, BadOptionsAreClearErrors) {
  ScratchDir dir("fresnel_maps_bad");
  const std::string exe = std::string(NKRENDER_EXE) + " fresnel-maps -q --width 8 --height 8 --out " + dir.path + " ";
  const std::string gold = std::string(TESTS_DIR) + "/scenes/mirror_gold.json";
  std::string out;
  EXPECT_NE(run(exe + gold + " --spp 1 --models lut,phong", dir, out), 0);
  EXPECT_NE(out.find("--models: unknown model 'phong' (expected lut, schlick or f82)"), std::string::npos) << out;
  EXPECT_EQ(run(exe + gold + " --spp 0", dir, out), 105);  // CLI11's exit code for a failed check
  EXPECT_NE(out.find("--spp: expected an integer from 1 to 1048576, got 0"), std::string::npos) << out;
  EXPECT_EQ(run(exe + gold + " --spp -3", dir, out), 105);
  EXPECT_NE(out.find("--spp: expected an integer from 1 to 1048576, got -3"), std::string::npos) << out;
  EXPECT_EQ(run(exe + gold + " --spp 1 --white-y 0", dir, out), 105);
  EXPECT_NE(out.find("--white-y: expected a positive number, got 0"), std::string::npos) << out;
  EXPECT_EQ(run(exe + gold + " --spp 1 --multiscatter some", dir, out), 105);
  EXPECT_NE(out.find("--multiscatter: unknown multiple-scattering mode 'some': expected none, tables or random-walk"),
            std::string::npos)
      << out;
  EXPECT_NE(run(exe + gold + " --spp 1 --models spectral", dir, out), 0);
  EXPECT_NE(out.find("'spectral' is the reference"), std::string::npos) << out;
  const std::string furnace = std::string(TESTS_DIR) + "/scenes/furnace.json";
  EXPECT_NE(run(exe + furnace + " --spp 1", dir, out), 0);
  EXPECT_NE(out.find(furnace + ": the scene has no metal"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "spectral.exr"));  // nothing rendered for a bad request
}

}  // namespace
