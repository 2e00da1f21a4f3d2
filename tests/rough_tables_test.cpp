// nkc's rough-metal tables against computations written here: per-wavelength E_F, F_avg and F_ms.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "compile_catalog.h"
#include "data_path.h"
#include "ggx_albedo.h"
#include "rough_tables.h"
#include "test_support.h"

namespace nk {
namespace {

struct Gold {
  Recipe r;
  Colorimetry c;
  MaterialLut m;
  RoughTables rough;
  std::vector<FresnelMedium> media;
  AlbedoTables albedo;
  Gold()
      : r(recipe()),
        c(load_colorimetry(r.cie_catalog, data_search_path(""), r.grid, r.illuminant, color_space(r.space))) {
    m = compile_material({"gold", "Gold", "nk/freesnell/au.nk", "", {}}, test::data("nk/freesnell/au.nk"), c, r);
    media = media_on_grid(m.nk, r.ambient_ior);
    albedo = albedo_tables(r);
    rough = compile_rough(media, m.rgb, r, c, make_albedo_grid(r.rough_mu, r.rough_r), albedo);
  }
  static Recipe recipe() {
    Recipe r;
    r.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
    return r;
  }
  // The colour of a spectrum of reflectances, written out here rather than through spectral_rgb.
  Vec3 rgb_of(const std::vector<double>& reflectance) const {
    Vec3 xyz{0, 0, 0};
    for (size_t l = 0; l < reflectance.size(); ++l)
      xyz[0] += reflectance[l] * c.weights.x[l], xyz[1] += reflectance[l] * c.weights.y[l],
          xyz[2] += reflectance[l] * c.weights.z[l];
    return mul(c.xyz_to_rgb, xyz);
  }
};

// E_F is summed from the RGB LUT; per wavelength (Fresnel of each λ at each node, then the colour) it
// must agree up to the LUT's own interpolation error (1e-4).
TEST(RoughTables, GoldAlbedoFromTheLutEqualsThePerWavelengthIntegral) {
  REQUIRE_DATA();
  const Gold g;
  for (int i : {3, 16, 31})
    for (int j : {2, 15, 31}) {
      const double mu = j / 31.0, r = i / 31.0;
      const AlbedoQuadrature q = ggx_albedo_quadrature(mu, r);
      std::vector<double> per_l(g.media.size(), 0.0);
      for (size_t l = 0; l < g.media.size(); ++l)
        for (size_t n = 0; n < q.weight.size(); ++n) per_l[l] += q.weight[n] * g.media[l].reflectance(q.cos_h[n]);
      const Vec3 exact = g.rgb_of(per_l), table = g.rough.e_f[i * 32 + j];
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(table[c], exact[c], 2e-4) << "r " << r << " mu " << mu;
    }
}

TEST(RoughTables, TheMirrorRowIsTheLut) {
  REQUIRE_DATA();
  const Gold g;
  for (int j = 0; j < 32; ++j)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.e_f[j][c], lut_at(g.m.rgb, g.r.param, j / 31.0)[c], 1e-12);
}

// F_avg is linear in R: its colour equals the per-wavelength averages' colour. F_ms is not linear: the
// spectral value is the colour of per-wavelength F_ms, which differs from F_ms of the RGB F_avg.
TEST(RoughTables, FavgAndFmsPerWavelength) {
  REQUIRE_DATA();
  const Gold g;
  std::vector<double> f_avg(g.media.size());
  for (size_t l = 0; l < g.media.size(); ++l) {
    double s = 0;  // 2 ∫ R μ dμ by a 4000-point midpoint rule, independent of the library's Gauss-Legendre
    for (int k = 0; k < 4000; ++k) {
      const double mu = (k + 0.5) / 4000;
      s += 2 * g.media[l].reflectance(mu) * mu / 4000;
    }
    f_avg[l] = s;
  }
  const Vec3 favg_rgb = g.rgb_of(f_avg);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.f_avg[c], favg_rgb[c], 1e-6);
  const double e_avg = g.albedo.e_avg.back();  // r = 1
  EXPECT_NEAR(e_avg, 0.409, 0.002);
  std::vector<double> fms(f_avg.size());
  for (size_t l = 0; l < f_avg.size(); ++l) fms[l] = f_avg[l] * f_avg[l] * e_avg / (1 - f_avg[l] * (1 - e_avg));
  const Vec3 expected = g.rgb_of(fms);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.f_ms.back()[c], expected[c], 1e-6);
  // Gold's red F_ms from the RGB F_avg overshoots: engines' shortcut is visibly off (ΔE00 > 5 at r = 1).
  EXPECT_GT(g.rough.f_ms_de.back(), 5.0);
  EXPECT_NEAR(g.rough.f_ms_rgb.back()[0],
              g.rough.f_avg[0] * g.rough.f_avg[0] * e_avg / (1 - g.rough.f_avg[0] * (1 - e_avg)), 1e-12);
}

