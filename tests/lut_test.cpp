#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "compile_catalog.h"
#include "input_error.h"
#include "nk_lut.h"
#include "test_support.h"

namespace nk {
namespace {

CompileSettings source_settings() {
  CompileSettings s;
  s.catalog = std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json";
  s.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
  return s;
}

struct Compiled {
  MaterialLut m;
  Colorimetry c;
  std::vector<FresnelMedium> media;
};

Compiled compile_one(const std::string& dataset, const CompileSettings& s) {
  Colorimetry c = load_colorimetry(s.cie_catalog, data_search_path(""), s.grid, s.illuminant, color_space(s.space));
  MaterialLut m = compile_material({"m", "M", dataset, "", {}}, test::data(dataset), c, s);
  auto media = media_on_grid(m.nk, s.ambient_ior);
  return {std::move(m), std::move(c), std::move(media)};
}

nklut::Lut as_lut(const std::vector<float>& flat, const CompileSettings& s) {
  nklut::Lut l{};
  l.meta.size = s.angles;
  l.meta.param = s.param == AngleParam::cos_theta ? nklut::Param::cos_theta : nklut::Param::theta;
  l.rgb = flat.data();
  return l;
}

std::vector<float> flatten(const std::vector<Vec3>& rgb) {
  std::vector<float> f;
  for (const Vec3& v : rgb) f.insert(f.end(), {float(v[0]), float(v[1]), float(v[2])});
  return f;
}

// The promise of the LUT: one interpolated fetch reproduces the full spectral integral within 1e-4.
TEST(Lut, InterpolationReproducesTheExactIntegralOffGrid) {
  REQUIRE_DATA();
  const CompileSettings s = source_settings();
  std::mt19937 rng(7);
  for (const auto& e : load_catalog(s.catalog).materials) {
    const Compiled c = compile_one(e.dataset, s);
    const std::vector<float> flat = flatten(c.m.rgb);
    const nklut::Lut lut = as_lut(flat, s);
    double worst = 0;
    for (int i = 0; i < 3000; ++i) {
      // Midpoints between entries (the worst place for linear interpolation), plus random angles.
      const double cos_t = i < 1023 ? 1 - (i + 0.5) / 1023 : std::uniform_real_distribution<double>(0, 1)(rng);
      const Vec3 exact = spectral_rgb(c.media, c.c, cos_t);
      const nklut::Rgb got = nklut::lookup(lut, static_cast<float>(cos_t));
      worst = std::max({worst, std::abs(got.r - exact[0]), std::abs(got.g - exact[1]), std::abs(got.b - exact[2])});
    }
    EXPECT_LT(worst, 1e-4) << e.name;
  }
}

// Normal incidence by hand: R(λ) = ((n − n0)² + k²)/((n + n0)² + k²) at every grid wavelength, integrated
// with the compile's own colorimetry (X = Σ R wx, then the RGB matrix).
Vec3 f0_by_hand(const Resampled& nk, const Colorimetry& c, double n0) {
  Vec3 xyz{0, 0, 0};
  for (size_t i = 0; i < nk.n.size(); ++i) {
    const double n = nk.n[i], k = nk.k[i], r = ((n - n0) * (n - n0) + k * k) / ((n + n0) * (n + n0) + k * k);
    xyz[0] += r * c.weights.x[i], xyz[1] += r * c.weights.y[i], xyz[2] += r * c.weights.z[i];
  }
  return mul(c.xyz_to_rgb, xyz);
}

TEST(Lut, EndpointsAreNormalIncidenceAndGrazing) {
  REQUIRE_DATA();
  const Compiled c = compile_one("nk/freesnell/au.nk", source_settings());
  const Vec3 hand = f0_by_hand(c.m.nk, c.c, 1.0);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(c.m.rgb.front()[ch], hand[ch], 1e-12);
    EXPECT_NEAR(c.m.rgb.back()[ch], 1.0, 1e-5);  // R → 1 at grazing, and white maps to white
  }
  // Gold: red well above blue at normal incidence.
  EXPECT_GT(c.m.f0[0], 0.95);
  EXPECT_LT(c.m.f0[2], 0.40);
}

TEST(Lut, ThetaParametrisationPlacesEntriesUniformlyInAngle) {
  EXPECT_DOUBLE_EQ(lut_cos_theta(AngleParam::theta, 0, 91), 1.0);
  EXPECT_NEAR(lut_cos_theta(AngleParam::theta, 60, 91), 0.5, 1e-15);
  EXPECT_EQ(lut_cos_theta(AngleParam::theta, 90, 91), 0.0);
  EXPECT_DOUBLE_EQ(lut_cos_theta(AngleParam::cos_theta, 256, 1025), 0.75);
  std::vector<float> ramp;
  for (int i = 0; i < 91; ++i) ramp.insert(ramp.end(), {float(i), 0, 0});
  CompileSettings s;
  s.angles = 91;
  s.param = AngleParam::theta;
  EXPECT_NEAR(nklut::lookup(as_lut(ramp, s), std::cos(45.5 * M_PI / 180)).r, 45.5, 1e-3);
  EXPECT_EQ(nklut::lookup(as_lut(ramp, s), std::nanf("")).r, 90.0f);  // NaN falls to grazing, never out of bounds
  EXPECT_EQ(nklut::lookup(as_lut(ramp, s), 2.0f).r, 0.0f);
}

TEST(Lut, ResultDoesNotDependOnThreadCount) {
  REQUIRE_DATA();
  const Compiled c = compile_one("nk/freesnell/cu.nk", source_settings());
  const auto one = compile_lut(c.media, c.c, AngleParam::cos_theta, 1024, 1);
  for (int threads : {2, 3, 8}) {
    const auto many = compile_lut(c.media, c.c, AngleParam::cos_theta, 1024, threads);
    EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(Vec3)), 0) << threads;
  }
}

