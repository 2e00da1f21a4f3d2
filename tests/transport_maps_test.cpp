// `nkrender transport-maps` end to end: one bounce off gold costs RGB transport nothing beyond the noise, two
// bounces (the periscope of tests/spectral_test.cpp) cost it the closed-form ΔE00 at every pixel.
#include "transport_maps.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ciede2000.h"
#include "periscope.h"
#include "recipe.h"
#include "spectral_fresnel.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using nk::test::ScratchDir;

// Runs the subcommand on `scene` (a file) and returns results.json.
nlohmann::json transport_maps(const ScratchDir& dir, const std::string& scene, const std::string& args) {
  std::string out;
  const std::string cmd = std::string(NKRENDER_EXE) + " transport-maps " + scene + " " + args + " -q --out " +
                          dir.path + " --data-dir " + nk::test::data_root();
  EXPECT_EQ(nk::test::run_capturing(cmd, dir, out), 0) << out;
  return nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
}

// A smooth gold sphere under a uniform white sky: the LUT is the spectral integral at each angle, so the RGB map
// is the spectral render's noise alone, below the noise floor (which holds the noise of two spectral renders).
TEST(TransportMaps, OneBounceOffGoldIsWithinTheNoise) {
  REQUIRE_DATA();
  ScratchDir dir("transport_maps_one");
  const nlohmann::json r =
      transport_maps(dir, std::string(TESTS_DIR) + "/scenes/mirror_gold.json", "--width 16 --height 16 --spp 256");
  for (const std::string f : {"rgb", "spectral", "spectral_seed2", "delta_e_rgb", "delta_e_noise_floor"}) {
    EXPECT_TRUE(fs::exists(dir / (f + ".exr"))) << f;
    EXPECT_TRUE(fs::exists(dir / (f + ".png"))) << f;
  }
  for (const std::string f : {"grid.png", "results.md"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto& rgb = r["maps"]["rgb"]["all_pixels"];
  const auto& noise = r["maps"]["noise_floor"]["all_pixels"];
  EXPECT_EQ(rgb["pixels"].get<int>(), 256);
  EXPECT_GT(noise["mean"].get<double>(), 0.3);  // spectral colour noise is real at 256 spp
  EXPECT_LT(rgb["mean"].get<double>(), 0.85 * noise["mean"].get<double>());
  EXPECT_LT(rgb["fraction_above_2"].get<double>(), noise["fraction_above_2"].get<double>());
  EXPECT_GT(r["maps"]["rgb"]["metal_pixels"]["pixels"].get<int>(), 50);
}

// Two smooth gold mirrors at 45°: spectral transport gives Σ_λ w(λ) R(λ, 45°)², RGB transport LUT(45°)²; every
// pixel sees both mirrors, so the map is their ΔE00 (≈ 3.1 in sRGB) everywhere, far above the noise floor.
TEST(TransportMaps, PeriscopeMapIsTheClosedFormTwoBounceError) {
  REQUIRE_DATA();
  const nkr::MetalLibrary lib = nkr::compiled_metals();
  const int gold = lib.find("gold");
  ASSERT_GE(gold, 0);
  const auto [lut2, spectral2] = nk::test::periscope_closed_form(lib, gold);
  const double closed_form = nk::delta_e_rgb(lut2, spectral2, nk::color_space(lib.color_space()));
  EXPECT_NEAR(closed_form, 3.1, 0.1);

  ScratchDir dir("transport_maps_periscope");
  const std::string scene = dir / "periscope.json";
  std::ofstream(scene) << nk::test::kPeriscope;
  const nlohmann::json r = transport_maps(dir, scene, "--width 8 --height 8 --spp 256");
  const auto& rgb = r["maps"]["rgb"]["metal_pixels"];
  const auto& noise = r["maps"]["noise_floor"]["all_pixels"];
  EXPECT_EQ(rgb["pixels"].get<int>(), 64);  // every pixel sees the first mirror
  EXPECT_NEAR(rgb["mean"].get<double>(), closed_form, 0.2);
  EXPECT_GT(rgb["fraction_above_2"].get<double>(), 0.9);
  EXPECT_LT(noise["mean"].get<double>(), closed_form / 3);
}

TEST(TransportMaps, BadOptionsAreClearErrors) {
  ScratchDir dir("transport_maps_bad");
  const std::string exe = std::string(NKRENDER_EXE) + " transport-maps -q --width 8 --height 8 --out " + dir.path + " ";
  const std::string gold = std::string(TESTS_DIR) + "/scenes/mirror_gold.json";
  std::string out;
  EXPECT_NE(nk::test::run_capturing(exe + gold + " --spp 1 --noise-seed 1", dir, out), 0);
  EXPECT_NE(out.find("--noise-seed: must differ from --seed (1)"), std::string::npos) << out;
  EXPECT_EQ(nk::test::run_capturing(exe + gold + " --spp 0", dir, out), 105);
  EXPECT_NE(out.find("--spp: expected an integer from 1 to 1048576, got 0"), std::string::npos) << out;
  EXPECT_NE(nk::test::run_capturing(exe + gold + " --spp 1 --materials /nonexistent/manifest.json", dir, out), 0);
  EXPECT_NE(out.find("/nonexistent/manifest.json"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "spectral.exr"));  // nothing rendered for a bad request
}

}  // namespace