// Gauss-Legendre nodes and weights on [0, 1], written here (Newton on the Legendre recurrence, long double)
// apart from the library's cached rules.
std::vector<std::pair<double, double>> test_gauss_legendre(int n) {
  std::vector<std::pair<double, double>> rule;
  for (int i = 0; i < n; ++i) {
    long double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      long double p = 1, q = 0;
      for (int j = 0; j < n; ++j) {
        const long double next = ((2 * j + 1) * z * p - j * q) / (j + 1);
        q = p, p = next;
      }
      dp = n * (z * p - q) / (z * z - 1);
      z -= p / dp;
      if (std::fabs(static_cast<double>(p / dp)) < 1e-18) break;
    }
    rule.push_back({static_cast<double>(0.5L * (1 - z)), static_cast<double>(1 / ((1 - z * z) * dp * dp))});
  }
  return rule;
}

template <class F>
double test_average(const F& f, int n) {  // 2 ∫ f μ dμ
  double s = 0;
  for (const auto& [x, w] : test_gauss_legendre(n)) s += w * f(x) * x;
  return 2 * s;
}

// The sums nkc now forms without std::function, with cached rules and vectorised loops (issue #21), against the
// old ones computed here independently: F_avg and F_ms by a 200-node rule (F is smooth in μ: both rules are
// converged far below 1e-9), E_avg by the 64-node rule the tables are defined with, E and E_F by the direct sums.
TEST(RoughTables, FastSumsEqualTheOldValues) {
  REQUIRE_DATA();
  const Gold g;
  std::vector<double> f_avg(g.media.size());
  for (size_t l = 0; l < g.media.size(); ++l)
    f_avg[l] = test_average([&](double mu) { return g.media[l].reflectance(mu); }, 200);
  const Vec3 favg_rgb = g.rgb_of(f_avg);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.f_avg[c], favg_rgb[c], 1e-9);
  for (int i = 0; i < g.albedo.r_count; ++i) {
    const double r = i / 31.0;
    const double e_avg = test_average([r](double mu) { return ggx_albedo(mu, r); }, 64);
    EXPECT_NEAR(g.albedo.e_avg[i], e_avg, 1e-12) << r;
    std::vector<double> fms(f_avg.size());
    for (size_t l = 0; l < f_avg.size(); ++l) fms[l] = f_avg[l] * f_avg[l] * e_avg / (1 - f_avg[l] * (1 - e_avg));
    const Vec3 expected = g.rgb_of(fms);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.f_ms[i][c], expected[c], 1e-9) << r;
  }
  for (int i : {0, 1, 15, 31})
    for (int j : {0, 1, 16, 31}) {
      const AlbedoQuadrature q = ggx_albedo_quadrature(j / 31.0, i / 31.0);
      double e = 0;
      Vec3 e_f{0, 0, 0};
      for (size_t n = 0; n < q.weight.size(); ++n) {
        const Vec3 f = lut_at(g.m.rgb, g.r.param, q.cos_h[n]);
        e += q.weight[n];
        for (int c = 0; c < 3; ++c) e_f[c] += q.weight[n] * f[c];
      }
      EXPECT_EQ(g.albedo.e[i * 32 + j], e) << i << " " << j;  // the same sum in the same order: the same bits
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rough.e_f[i * 32 + j][c], e_f[c], 1e-12) << i << " " << j;
    }
}

// The albedo grid and E_avg's cells are built in parallel: every thread count gives the same bits.
TEST(RoughTables, AlbedoTablesDoNotDependOnThreads) {
  const AlbedoGrid one = make_albedo_grid(5, 4, 1), two = make_albedo_grid(5, 4, 2);
  ASSERT_EQ(one.cells.size(), two.cells.size());
  for (size_t c = 0; c < one.cells.size(); ++c) {
    EXPECT_EQ(one.cells[c].weight, two.cells[c].weight) << c;
    EXPECT_EQ(one.cells[c].cos_h, two.cells[c].cos_h) << c;
  }
  const AlbedoTables a = albedo_tables(one, 1), b = albedo_tables(two, 3);
  EXPECT_EQ(a.e, b.e);
  EXPECT_EQ(a.e_avg, b.e_avg);
}

// Bilinear interpolation of the shipped 32 × 32 tables, at random points against the exact values. Linear
// in μ cannot follow E's infinite slope at μ → 0 (lib/microfacet/README.md): 2e-3 holds from μ = 4/31 up.
TEST(RoughTables, BilinearWithinTwoThousandths) {
  REQUIRE_DATA();
  const Gold g;
  uint64_t state = 12345;
  auto next = [&] { return ((state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1p-53; };
  double worst = 0;
  for (int n = 0; n < 300; ++n) {
    const double mu = 4.0 / 31 + (1 - 4.0 / 31) * next(), r = next();
    const AlbedoQuadrature q = ggx_albedo_quadrature(mu, r);
    Vec3 exact{0, 0, 0};
    for (size_t k = 0; k < q.weight.size(); ++k) {
      const Vec3 f = lut_at(g.m.rgb, g.r.param, q.cos_h[k]);
      for (int c = 0; c < 3; ++c) exact[c] += q.weight[k] * f[c];
    }
    for (int c = 0; c < 3; ++c) {
      std::vector<double> channel;
      for (const Vec3& v : g.rough.e_f) channel.push_back(v[c]);
      worst = std::max(worst, std::abs(bilinear(channel, 32, 32, mu, r) - exact[c]));
    }
  }
  EXPECT_LT(worst, 2e-3);
}

}  // namespace
}  // namespace nk
