#include "cheap_models.h"

#include <gtest/gtest.h>

#include "compile_catalog.h"
#include "test_support.h"

namespace nk {
namespace {

struct Gold {
  Colorimetry c;
  Resampled nk;
  std::vector<FresnelMedium> media;
};

Gold gold() {
  CompileSettings s;
  Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), s.grid, "D65", color_space("srgb"));
  const MaterialLut m = compile_material({"gold", "Gold", "nk/freesnell/au.nk", ""}, test::data("nk/freesnell/au.nk"), c, s);
  return {c, m.nk, media_on_grid(m.nk, 1.0)};
}

TEST(CheapModels, SchlickEqualsTheLutAtNormalAndGrazingIncidence) {
  REQUIRE_DATA();
  const Gold g = gold();
  const Vec3 f0 = spectral_rgb(g.media, g.c, 1.0), f90 = spectral_rgb(g.media, g.c, 0.0);
  const Vec3 s0 = schlick(f0, 1.0), s90 = schlick(f0, 0.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(s0[c], f0[c]);
    EXPECT_NEAR(s90[c], f90[c], 1e-6);  // both 1: white at grazing
    EXPECT_NEAR(s90[c], 1.0, 1e-12);
  }
}

TEST(CheapModels, F82TintReproducesTheExactReflectanceAtOneSeventh) {
  REQUIRE_DATA();
  const Gold g = gold();
  const Vec3 exact = spectral_rgb(g.media, g.c, kF82Mu);
  const F82Tint m = fit_f82_tint(spectral_rgb(g.media, g.c, 1.0), exact);
  const Vec3 at = f82_tint(m, kF82Mu);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(at[c], exact[c], 1e-14);
  // It keeps Schlick's end points: F0 at normal incidence, 1 at grazing.
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(f82_tint(m, 1.0)[c], m.f0[c], 1e-15);
    EXPECT_NEAR(f82_tint(m, 0.0)[c], 1.0, 1e-15);
  }
  // Gold's red dips below Schlick near 82° (a > 0, tint < 1); its green rises above it (a < 0).
  EXPECT_GT(m.a[0], 0.3);
  EXPECT_LT(m.tint[0], 1);
  EXPECT_LT(m.a[1], -0.1);
}

TEST(CheapModels, ProjectionOfAConstantSpectrumIsGrey) {
  REQUIRE_DATA();
  const Gold g = gold();
  Resampled flat = g.nk;
  std::fill(flat.n.begin(), flat.n.end(), 0.5), std::fill(flat.k.begin(), flat.k.end(), 3.0);
  const RgbIor p = project_ior(flat, g.c);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(p.n[c], 0.5, 1e-5);
    EXPECT_NEAR(p.k[c], 3.0, 1e-5);
  }
  // Three-wavelength sampling reads the grid at 630, 532 and 465 nm.
  const RgbIor s = sample_ior(g.nk, WavelengthGrid{});
  EXPECT_DOUBLE_EQ(s.n[0], g.nk.n[630 - 360]);
  EXPECT_DOUBLE_EQ(s.k[2], g.nk.k[465 - 360]);
}

TEST(CheapModels, ErrorsAreRecordedAndSchlickIsWorstNearGrazing) {
  REQUIRE_DATA();
  const Gold g = gold();
  const CheapModels m = evaluate_cheap_models(g.media, g.nk, g.c, WavelengthGrid{}, 1.0);
  EXPECT_GT(m.schlick_error.max_de, 1.0);  // gold: Schlick is visibly off
  EXPECT_GT(m.schlick_error.angle_of_max_deg, 70);
  EXPECT_LT(m.f82_error.max_de, m.schlick_error.max_de);  // the F82 term earns its keep
  EXPECT_LE(m.schlick_error.mean_de, m.schlick_error.max_de);
  EXPECT_GT(m.projected_error.max_de, 1.0);  // gold's steep blue edge does not survive three numbers
}

}  // namespace
}  // namespace nk
