// Rough conductors: energy conservation with the compiled Kulla-Conty tables, single scattering alone, the
// random walk, and rough gold's colour against the spectral walk (issue "Rough metals, exact").
#include <gtest/gtest.h>

#include <cmath>

#include "bsdf.h"
#include "ciede2000.h"
#include "ggx_albedo.h"
#include "metals.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

// A conductor with F = 1 at every angle, with the rough tables that F = 1 implies (E_F = E, F_avg = F_ms = 1).
struct WhiteMetal {
  std::vector<float> ones = std::vector<float>(3 * 64, 1.0f), e_f, f_ms;
  float f_avg[3] = {1, 1, 1};
  nklut::RoughLut rough{};
  MetalLibrary lib;
  WhiteMetal() {
    const nklut::GgxAlbedo& a = nklut::ggx_albedo;
    for (int i = 0; i < a.mu_count * a.r_count; ++i) e_f.insert(e_f.end(), 3, a.e[i]);
    f_ms.assign(3 * a.r_count, 1.0f);
    rough = {e_f.data(), f_avg, f_ms.data()};
    nklut::Lut white{};
    white.meta.name = "white", white.meta.size = 64, white.meta.color_space = "srgb", white.rgb = ones.data(),
    white.rough = &rough;
    lib.luts.push_back(white);
    lib.albedo = a;
  }
};

Material conductor(float r) {
  Material m;
  m.type = MaterialType::conductor, m.metal = 0, m.roughness = r * r;
  return m;
}

// The directional albedo by BSDF sampling: the mean of the sample weights.
Color albedo_by_sampling(const Material& m, const MetalLibrary& lib, float mu, int n, uint64_t seed = 7) {
  const V3 wo{std::sqrt(1 - mu * mu), 0, mu};
  Pcg32 rng(seed, 11);
  Color sum{};
  for (int i = 0; i < n; ++i) {
    BsdfSample bs;
    if (sample_bsdf(m, lib, wo, true, {rng.uniform(), rng.uniform()}, rng.uniform(), bs)) sum += bs.weight;
  }
  return sum / static_cast<float>(n);
}

TEST(RoughMetal, TablesConserveEnergyInAWhiteFurnace) {
  WhiteMetal w;
  for (float r : {0.1f, 0.25f, 0.5f, 0.75f, 1.0f})
    for (float mu : {1.0f, 0.7f, 0.4f, 0.2f})
      EXPECT_NEAR(albedo_by_sampling(conductor(r), w.lib, mu, 200000).r, 1.0f, 0.002f) << r << " " << mu;
}

TEST(RoughMetal, NoneIsSingleScatteringAlone) {
  WhiteMetal w;
  w.lib.multiscatter = Multiscatter::none;
  for (float r : {0.5f, 1.0f})
    for (float mu : {1.0f, 0.5f, 0.25f})
      EXPECT_NEAR(albedo_by_sampling(conductor(r), w.lib, mu, 200000).r, nk::ggx_albedo(mu, r), 0.003)
          << r << " " << mu;
  EXPECT_NEAR(albedo_by_sampling(conductor(1), w.lib, 1, 200000).r, 0.307f, 0.003f);  // the published figure
}

TEST(RoughMetal, SamplingAgreesWithEvaluationWithTheLobeOn) {
  WhiteMetal w;
  const Material m = conductor(0.7f);
  const V3 wo{0.6f, 0, 0.8f};
  Pcg32 rng(5, 6);
  double by_uniform = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const float z = rng.uniform(), phi = 2 * kPi * rng.uniform(), s = std::sqrt(1 - z * z);
    float pdf;
    by_uniform += eval_bsdf(m, w.lib, wo, {s * std::cos(phi), s * std::sin(phi), z}, pdf).r * 2 * kPi;
  }
  EXPECT_NEAR(by_uniform / n, 1.0, 0.01);  // eval alone integrates to 1: the lobe restores the lost energy
}

Image furnace(MetalLibrary lib, float r, int spp) {
  nk::test::ScratchDir dir("rough_furnace");
  const std::string scene = nk::test::write_file(dir, "s.json",
                                                 R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30},
    "environment": [1, 1, 1], "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
    "material": {"metal": "white", "roughness": )" + std::to_string(r * r) +
                                                     "}}]}");
  const Scene s = load_scene_file(scene, std::move(lib));
  RenderSettings rs;
  rs.width = rs.height = 24, rs.spp = spp, rs.integrator.max_depth = 1;
  RenderStats stats;
  return render(s, rs, stats);
}

// The sphere seen at every angle: the image's mean, and its worst pixel, are 1.
TEST(RoughMetal, FurnaceSphereRendersOneWithTablesAndWithTheWalk) {
  for (float r : {0.25f, 1.0f}) {
    WhiteMetal w;
    const Image tables = furnace(w.lib, r, 256);
    double mean = 0;
    for (float v : tables.rgb) mean += v;
    EXPECT_NEAR(mean / tables.rgb.size(), 1.0, 0.002) << r;
    w.lib.multiscatter = Multiscatter::random_walk;
    const Image walk = furnace(w.lib, r, 16);
    for (float v : walk.rgb) ASSERT_EQ(v, 1.0f) << r;  // every walk escapes, each with weight 1
    w.lib.multiscatter = Multiscatter::none;
    const Image none = furnace(w.lib, r, 256);
    double centre = 0;  // the central 4 × 4 pixels see the sphere within 3° of normal incidence
    for (int y = 10; y < 14; ++y)
      for (int x = 10; x < 14; ++x) centre += none.at(x, y).x / 16;
    EXPECT_NEAR(centre, nk::ggx_albedo(1, r), 0.01) << r;
  }
}

// Rough gold in a white furnace: the compiled tables against the spectral random walk (the model's truth).
// Kulla-Conty's lobe is an approximation of the walk: within ΔE00 1 up to r = 0.75; at r = 1 (59% of the
// light scattered more than once) it is 1.3 at normal incidence and 1.7 at 60° (measured, 40000 walks).
TEST(RoughMetal, GoldTablesAgreeWithTheSpectralWalk) {
  REQUIRE_DATA();
  MetalLibrary tables = compiled_metals();
  MetalLibrary walk = compiled_metals();
  enable_spectral_fresnel(walk, "");
  walk.multiscatter = Multiscatter::random_walk;
  const int gold = tables.find("gold");
  const nk::ColorSpace srgb = nk::color_space("srgb");
  for (float r : {0.25f, 0.5f, 0.75f, 1.0f})
    for (float mu : {1.0f, 0.5f}) {
      Material m = conductor(r);
      m.metal = gold;
      const Color a = albedo_by_sampling(m, tables, mu, 50000), b = albedo_by_sampling(m, walk, mu, 12000, 9);
      const double de = nk::delta_e_rgb({a.r, a.g, a.b}, {b.r, b.g, b.b}, srgb);
      EXPECT_LT(de, r < 1 ? 1.0 : 2.0) << "r " << r << " mu " << mu << ": tables " << a.r << " " << a.g << " " << a.b
                                       << ", walk " << b.r << " " << b.g << " " << b.b;
    }
}

}  // namespace
}  // namespace nkr
