// nkc rgb-cost (tools/reports/rgb_cost.h): the RGB product of exact one-bounce colours against the exact
// n-bounce colour, checked against closed forms and an independent integration.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "ciede2000.h"
#include "dataset.h"
#include "lut.h"
#include "numbers.h"
#include "rgb_cost.h"
#include "test_support.h"

namespace nk {
namespace {

Colorimetry d65(const std::string& space) {
  return load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), WavelengthGrid{},
                          "D65", color_space(space));
}

Resampled gold_nk() {
  return resample(load_dataset(test::data("nk/freesnell/au.nk")), WavelengthGrid{}, Interpolation::wavelength,
                  Extrapolation::error);
}

// R(λ) of gold at `deg` through the library's media (what the tool integrates).
std::vector<double> gold_spectrum(double deg) {
  std::vector<double> r;
  for (const FresnelMedium& m : media_on_grid(gold_nk(), 1.0)) r.push_back(m.reflectance(std::cos(deg * kPi / 180)));
  return r;
}

TEST(RgbCost, OneBounceProductIsTheLutValue) {
  REQUIRE_DATA();
  for (const char* space : {"srgb", "rec2020", "acescg"}) {
    const Colorimetry c = d65(space);
    const auto cases =
        bounce_cases("gold", {0, 45, 80}, {gold_spectrum(0), gold_spectrum(45), gold_spectrum(80)}, c.weights, 3);
    const std::vector<FresnelMedium> media = media_on_grid(gold_nk(), 1.0);
    for (const BounceCase& b : cases) {
      const ProductCost p = product_cost(b, 1, c);
      EXPECT_EQ(p.de00, 0) << space << " " << b.angle_deg;
      const Vec3 lut = spectral_rgb(media, c, std::cos(b.angle_deg * kPi / 180));  // the compiler's own integral
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_EQ(p.product[ch], p.exact[ch]);
        EXPECT_NEAR(p.exact[ch], lut[ch], 1e-12) << space << " " << b.angle_deg;
      }
      EXPECT_GT(product_cost(b, 2, c).de00, 0.1) << space << " " << b.angle_deg;  // gold's product is not exact
    }
  }
}

TEST(RgbCost, FlatReflectorIsExactAtEveryBounce) {
  REQUIRE_DATA();
  const double albedo = 0.7;
  for (const char* space : {"srgb", "rec2020", "acescg"}) {
    const Colorimetry c = d65(space);
    const auto cases = bounce_cases("flat", {0}, {std::vector<double>(c.weights.x.size(), albedo)}, c.weights, 4);
    for (int n = 1; n <= 4; ++n) {
      const ProductCost p = product_cost(cases[0], n, c);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(p.exact[ch], std::pow(albedo, n), 1e-6) << space << " n=" << n;  // c^n white
        EXPECT_NEAR(p.product[ch], std::pow(albedo, n), 1e-6) << space << " n=" << n;
      }
      EXPECT_LT(p.de00, 1e-4) << space << " n=" << n;
    }
  }
}

