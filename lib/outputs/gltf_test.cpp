// metals.gltf as committed in generated/, against manifest.json beside it and the film datasets: F0 per metal
// (clamped into [0, 1]), the F82 tint recomputed from F0 and F82, the clamp and its cost, a coated metal's
// iridescence parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cheap_models.h"
#include "ciede2000.h"
#include "dataset.h"
#include "outputs.h"
#include "test_support.h"

namespace nk {
namespace {

using nlohmann::json;

json read_generated(const std::string& name) {
  return json::parse(test::read_file(std::string(NKC_SOURCE_DIR) + "/generated/" + name));
}

Vec3 vec3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// n of a dataset at `nm`, linear in wavelength between its rows (the recipe's default interpolation).
double n_at(const NkTable& t, double nm) {
  auto hi =
      std::lower_bound(t.rows.begin(), t.rows.end(), nm, [](const NkRow& r, double x) { return r.wavelength_nm < x; });
  if (hi->wavelength_nm == nm) return hi->n;
  const NkRow& lo = *(hi - 1);
  return lo.n + (hi->n - lo.n) * (nm - lo.wavelength_nm) / (hi->wavelength_nm - lo.wavelength_nm);
}

TEST(GltfPresets, EveryMaterialIsItsManifestF0AndF82Tint) {
  const json g = read_generated("metals.gltf"), man = read_generated("manifest.json");
  EXPECT_EQ(man["gltf"], "metals.gltf");
  EXPECT_EQ(g["asset"]["version"], "2.0");
  ASSERT_EQ(man["settings"]["color_space"]["name"], "srgb");  // the committed compile: no conversion
  ASSERT_EQ(g["materials"].size(), man["materials"].size());
  int clamped = 0;
  for (size_t i = 0; i < g["materials"].size(); ++i) {
    const json &gm = g["materials"][i], &mm = man["materials"][i];
    SCOPED_TRACE(mm["name"].get<std::string>());
    EXPECT_EQ(gm["name"], mm["name"]);
    const Vec3 f0 = vec3(mm["f0"]), f82 = vec3(mm["models"]["f82_tint"]["f82_at_mu_1_7"]);
    const json& pbr = gm["pbrMetallicRoughness"];
    EXPECT_EQ(pbr["metallicFactor"], 1.0);
    EXPECT_EQ(pbr["baseColorFactor"][3], 1.0);
    Vec3 base{};
    for (int c = 0; c < 3; ++c) {
      base[c] = std::clamp(f0[c], 0.0, 1.0);
      EXPECT_FLOAT_EQ(pbr["baseColorFactor"][c].get<double>(), base[c]);
    }
    const bool was_clamped = base != f0;
    clamped += was_clamped;
    EXPECT_EQ(gm["extras"]["base_color_clamped"], was_clamped);
    EXPECT_NEAR(gm["extras"]["clamp_de00"].get<double>(), delta_e_rgb(f0, base, color_space("srgb")), 1e-4);
    // The tint on the clamped base: F82 / Schlick(1/7); the manifest's own where nothing was clamped.
    const Vec3 s = schlick(base, 1.0 / 7);
    for (int c = 0; c < 3; ++c) {
      const double tint = gm["extensions"]["KHR_materials_specular"]["specularColorFactor"][c].get<double>();
      EXPECT_NEAR(tint, f82[c] / s[c], 1e-5);
      if (!was_clamped) {
        EXPECT_NEAR(tint, mm["models"]["f82_tint"]["tint"][c].get<double>(), 1e-5);
      }
    }
    EXPECT_FLOAT_EQ(gm["extras"]["f82_tint_error"]["max_de00"].get<double>(),
                    mm["models"]["f82_tint"]["error"]["max_de00"].get<double>());
    EXPECT_EQ(gm["extensions"].contains("KHR_materials_iridescence"), !mm["film"].is_null());
  }
  EXPECT_GE(clamped, 1);  // gold's red at least
}

TEST(GltfPresets, GoldsRedIsClampedAndCosted) {
  const json g = read_generated("metals.gltf");
  for (const json& m : g["materials"]) {
    if (m["name"] != "gold") continue;
    EXPECT_GT(m["extras"]["f0_linear_srgb"][0].get<double>(), 1.0);
    EXPECT_EQ(m["pbrMetallicRoughness"]["baseColorFactor"][0], 1.0);
    EXPECT_TRUE(m["extras"]["base_color_clamped"].get<bool>());
    EXPECT_GT(m["extras"]["clamp_de00"].get<double>(), 0.1);
    return;
  }
  FAIL() << "no gold in metals.gltf";
}

TEST(GltfPresets, ACoatedMetalCarriesItsFilmsIndexAndThicknessRange) {
  const json g = read_generated("metals.gltf"), man = read_generated("manifest.json");
  int coated = 0;
  for (size_t i = 0; i < g["materials"].size(); ++i) {
    const json &mm = man["materials"][i], &film = mm["film"];
    if (film.is_null()) continue;
    SCOPED_TRACE(mm["name"].get<std::string>());
    ++coated;
    const json& ir = g["materials"][i]["extensions"]["KHR_materials_iridescence"];
    EXPECT_EQ(ir["iridescenceFactor"], 1.0);
    EXPECT_FLOAT_EQ(ir["iridescenceThicknessMinimum"].get<double>(), film["thickness_nm"][0].get<double>());
    EXPECT_FLOAT_EQ(ir["iridescenceThicknessMaximum"].get<double>(), film["thickness_nm"][1].get<double>());
    const NkTable t = load_dataset(test::data(film["dataset"].get<std::string>()));
    EXPECT_NEAR(ir["iridescenceIor"].get<double>(), n_at(t, 550), 1e-5);
    EXPECT_GT(ir["iridescenceIor"].get<double>(), 1.3);  // an oxide, not the spec's default
  }
  EXPECT_GE(coated, 1);
  const std::vector<std::string> used = g["extensionsUsed"];
  EXPECT_EQ(used, (std::vector<std::string>{"KHR_materials_specular", "KHR_materials_iridescence"}));
}

// A Rec.2020 compile's base colour is its F0 taken to linear sRGB (display_matrix), then clamped; the asset says so.
TEST(GltfPresets, ARec2020CompileIsConvertedToLinearSrgb) {
  test::ScratchDir dir("gltf_rec2020");
  CompileSettings s;
  s.catalog =
      test::write_file(dir, "catalog.json", R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"}]})");
  s.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
  s.space = "rec2020";
  s.angles = 16, s.rough_mu = 4, s.rough_r = 4, s.threads = 1, s.grid.step_nm = 5;
  s.out_dir = dir / "out";
  const CompileResult r = compile_catalog(s);
  ASSERT_TRUE(r.failures.empty());
  write_outputs(r, s);
  const json g = json::parse(test::read_file(s.out_dir + "/metals.gltf"));
  EXPECT_NE(g["asset"]["extras"]["conversion"].get<std::string>().find("rec2020 to linear sRGB"), std::string::npos);
  const Vec3 srgb = mul(display_matrix(color_space("rec2020")), r.materials[0].f0);
  const json& base = g["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"];
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(base[c].get<double>(), std::clamp(srgb[c], 0.0, 1.0));
  EXPECT_GT(srgb[0], 1.0);                   // gold's red is outside sRGB from Rec.2020 too, and clamped
  EXPECT_NE(r.materials[0].f0[1], srgb[1]);  // a conversion took place
}

}  // namespace
}  // namespace nk