double max_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[i][c] - b[i][c]));
  return d;
}

TEST(Lut, WavelengthStepAndInterpolationChoicesMoveGoldAsDocumented) {
  REQUIRE_DATA();
  CompileSettings s = source_settings();
  const auto base = compile_one("nk/freesnell/au.nk", s).m.rgb;
  s.grid.step_nm = 2;
  const double two = max_difference(base, compile_one("nk/freesnell/au.nk", s).m.rgb);
  EXPECT_LT(two, 1e-4);
  s.grid.step_nm = 5;
  const double five = max_difference(base, compile_one("nk/freesnell/au.nk", s).m.rgb);
  EXPECT_GT(five, two);
  EXPECT_LT(five, 2.5e-4);
  s.grid.step_nm = 1;
  s.interpolation = Interpolation::energy;
  const double energy = max_difference(base, compile_one("nk/freesnell/au.nk", s).m.rgb);
  EXPECT_GT(energy, 5e-4);
  EXPECT_LT(energy, 3.5e-3);
}

// Resampling by hand. Rows at 300, 500 and 900 nm; linear in photon energy means linear in 1/λ, so on
// [300, 500] u = (1/λ − 1/300)/(1/500 − 1/300) = 2.5 − 750/λ and on [500, 900] u = 2.25 − 1125/λ.
NkTable three_rows() {
  NkTable t;
  t.source = "three.nk";
  t.rows = {{300, 1, 2, {}, 3}, {500, 3, 2, {}, 4}, {900, 2, 5, {}, 5}};
  return t;
}