// Gold at 45°, two bounces, linear sRGB: Fresnel from n + ik by the complex-amplitude formulas (Born & Wolf
// §1.5.2 with a complex index), integrated against the CIE tables directly.
TEST(RgbCost, Gold45DegreesTwoBouncesMatchesAnIndependentIntegration) {
  REQUIRE_DATA();
  const Colorimetry c = d65("srgb");
  const Resampled nk = gold_nk();
  const double ci = std::cos(kPi / 4), si = std::sin(kPi / 4);
  Vec3 xyz1{0, 0, 0}, xyz2{0, 0, 0};
  double norm = 0;
  for (size_t l = 0; l < nk.n.size(); ++l) {
    const std::complex<double> eta(nk.n[l], nk.k[l]);
    const std::complex<double> ct = std::sqrt(1.0 - si * si / (eta * eta));  // cos of the refracted angle
    const double rs = std::norm((ci - eta * ct) / (ci + eta * ct)), rp = std::norm((eta * ci - ct) / (eta * ci + ct));
    const double r = (rs + rp) / 2, s = c.illuminant.s[l];
    const double cmf[3] = {c.observer.x[l], c.observer.y[l], c.observer.z[l]};
    for (int k = 0; k < 3; ++k) xyz1[k] += s * cmf[k] * r, xyz2[k] += s * cmf[k] * r * r;
    norm += s * c.observer.y[l];
  }
  Vec3 product = mul(c.xyz_to_rgb, Vec3{xyz1[0] / norm, xyz1[1] / norm, xyz1[2] / norm});
  for (double& v : product) v *= v;
  const Vec3 exact = mul(c.xyz_to_rgb, Vec3{xyz2[0] / norm, xyz2[1] / norm, xyz2[2] / norm});
  const double independent = delta_e_rgb(product, exact, c.space);
  const auto cases = bounce_cases("gold", {45}, {gold_spectrum(45)}, c.weights, 2);
  const double tool = product_cost(cases[0], 2, c).de00;
  EXPECT_NEAR(tool, independent, 0.1);
  EXPECT_NEAR(tool, 3.1, 0.05);  // issue #23's figure, computed from the same au.nk
}

TEST(RgbCost, OptimisedPrimariesAreAValidSpaceNoWorseThanTheirStarts) {
  REQUIRE_DATA();
  const Colorimetry c = d65("srgb");
  std::vector<std::vector<double>> spectra;
  const std::vector<double> angles{0, 30, 60, 85};
  for (double a : angles) spectra.push_back(gold_spectrum(a));
  const auto cases = bounce_cases("gold", angles, spectra, c.weights, 4);
  const PrimaryFit fit = optimise_primaries(cases, c.observer, c.illuminant, c.space.white, PrimaryNorm::mean, 600);
  EXPECT_LE(fit.evaluations, 600 + 3 * 10);      // a Nelder-Mead step (at most 8 evaluations) may end past the budget
  for (const char* start : {"srgb", "rec2020"})  // D65 starts (ACEScg's own white differs)
    EXPECT_LT(fit.mean, summarise_cost(cases, d65(start)).mean_2_to_4) << start;
  const Colorimetry opt = make_colorimetry(c.observer, c.illuminant, fit.space);
  EXPECT_NEAR(summarise_cost(cases, opt).mean_2_to_4, fit.mean, 1e-12);
  // A valid space: RGB (1, 1, 1) is its white, its matrix inverts, the perfect reflector is (1, 1, 1).
  const Vec3 w = mul(rgb_to_xyz(fit.space), Vec3{1, 1, 1}), want = xyz_from_chromaticity(fit.space.white);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k], want[k], 1e-12);
  const Vec3 back = mul(inverse(rgb_to_xyz(fit.space)), mul(rgb_to_xyz(fit.space), Vec3{0.2, 0.5, 0.8}));
  const Vec3 v{0.2, 0.5, 0.8};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], v[k], 1e-12);
  for (double v : mul(opt.xyz_to_rgb, opt.white_xyz)) EXPECT_NEAR(v, 1.0, 1e-9);
}

TEST(RgbCost, CommandWritesTheTableAndThePlot) {
  REQUIRE_DATA();
  test::ScratchDir dir("rgb_cost");
  const std::string out = dir.path + "/out";
  std::string log;
  ASSERT_EQ(test::run_capturing(std::string(NKC_EXE) + " rgb-cost --angle-step 45 --evaluations 0 --out " + out,
                                dir.path, log),
            0)
      << log;
  const std::string csv = test::read_file(out + "/rgb_cost.csv");
  EXPECT_NE(csv.find("\nsrgb,gold,45,2,"), std::string::npos);
  EXPECT_NE(log.find("| gold | 3.1 / 7.4 / 11.8 | 1.0 / 2.5 / 4.3 | 0.7 / 1.8 / 3.0 |"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::file_size(out + "/rgb_cost.png") > 1000);
}

}  // namespace
}  // namespace nk
