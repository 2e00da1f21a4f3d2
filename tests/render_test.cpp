#include <gtest/gtest.h>

#include <cstring>

#include "bsdf.h"
#include "input_error.h"
#include "metals.h"
#include "microfacet.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"
#include "warp.h"

namespace nkr {
namespace {

const std::string kScenes = std::string(TESTS_DIR) + "/scenes/";

RenderSettings sized(int w, int h, int spp) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp;
  return rs;
}

Image render_file(const std::string& name, const RenderSettings& rs, bool spectral = false) {
  MetalLibrary metals = compiled_metals();
  if (spectral) enable_spectral_fresnel(metals, "");
  const Scene s = load_scene_file(kScenes + name, std::move(metals));
  RenderStats stats;
  return render(s, rs, stats);
}

Image render_file(const std::string& name, int w, int h, int spp, bool spectral = false) { return render_file(name, sized(w, h, spp), spectral); }

TEST(Render, WhiteFurnaceSphereOfAlbedoOneRendersOne) {
  const Image img = render_file("furnace.json", 32, 32, 4);
  for (float v : img.rgb) ASSERT_NEAR(v, 1.0f, 1e-5f);
}

TEST(Render, GreySphereInFurnaceRendersItsAlbedo) {
  // A convex sphere never sees itself: one bounce to the environment, L = albedo × 1.
  const Image img = render_file("furnace_half.json", 32, 32, 4);
  EXPECT_NEAR(img.at(16, 16).x, 0.5f, 1e-5f);  // on the sphere
  EXPECT_NEAR(img.at(0, 0).x, 1.0f, 1e-5f);    // the environment
}

TEST(Render, MirrorGoldSphereShowsTheLutFromNormalToGrazing) {
  const Image img = render_file("mirror_gold.json", 65, 65, 16);
  const nklut::Lut& gold = *nklut::find("gold");
  const nklut::Rgb f0 = nklut::lookup(gold, 1.0f);
  const V3 centre = img.at(32, 32);
  EXPECT_NEAR(centre.x, f0.r, 2e-4);
  EXPECT_NEAR(centre.y, f0.g, 2e-4);
  EXPECT_NEAR(centre.z, f0.b, 2e-4);
  // Towards the rim the blue channel climbs from gold's 0.31 to the grazing value 1.
  float rim_blue = 0;
  for (int x = 33; x < 65; ++x)
    if (img.at(x, 32).z < 0.999f) rim_blue = std::max(rim_blue, img.at(x, 32).z);  // the last pixel still on the sphere
  EXPECT_GT(rim_blue, 0.75f);
  EXPECT_GT(img.at(56, 32).z, img.at(48, 32).z);
  EXPECT_GT(img.at(48, 32).z, img.at(40, 32).z);
}

TEST(Render, SpectralFresnelMatchesTheLutInTheImage) {
  REQUIRE_DATA();
  const Image lut = render_file("mirror_gold.json", 33, 33, 4);
  const Image spectral = render_file("mirror_gold.json", 33, 33, 4, true);
  float worst = 0;
  for (size_t i = 0; i < lut.rgb.size(); ++i) worst = std::max(worst, std::abs(lut.rgb[i] - spectral.rgb[i]));
  EXPECT_LT(worst, 1e-4f);
  EXPECT_GT(worst, 0.0f);  // they are different code paths
}

TEST(Render, InsideAnEmittingSphereEveryBounceAddsUp) {
  // L = Le + a L  =>  L = Le / (1 − a) = 2: a test of the whole path, Russian roulette included.
  RenderSettings rs = sized(16, 16, 256);
  rs.integrator.max_depth = 200;
  const Image img = render_file("inside_emitter.json", rs);
  double mean = 0;
  for (float v : img.rgb) mean += v;
  mean /= img.rgb.size();
  EXPECT_NEAR(mean, 2.0, 0.01);
}

TEST(Render, SphereLightOverFloorMatchesTheClosedForm) {
  // Light sampling (uniform in the subtended cone) and BSDF sampling combined by MIS must give the floor
  // below the light its exact radiance, albedo · Le · (R/d)² = 0.5 · 32 · (0.5/2)² = 1.
  RenderSettings rs = sized(9, 9, 4096);
  rs.integrator.max_depth = 1;
  const Image img = render_file("sphere_light_over_floor.json", rs);
  EXPECT_NEAR(img.at(4, 4).x, 1.0f, 0.02f);
}

TEST(Render, TriangleMeshFromObj) {
  const Image img = render_file("mesh.json", 32, 32, 4);
  EXPECT_NEAR(img.at(16, 16).x, 0.25f, 1e-5f);
  EXPECT_NEAR(img.at(0, 0).x, 1.0f, 1e-5f);
}

TEST(Render, ImageDoesNotDependOnThreadCount) {
  const Scene s = default_scene(compiled_metals());
  RenderSettings rs;
  rs.width = 48, rs.height = 40, rs.spp = 3, rs.seed = 42;
  RenderStats stats;
  rs.threads = 1;
  const Image one = render(s, rs, stats);
  for (int t : {2, 3}) {
    rs.threads = t;
    const Image many = render(s, rs, stats);
    EXPECT_EQ(std::memcmp(one.rgb.data(), many.rgb.data(), one.rgb.size() * sizeof(float)), 0) << t << " threads";
  }
  rs.seed = 43;
  EXPECT_NE(std::memcmp(one.rgb.data(), render(s, rs, stats).rgb.data(), one.rgb.size() * sizeof(float)), 0);
}

TEST(Render, DegenerateScenesNeverProduceNanOrInf) {
  const Image img = render_file("degenerate.json", 40, 30, 16);
  double sum = 0;
  for (float v : img.rgb) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
  const Scene s = load_scene_file(kScenes + "degenerate.json", compiled_metals());
  EXPECT_EQ(s.lights.size(), 2u);  // the zero-area lamp is not a light
}

TEST(Render, DefaultSceneIsLitAndColoured) {
  const Scene s = default_scene(compiled_metals());
  RenderSettings rs;
  rs.width = 64, rs.height = 64, rs.spp = 16;
  RenderStats stats;
  const Image img = render(s, rs, stats);
  V3 left{}, right{};
  for (int y = 16; y < 48; ++y) left += img.at(2, y), right += img.at(61, y);
  EXPECT_GT(left.x, 2 * left.y);    // red wall
  EXPECT_GT(right.y, 1.5f * right.x);  // green wall
  float brightest = 0;
  for (float v : img.rgb) brightest = std::max(brightest, v);
  EXPECT_GT(brightest, 3.0f);  // the lamp, seen directly
}

// Light sampling: the density sample_light reports is the one light_pdf computes for that direction.
TEST(Lights, SampledDensityMatchesEvaluatedDensity) {
  const Scene s = load_scene_file(kScenes + "degenerate.json", compiled_metals());
  const V3 x{0.2f, 0.3f, -1.9f};
  Pcg32 rng(1, 2);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    LightSample ls;
    const float pick = rng.uniform();
    if (!sample_light(s, x, pick, {rng.uniform(), rng.uniform()}, ls)) continue;
    const int l = std::min(static_cast<int>(s.lights.size()) - 1, static_cast<int>(pick * s.lights.size()));
    EXPECT_NEAR(light_pdf(s, l, x, ls.wi, ls.dist) / ls.pdf, 1.0f, 1e-3f);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// The GGX sampler's weights average to the integral of f cos over the hemisphere, estimated independently
// by uniform sampling: sampling and evaluation describe the same BSDF.
TEST(Bsdf, RoughConductorSamplingAgreesWithEvaluation) {
  std::vector<float> ones(3 * 64, 1.0f);
  MetalLibrary lib;
  nklut::Lut white{};
  white.meta.name = "white", white.meta.size = 64, white.rgb = ones.data();
  lib.luts.push_back(white);
  Material m;
  m.type = MaterialType::conductor, m.metal = 0;
  // Directional albedo of single-scattering GGX with F = 1, computed independently (uniform sampling in
  // Python, 4e5 samples): α = 0.1 at θ = 0.3, 1.2 rad: 0.9921, 0.9521; α = 0.5: 0.6857, 0.7264.
  const float expected[2][2] = {{0.9921f, 0.9521f}, {0.6857f, 0.7264f}};
  for (int ai = 0; ai < 2; ++ai)
    for (int ti = 0; ti < 2; ++ti) {
      const float alpha = ai ? 0.5f : 0.1f, theta = ti ? 1.2f : 0.3f;
      m.roughness = alpha;
      const V3 wo{std::sin(theta), 0, std::cos(theta)};
      Pcg32 rng(3, 4);
      double by_sampling = 0, by_uniform = 0;
      const int n = 400000;
      for (int i = 0; i < n; ++i) {
        BsdfSample bs;
        if (sample_bsdf(m, lib, wo, true, {rng.uniform(), rng.uniform()}, rng.uniform(), bs)) by_sampling += bs.weight.x;
        const float z = rng.uniform(), phi = 2 * kPi * rng.uniform(), r = std::sqrt(1 - z * z);
        float pdf;
        by_uniform += eval_bsdf(m, lib, wo, {r * std::cos(phi), r * std::sin(phi), z}, pdf).x * 2 * kPi;
      }
      EXPECT_NEAR(by_sampling / n, by_uniform / n, 0.02) << alpha << " " << theta;
      EXPECT_LE(by_sampling / n, 1.0 + 1e-6);  // single scattering loses energy, never gains it
      EXPECT_NEAR(by_sampling / n, expected[ai][ti], 0.01) << alpha << " " << theta;
    }
}

TEST(Bsdf, DielectricFresnelHandDerived) {
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(std::cos(std::atan(1.5f)), 1.5f), 25.0f / 338.0f, 1e-5f);  // Brewster: Rp = 0
  EXPECT_EQ(fresnel_dielectric(0.5f, 1 / 1.5f), 1.0f);  // 60° inside glass: total internal reflection
}

TEST(Metals, ManifestAndExrGiveTheCompiledInLuts) {
  const MetalLibrary a = compiled_metals();
  const MetalLibrary b = load_manifest_metals(std::string(NKC_SOURCE_DIR) + "/generated/manifest.json");
  ASSERT_EQ(a.luts.size(), b.luts.size());
  for (size_t i = 0; i < a.luts.size(); ++i) {
    EXPECT_STREQ(a.luts[i].meta.name, b.luts[i].meta.name);
    EXPECT_STREQ(a.luts[i].meta.sha256, b.luts[i].meta.sha256);
    EXPECT_EQ(std::memcmp(a.luts[i].rgb, b.luts[i].rgb, sizeof(float) * 3 * a.luts[i].meta.size), 0) << a.luts[i].meta.name;
  }
}

// Each kind of bad scene file gets its own message naming the JSON path.
struct BadScene {
  const char* name;
  const char* json;
  const char* expect;
};
void PrintTo(const BadScene& b, std::ostream* os) { *os << b.name; }
class BadSceneFile : public testing::TestWithParam<BadScene> {};

TEST_P(BadSceneFile, GivesItsOwnError) {
  const auto dir = nk::test::scratch_dir(std::string("scene_") + GetParam().name);
  const std::string path = nk::test::write_file(dir, "s.json", GetParam().json);
  try {
    load_scene_file(path, compiled_metals());
    FAIL() << "accepted";
  } catch (const nk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().expect), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, BadSceneFile,
    testing::Values(
        BadScene{"syntax", "{\n  \"objects\": [\n    {\"type\": \"sphere\",, }\n  ]\n}\n", ":3: JSON syntax error"},
        BadScene{"unknown_metal", R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"metal": "unobtainium"}}]})",
                 "objects[0].material.metal: unknown metal 'unobtainium'; known metals: gold, silver, copper"},
        BadScene{"negative_radius", R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": -1, "material": {"type": "diffuse"}}]})",
                 "objects[0].radius: expected a positive radius"},
        BadScene{"missing_field", R"({"objects": [{"type": "quad", "corner": [0,0,0], "u": [1,0,0], "material": {"type": "diffuse"}}]})",
                 "objects[0].v: missing, expected [x, y, z]"},
        BadScene{"missing_material", R"({"objects": [{}, {"type": "sphere", "center": [0,0,0], "radius": 1}]})", "objects[0].material: missing"},
        BadScene{"unknown_field", R"({"objects": [{"type": "sphere", "centre": [0,0,0], "radius": 1, "material": {"type": "diffuse"}}]})",
                 "objects[0].centre: unknown field"},
        BadScene{"bad_vector", R"({"camera": {"position": [0, 1]}, "objects": []})", "camera.position: expected an array of three numbers"},
        BadScene{"undefined_material", R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "steel"}]})",
                 "objects[0].material: no material named 'steel'"},
        BadScene{"bad_type", R"({"objects": [{"type": "torus", "material": {"type": "diffuse"}}]})", "objects[0].type: expected \"sphere\", \"quad\" or \"mesh\""},
        BadScene{"bad_obj", R"({"objects": [{"type": "mesh", "file": "nothere.obj", "material": {"type": "diffuse"}}]})", "nothere.obj: cannot open"}),
    [](const testing::TestParamInfo<BadScene>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace nkr
