// The recipe: one spelling per setting, written and read back, and followed by everything rebuilt from it.
#include <ImfChromaticitiesAttribute.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "color_space.h"
#include "recipe.h"
#include "spectral_fresnel.h"
#include "data_path.h"
#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

int run(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// nkc compile of a few metals of the catalog (test::catalog_of), written beside the outputs' folder.
std::string nkc_compile(const test::ScratchDir& dir, const std::vector<std::string>& metals, const std::string& out,
                        const std::string& extra) {
  return std::string(NKC_EXE) + " compile --catalog " + test::catalog_of(dir, metals) + " --cie " + NKC_SOURCE_DIR +
         "/cie/catalog.json --out " + out + " " + extra;
}

TEST(Recipe, EverySpellingRoundTrips) {
  for (AngleParam p : {AngleParam::cos_theta, AngleParam::theta}) EXPECT_EQ(angle_param_from_string(to_string(p)), p);
  for (Interpolation i : {Interpolation::wavelength, Interpolation::energy})
    EXPECT_EQ(interpolation_from_string(to_string(i)), i);
  for (Extrapolation e : {Extrapolation::error, Extrapolation::clamp})
    EXPECT_EQ(extrapolation_from_string(to_string(e)), e);
  EXPECT_EQ(to_string(AngleParam::theta), "uniform-theta");
  EXPECT_EQ(angle_param_from_string("cos"), AngleParam::cos_theta);  // the command line's short name
  EXPECT_THROW(angle_param_from_string("uniform-sin"), std::invalid_argument);
  EXPECT_THROW(interpolation_from_string("cubic"), std::invalid_argument);
}

// The tables the CLI checks and its help read: canonical names first, the short names as aliases, and the
// error text listing both.
TEST(Recipe, NameTablesListCanonicalNamesAndAliases) {
  EXPECT_EQ(angle_param_names().names(), (std::vector<std::string>{"uniform-cos-theta", "uniform-theta"}));
  EXPECT_EQ(interpolation_names().all_spellings(),
            (std::vector<std::string>{"linear-in-wavelength", "wavelength", "linear-in-energy", "energy"}));
  EXPECT_EQ(extrapolation_names().expected(), "none or clamp");
  EXPECT_EQ(interpolation_from_string("energy"), Interpolation::energy);
  try {
    angle_param_from_string("uniform-sin");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "unknown angle parametrisation 'uniform-sin': expected uniform-cos-theta (cos) or uniform-theta (theta)");
  }
}

// resample_dataset finds the dataset through the recipe's catalog and the data roots and follows the recipe's
// interpolation: gold's n at 600 nm lies between its rows at 2.1 eV and 2.0 eV (n 0.18 and 0.13), linearly
// in photon energy or in wavelength.
TEST(Recipe, ResampleDatasetFollowsTheRecipe) {
  REQUIRE_DATA();
  Recipe r;
  r.catalog = std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json";
  const auto roots = data_search_path("");
  const int at = static_cast<int>(std::lround((600 - r.grid.start_nm) / r.grid.step_nm));
  ASSERT_DOUBLE_EQ(r.grid.at(at), 600);
  const double hc = 1239.84198, l0 = hc / 2.0, l1 = hc / 2.1;  // eV to nm
  r.interpolation = Interpolation::energy;
  const double u_energy = (1 / 600.0 - 1 / l0) / (1 / l1 - 1 / l0);
  EXPECT_NEAR(resample_dataset(r, "nk/freesnell/au.nk", roots).n[at], 0.13 + u_energy * 0.05, 1e-6);
  r.interpolation = Interpolation::wavelength;
  const double u_wavelength = (600.0 - l0) / (l1 - l0);
  EXPECT_NEAR(resample_dataset(r, "nk/freesnell/au.nk", roots).n[at], 0.13 + u_wavelength * 0.05, 1e-6);
  EXPECT_GT(std::abs(u_energy - u_wavelength) * 0.05, 1e-4);  // the two differ by more than the tolerance
}

TEST(Recipe, JsonRoundTripsWithCatalogsRelativeToTheManifest) {
  test::ScratchDir dir("recipe_json");
  Recipe r;
  r.angles = 77, r.param = AngleParam::theta, r.grid.step_nm = 5, r.interpolation = Interpolation::energy;
  r.extrapolation = Extrapolation::clamp, r.illuminant = "A", r.space = "acescg", r.ambient_ior = 1.33;
  r.catalog = dir.path + "/cat/catalog.json", r.cie_catalog = dir.path + "/cie.json";
  const nlohmann::json j = recipe_json(r, dir.path + "/out");
  EXPECT_EQ(j["catalog"], "../cat/catalog.json");
  const Recipe back = recipe_from_json(j, dir.path + "/out/manifest.json");
  EXPECT_EQ(back.angles, 77);
  EXPECT_EQ(back.param, AngleParam::theta);
  EXPECT_EQ(back.grid.step_nm, 5);
  EXPECT_EQ(back.interpolation, Interpolation::energy);
  EXPECT_EQ(back.extrapolation, Extrapolation::clamp);
  EXPECT_EQ(back.illuminant, "A");
  EXPECT_EQ(back.space, "acescg");
  EXPECT_EQ(back.ambient_ior, 1.33);
  EXPECT_EQ(fs::path(back.catalog), fs::path(r.catalog));
  EXPECT_EQ(fs::path(back.cie_catalog), fs::path(r.cie_catalog));
}