TEST(Resample, LinearInEnergyMatchesHandValues) {
  const WavelengthGrid g;  // 360-830 nm, 1 nm
  const Resampled r = resample(three_rows(), g, Interpolation::energy, Extrapolation::error);
  ASSERT_EQ(static_cast<int>(r.n.size()), g.size());
  auto at = [&](const std::vector<double>& v, int nm) { return v[nm - 360]; };
  EXPECT_NEAR(at(r.n, 360), 1 + 2 * (2.5 - 750.0 / 360), 1e-12);  // u = 0.41667: n = 1.8333
  EXPECT_NEAR(at(r.n, 375), 2.0, 1e-12);                          // u = 1/2
  EXPECT_NEAR(at(r.n, 450), 8.0 / 3, 1e-12);                      // u = 5/6
  EXPECT_NEAR(at(r.k, 450), 2.0, 1e-12);                          // k is flat on the first segment
  EXPECT_NEAR(at(r.n, 500), 3.0, 1e-12);                          // a row
  EXPECT_NEAR(at(r.n, 600), 2.625, 1e-12);                        // u = 3/8
  EXPECT_NEAR(at(r.k, 600), 3.125, 1e-12);
  EXPECT_NEAR(at(r.n, 750), 2.25, 1e-12);  // u = 3/4
  EXPECT_NEAR(at(r.k, 750), 4.25, 1e-12);
  EXPECT_EQ(r.clamped, 0);
  // Linear in wavelength, the same points: u = (λ − 300)/200 and (λ − 500)/400.
  const Resampled w = resample(three_rows(), g, Interpolation::wavelength, Extrapolation::error);
  EXPECT_NEAR(at(w.n, 375), 1.75, 1e-12);
  EXPECT_NEAR(at(w.n, 450), 2.5, 1e-12);
  EXPECT_NEAR(at(w.n, 600), 2.75, 1e-12);
  EXPECT_NEAR(at(w.k, 750), 3.875, 1e-12);
  // On a 5 nm grid the same hand values hold at the points it has.
  WavelengthGrid five;
  five.step_nm = 5;
  const Resampled r5 = resample(three_rows(), five, Interpolation::energy, Extrapolation::error);
  EXPECT_NEAR(r5.n[(375 - 360) / 5], 2.0, 1e-12);
  EXPECT_NEAR(r5.k[(750 - 360) / 5], 4.25, 1e-12);
}

TEST(Lut, UnderWaterMetalsReflectAsTheNormalIncidenceFormulaSays) {
  REQUIRE_DATA();
  CompileSettings s = source_settings();
  const Vec3 air = compile_one("nk/freesnell/ag.nk", s).m.f0;
  s.ambient_ior = 1.33;
  const Compiled water = compile_one("nk/freesnell/ag.nk", s);
  const Vec3 hand = f0_by_hand(water.m.nk, water.c, 1.33);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(water.m.f0[c], hand[c], 1e-12);
    EXPECT_NEAR(water.m.rgb.front()[c], hand[c], 1e-12);
    EXPECT_LT(water.m.f0[c], air[c] - 0.005);
  }
}

TEST(Lut, DatasetNotCoveringTheRangeIsAnErrorUnlessClampIsAsked) {
  REQUIRE_DATA();
  CompileSettings s = source_settings();
  try {
    compile_one("nk/freesnell/hdpe.nk", s);
    FAIL();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("hdpe.nk"), std::string::npos) << w;
    EXPECT_NE(w.find("covers 2500.00-"), std::string::npos) << w;
    EXPECT_NE(w.find("360-830 nm is needed"), std::string::npos) << w;
  }
  s.extrapolation = Extrapolation::clamp;
  const Compiled c = compile_one("nk/freesnell/hdpe.nk", s);
  EXPECT_EQ(c.m.nk.clamped, WavelengthGrid{}.size());
  EXPECT_NEAR(c.m.f0[1], fresnel_normal(1.8, 0.000160263), 1e-5);  // the first row's n, k everywhere
}

TEST(Lut, DielectricFromInsideShowsTotalInternalReflection) {
  REQUIRE_DATA();
  // Air (n = 1 everywhere, a synthetic table) seen from glass, n0 = 1.5: R = 1 beyond 41.8°.
  const test::ScratchDir dir("tir");
  test::write_file(dir, "air.nk", ";synthetic\n nm n k\n300 1 0\n900 1 0\n");
  CompileSettings s = source_settings();
  s.ambient_ior = 1.5;
  s.angles = 91;
  s.param = AngleParam::theta;
  Colorimetry c = load_colorimetry(s.cie_catalog, data_search_path(""), s.grid, s.illuminant, color_space(s.space));
  const MaterialLut m = compile_material({"air", "Air", "air.nk", "", {}}, dir / "air.nk", c, s);
  EXPECT_NEAR(m.rgb[0][1], 0.04, 1e-6);
  for (int deg = 42; deg <= 90; ++deg)
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(m.rgb[deg][ch], 1.0, 1e-5) << deg;
}

}  // namespace
}  // namespace nk
