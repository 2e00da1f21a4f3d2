#include "cheap_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "ciede2000.h"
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
  Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), s.grid,
                                   "D65", color_space("srgb"));
  const MaterialLut m =
      compile_material({"gold", "Gold", "nk/freesnell/au.nk", "", {}}, test::data("nk/freesnell/au.nk"), c, s);
  return {c, m.nk, media_on_grid(m.nk, 1.0)};
}

TEST(CheapModels, SchlickMatchesHandValuesAndTheExactIntegralAtGrazing) {
  // F0 + (1 − F0)(1 − μ)⁵ by hand: at μ = 1/2 the weight is 1/32, at μ = 1/5 it is 0.8⁵ = 0.32768.
  const Vec3 f0{0.04, 0.5, 0.9};
  const Vec3 half = schlick(f0, 0.5), fifth = schlick(f0, 0.2);
  const double expect_half[3] = {0.07, 0.515625, 0.903125}, expect_fifth[3] = {0.3545728, 0.66384, 0.932768};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(half[c], expect_half[c], 1e-14);
    EXPECT_NEAR(fifth[c], expect_fifth[c], 1e-14);
  }
  // Schlick's grazing value is 1 by its form; the exact integral's must be 1 too (white maps to white).
  REQUIRE_DATA();
  const Gold g = gold();
  const Vec3 f90 = spectral_rgb(g.media, g.c, 0.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f90[c], 1.0, 1e-6);
}

TEST(CheapModels, F82TintMatchesHoffmansFormulaByHand) {
  // a = (Schlick(1/7) − F82)/((1/7)(6/7)⁶), exact fractions worked by hand (Python's fractions):
  // F0, F82 = 0.2, 0.3 → a = 2224649/466560; 0.5, 0.6 → 1081577/466560; 0.9, 0.9 → 49/60.
  const F82Tint m = fit_f82_tint({0.2, 0.5, 0.9}, {0.3, 0.6, 0.9});
  const double a[3] = {2224649.0 / 466560, 1081577.0 / 466560, 49.0 / 60};
  const double tint[3] = {0.5261944021205986, 0.8204206158727576, 0.9511063324090318};  // F82 / Schlick(1/7)
  const double at_half[3] = {0.187748477553798, 0.497514102553798, 0.8967447916666667};
  const double at_fifth[3] = {0.21215326463648834, 0.5422998246364883, 0.8899511466666666};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(m.a[c], a[c], 1e-12) << c;
    EXPECT_NEAR(m.tint[c], tint[c], 1e-12) << c;
    EXPECT_NEAR(f82_tint(m, 0.5)[c], at_half[c], 1e-12) << c;
    EXPECT_NEAR(f82_tint(m, 0.2)[c], at_fifth[c], 1e-12) << c;
  }
}

TEST(CheapModels, F82TintOfGoldBeatsSchlickNearGrazing) {
  REQUIRE_DATA();
  const Gold g = gold();
  const F82Tint m = fit_f82_tint(spectral_rgb(g.media, g.c, 1.0), spectral_rgb(g.media, g.c, kF82Mu));
  // Gold's red dips below Schlick near 82° (a > 0, tint < 1); its green rises above it (a < 0).
  EXPECT_GT(m.a[0], 0.3);
  EXPECT_LT(m.tint[0], 1);
  EXPECT_LT(m.a[1], -0.1);
  // Away from its fit point, between 75° and 88°, the fit is closer to the exact integral than Schlick.
  for (double deg : {75.0, 78.0, 85.0, 88.0}) {
    const double mu = std::cos(deg * M_PI / 180);
    const Vec3 exact = spectral_rgb(g.media, g.c, mu), s = schlick(m.f0, mu), t = f82_tint(m, mu);
    double schlick_off = 0, f82_off = 0;
    for (int c = 0; c < 3; ++c) schlick_off += std::abs(s[c] - exact[c]), f82_off += std::abs(t[c] - exact[c]);
    EXPECT_LT(f82_off, 0.5 * schlick_off) << deg;
  }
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

// The recorded errors, recomputed here: CIEDE2000 of each model against the exact integral at θ = 0°,
// 0.5°, ..., 90°, with its mean, its largest value, where that is, and the largest up to 60°.
ModelError recompute(const std::function<Vec3(double)>& model, const Gold& g) {
  ModelError e;
  for (int half_deg = 0; half_deg <= 180; ++half_deg) {
    const double mu = half_deg == 180 ? 0.0 : std::cos(half_deg * M_PI / 360);
    const double de = delta_e_rgb(model(mu), spectral_rgb(g.media, g.c, mu), g.c.space);
    e.mean_de += de / 181;
    if (de > e.max_de) e.max_de = de, e.angle_of_max_deg = half_deg / 2.0;
    if (half_deg <= 120) e.max_de_below_60 = std::max(e.max_de_below_60, de);
  }
  return e;
}

void expect_same(const ModelError& got, const ModelError& want, const char* model) {
  EXPECT_NEAR(got.max_de, want.max_de, 1e-9) << model;
  EXPECT_NEAR(got.mean_de, want.mean_de, 1e-9) << model;
  EXPECT_EQ(got.angle_of_max_deg, want.angle_of_max_deg) << model;
  EXPECT_NEAR(got.max_de_below_60, want.max_de_below_60, 1e-9) << model;
}

TEST(CheapModels, ErrorsAreRecordedAndSchlickIsWorstNearGrazing) {
  REQUIRE_DATA();
  const Gold g = gold();
  const CheapModels m = evaluate_cheap_models(g.media, g.nk, g.c, WavelengthGrid{}, 1.0);
  const Vec3 f0 = spectral_rgb(g.media, g.c, 1.0);
  expect_same(m.schlick_error, recompute([&](double mu) { return schlick(f0, mu); }, g), "schlick");
  expect_same(m.f82_error, recompute([&](double mu) { return f82_tint(m.f82, mu); }, g), "f82");
  expect_same(m.projected_error, recompute([&](double mu) { return rgb_ior_fresnel(m.projected, 1.0, mu); }, g),
              "projected");
  expect_same(m.sampled_error, recompute([&](double mu) { return rgb_ior_fresnel(m.sampled, 1.0, mu); }, g), "sampled");
  EXPECT_GT(m.schlick_error.max_de, 1.0);  // gold: Schlick is visibly off
  EXPECT_GT(m.schlick_error.angle_of_max_deg, 70);
  EXPECT_LT(m.f82_error.max_de, m.schlick_error.max_de);  // the F82 term earns its keep
  EXPECT_GT(m.projected_error.max_de, 1.0);               // gold's steep blue edge does not survive three numbers
}

}  // namespace
}  // namespace nk