TEST(Recipe, ValidationBelongsToTheLibrary) {
  Recipe r;
  r.grid.step_nm = 7;  // 470 / 7 is not whole
  EXPECT_THROW(validate(r), std::invalid_argument);
  r.grid.step_nm = 10;
  EXPECT_NO_THROW(validate(r));
  r.angles = 1;
  EXPECT_THROW(validate(r), std::invalid_argument);
  r.angles = 2, r.ambient_ior = -1;
  EXPECT_THROW(validate(r), std::invalid_argument);
}

// The bug: the spectral ground truth was rebuilt on the default 1 nm grid whatever the LUT was made with.
TEST(Recipe, SpectralTruthFollowsTheManifestsGrid) {
  REQUIRE_DATA();
  test::ScratchDir dir("recipe_step5");
  ASSERT_EQ(run(nkc_compile(dir, {"gold", "silver", "copper", "chromium"}, dir / "lut", "--step 5")), 0);
  const auto manifest = nlohmann::json::parse(test::read_file(dir / "lut/manifest.json"));
  const Recipe r = recipe_from_json(manifest["settings"], dir / "lut/manifest.json");
  ASSERT_EQ(r.grid.step_nm, 5);
  const auto roots = data_search_path("");
  Recipe one_nm = r;
  one_nm.grid.step_nm = 1;
  double largest_gap = 0;
  for (const auto& m : manifest["materials"]) {
    const SpectralFresnel exact = spectral_fresnel(r, m["source"].get<std::string>(), roots);
    const SpectralFresnel default_grid = spectral_fresnel(one_nm, m["source"].get<std::string>(), roots);
    const double mu82 = std::cos(82 * M_PI / 180);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(exact.rgb(1)[c], m["f0"][c].get<double>(), 1e-6) << m["name"];  // the manifest stores float32
      EXPECT_NEAR(exact.rgb(mu82)[c], m["f82"][c].get<double>(), 1e-6) << m["name"];
      largest_gap = std::max(largest_gap, std::abs(default_grid.rgb(mu82)[c] - m["f82"][c].get<double>()));
    }
  }
  EXPECT_GT(largest_gap, 1e-5);  // so the check above tells the two grids apart
}

// The bugs: "-o out/x.exr" wrote out/x.exr.exr, and every EXR was labelled Rec.709 whatever its metals' space.
TEST(Recipe, RenderIsLabelledWithItsMetalsSpaceAndNamedAsAsked) {
  REQUIRE_DATA();
  test::ScratchDir dir("recipe_acescg");
  ASSERT_EQ(run(nkc_compile(dir, {"gold", "platinum", "copper"}, dir / "lut", "--space acescg --angles 64")),
            0);  // the default scene's
  ASSERT_EQ(run(std::string(NKRENDER_EXE) + " --materials " + dir.path +
                "/lut/manifest.json --width 8 --height 8 --spp 1 -q -o " + dir.path + "/img.exr"),
            0);
  EXPECT_TRUE(fs::exists(dir.path + "/img.exr"));
  EXPECT_TRUE(fs::exists(dir.path + "/img.png"));
  EXPECT_FALSE(fs::exists(dir.path + "/img.exr.exr"));
  Imf::InputFile f((dir.path + "/img.exr").c_str());
  ASSERT_TRUE(Imf::hasChromaticities(f.header()));
  const Imf::Chromaticities c = Imf::chromaticities(f.header());
  const ColorSpace aces = color_space("acescg");
  EXPECT_NEAR(c.red.x, aces.red.x, 1e-6);
  EXPECT_NEAR(c.green.y, aces.green.y, 1e-6);
  EXPECT_NEAR(c.white.x, aces.white.x, 1e-6);
  ASSERT_EQ(run(std::string(NKRENDER_EXE) + " --width 8 --height 8 --spp 1 -q -o " + dir.path + "/b.png"), 0);
  EXPECT_TRUE(fs::exists(dir.path + "/b.exr"));
  EXPECT_FALSE(fs::exists(dir.path + "/b.png.png"));
}

}  // namespace
}  // namespace nk
