#include <gtest/gtest.h>

#include "catalog.h"
#include "test_support.h"

namespace nk {
namespace {

Colorimetry colorimetry(const std::string& illuminant, const std::string& space, double step = 1) {
  WavelengthGrid g;
  g.step_nm = step;
  return load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), g, illuminant,
                          color_space(space));
}

Vec3 reflector_rgb(const Colorimetry& c, double albedo) {
  return mul(c.xyz_to_rgb, Vec3{albedo * c.white_xyz[0], albedo * c.white_xyz[1], albedo * c.white_xyz[2]});
}

TEST(Colorimetry, PerfectReflectorIsWhiteForEveryIlluminantAndSpace) {
  REQUIRE_DATA();
  for (const char* ill : {"D65", "E", "A"})
    for (const char* space : {"srgb", "rec2020", "acescg"}) {
      const Vec3 rgb = reflector_rgb(colorimetry(ill, space), 1.0);
      for (double v : rgb) EXPECT_NEAR(v, 1.0, 1e-5) << ill << " -> " << space;
    }
  const Vec3 grey = reflector_rgb(colorimetry("D65", "srgb"), 0.5);
  for (double v : grey) EXPECT_NEAR(v, 0.5, 1e-6);
}

TEST(Colorimetry, IntegratedWhitePointsMatchPublishedChromaticities) {
  REQUIRE_DATA();
  // D65 from the 1 nm tables: CIE 15:2004 gives x, y = 0.31272, 0.32903 (not sRGB's rounded 0.3127, 0.3290).
  const Chromaticity d65 = chromaticity(colorimetry("D65", "srgb").white_xyz);
  EXPECT_NEAR(d65.x, 0.31272, 2e-5);
  EXPECT_NEAR(d65.y, 0.32903, 2e-5);
  // Illuminant A: x, y = 0.44757, 0.40745 (CIE 15:2004 Table T.3).
  const Chromaticity a = chromaticity(colorimetry("A", "srgb").white_xyz);
  EXPECT_NEAR(a.x, 0.44757, 5e-5);
  EXPECT_NEAR(a.y, 0.40745, 5e-5);
  // Equal energy: the three matching functions have (nearly) equal integrals, x = y = 1/3.
  const Chromaticity e = chromaticity(colorimetry("E", "srgb").white_xyz);
  EXPECT_NEAR(e.x, 1.0 / 3, 1e-4);
  EXPECT_NEAR(e.y, 1.0 / 3, 1e-4);
}

// The white's tristimulus values on the 1, 2 and 5 nm grids, against CIE 15:2004's D65 white
// (x, y = 0.31272, 0.32903 from the 1 nm tables): X = x/y = 0.95043, Y = 1, Z = (1 − x − y)/y = 1.08881.
// The normalisation (Y = 1) is the convention; X and Z test the integral on the coarser grids too.
TEST(Colorimetry, D65WhiteMatchesCieOnTheOneTwoAndFiveNmGrids) {
  REQUIRE_DATA();
  const double x = 0.31272, y = 0.32903;
  for (double step : {1.0, 2.0, 5.0}) {
    const Vec3 w = colorimetry("D65", "srgb", step).white_xyz;
    const double tolerance = step == 1 ? 5e-5 : 2e-4;  // the 1 nm tables sampled every 2 or 5 nm
    EXPECT_NEAR(w[0], x / y, tolerance) << step << " nm";
    EXPECT_NEAR(w[1], 1.0, 1e-12) << step << " nm";
    EXPECT_NEAR(w[2], (1 - x - y) / y, tolerance) << step << " nm";
  }
}

TEST(Colorimetry, CieAIsPlanckNormalisedAt560nm) {
  EXPECT_NEAR(cie_a(560), 100.0, 1e-12);
  // CIE 15:2004 Table T.1: S_A(300) = 0.930483, S_A(780) = 241.675
  EXPECT_NEAR(cie_a(300), 0.930483, 1e-5);
  EXPECT_NEAR(cie_a(780), 241.675, 1e-3);
}

TEST(ColorSpace, SrgbMatrixMatchesIec61966) {
  const Mat3 m = rgb_to_xyz(color_space("srgb"));
  const double expected[3][3] = {{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(m[i][j], expected[i][j], 1e-4) << i << "," << j;
}

TEST(ColorSpace, AcescgMatrixMatchesAcesSpec) {
  // SMPTE ST 2065-1 / ACES TB-2014-004: AP1 → XYZ first row 0.6624542, 0.1340042, 0.1561877
  const Mat3 m = rgb_to_xyz(color_space("acescg"));
  EXPECT_NEAR(m[0][0], 0.6624542, 1e-6);
  EXPECT_NEAR(m[0][1], 0.1340042, 1e-6);
  EXPECT_NEAR(m[0][2], 0.1561877, 1e-6);
}

TEST(ColorSpace, BradfordMapsSourceWhiteOntoDestinationWhite) {
  const Vec3 a = xyz_from_chromaticity({0.44757, 0.40745}), d = xyz_from_chromaticity({0.3127, 0.3290});
  const Vec3 out = mul(bradford(a, d), a);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], d[i], 1e-12);
  const Mat3 id = mul(inverse(rgb_to_xyz(color_space("rec2020"))), rgb_to_xyz(color_space("rec2020")));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(id[i][j], i == j, 1e-12);
}

TEST(ColorSpace, UnknownNameListsTheKnownOnes) {
  try {
    color_space("adobe");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("srgb, rec2020 or acescg"), std::string::npos);
  }
}

}  // namespace
}  // namespace nk
