#include <gtest/gtest.h>

#include <cstring>

#include "bsdf.h"
#include "bvh.h"
#include "camera.h"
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

Image render_file(const std::string& name, int w, int h, int spp, bool spectral = false) {
  return render_file(name, sized(w, h, spp), spectral);
}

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

TEST(Render, GlassSphereInFurnaceRendersOne) {
  // Every path into the sphere leaves it again (a sphere has no total internal reflection for light that
  // entered it), weighted 1/1.5² on the way in and 1.5² on the way out: exactly 1 once no path is cut short
  // (no Russian roulette, depth enough for the rim's many internal reflections).
  RenderSettings rs = sized(32, 32, 8);
  rs.integrator.max_depth = 200, rs.integrator.rr_depth = 1000;
  const Image img = render_file("furnace_glass.json", rs);
  for (size_t i = 0; i < img.rgb.size(); ++i) ASSERT_NEAR(img.rgb[i], 1.0f, 1e-5f) << "pixel " << i / 3;
}

TEST(Bsdf, SmoothDielectricRefractsBySnellAndScalesRadiance) {
  MetalLibrary lib;
  Material glass;
  glass.type = MaterialType::dielectric, glass.ior = 1.5f;
  const float theta = 50 * kPi / 180;
  const V3 wo{std::sin(theta), 0, std::cos(theta)};
  const float f = fresnel_dielectric(std::cos(theta), 1.5f);
  BsdfSample bs;
  // u1 below F: the mirror direction, weight 1.
  ASSERT_TRUE(sample_bsdf(glass, lib, wo, true, {0.5f, 0.5f}, 0.5f * f, bs));
  EXPECT_NEAR(bs.wi.x, -wo.x, 1e-6f);
  EXPECT_NEAR(bs.wi.z, wo.z, 1e-6f);
  EXPECT_EQ(bs.weight.r, 1.0f);
  // u1 above F: refracted, sin θt = sin 50° / 1.5, on the other side; radiance × 1/1.5² going in.
  ASSERT_TRUE(sample_bsdf(glass, lib, wo, true, {0.5f, 0.5f}, 0.5f * (1 + f), bs));
  const float sin_t = std::sin(theta) / 1.5f;
  EXPECT_NEAR(bs.wi.x, -sin_t, 1e-6f);
  EXPECT_NEAR(bs.wi.y, 0.0f, 1e-6f);
  EXPECT_NEAR(bs.wi.z, -std::sqrt(1 - sin_t * sin_t), 1e-6f);
  EXPECT_NEAR(bs.weight.r, 1 / 2.25f, 1e-6f);
  EXPECT_TRUE(bs.specular);
  // Coming out along the reversed refracted direction: back to 50°, radiance × 1.5².
  const V3 inside{sin_t, 0, std::sqrt(1 - sin_t * sin_t)};
  ASSERT_TRUE(sample_bsdf(glass, lib, inside, false, {0.5f, 0.5f}, 0.999f, bs));
  EXPECT_NEAR(bs.wi.x, -std::sin(theta), 1e-5f);
  EXPECT_NEAR(bs.wi.z, -std::cos(theta), 1e-5f);
  EXPECT_NEAR(bs.weight.r, 2.25f, 1e-5f);
  // Inside, beyond the critical angle asin(1/1.5) = 41.8°: always reflected.
  const V3 steep{std::sin(60 * kPi / 180), 0, std::cos(60 * kPi / 180)};
  ASSERT_TRUE(sample_bsdf(glass, lib, steep, false, {0.5f, 0.5f}, 0.999f, bs));
  EXPECT_NEAR(bs.wi.z, steep.z, 1e-6f);
  EXPECT_EQ(bs.weight.r, 1.0f);
}

// The thin lens: every ray through one image point meets the others on the plane at the focus distance,
// where the pinhole ray through that point goes; nearer, they spread over the lens radius × (1 − z/focus).
TEST(Camera, ThinLensFocusesOnThePlaneAtTheFocusDistance) {
  Camera pinhole;
  pinhole.position = {0.3f, 1.2f, 5}, pinhole.look_at = {0, 1, 0}, pinhole.vfov_deg = 35;
  Camera lens = pinhole;
  lens.aperture = 0.25f, lens.focus_distance = 3;
  const V3 w = normalize(pinhole.position - pinhole.look_at);  // the camera looks along −w
  auto at_depth = [&](const Ray& r, float z) {  // where the ray crosses the plane z in front of the camera
    const float t = (z - dot(r.o - pinhole.position, -w)) / dot(r.d, -w);
    return r.o + t * r.d;
  };
  for (const P2 image : {P2{0.5f, 0.5f}, P2{0.1f, 0.8f}, P2{0.93f, 0.2f}}) {
    const V3 sharp = at_depth(pinhole.ray(image.x, image.y, 1.5f, {0.5f, 0.5f}), 3);
    const V3 chief = at_depth(pinhole.ray(image.x, image.y, 1.5f, {0.5f, 0.5f}), 1.5f);
    float widest = 0;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        const Ray r = lens.ray(image.x, image.y, 1.5f, {(i + 0.5f) / 8, (j + 0.5f) / 8});
        EXPECT_NEAR(dot(r.o - pinhole.position, w), 0.0f, 1e-5f);  // on the lens plane
        EXPECT_LE(length(r.o - pinhole.position), 0.25f + 1e-5f);  // within the lens radius
        EXPECT_LT(length(at_depth(r, 3) - sharp), 1e-4f) << image.x << " " << image.y;
        widest = std::max(widest, length(at_depth(r, 1.5f) - chief));
      }
    EXPECT_LE(widest, 0.25f * (1 - 1.5f / 3) + 1e-4f);
    EXPECT_GT(widest, 0.8f * 0.25f * (1 - 1.5f / 3));  // the 8 × 8 lens samples reach near the rim
  }
  // Focus distance 0: the plane through look_at, and the image centre is look_at itself.
  lens.focus_distance = 0;
  for (const P2 u : {P2{0.1f, 0.9f}, P2{0.7f, 0.3f}})
    EXPECT_LT(
        length(at_depth(lens.ray(0.5f, 0.5f, 1.5f, u), length(pinhole.position - pinhole.look_at)) - pinhole.look_at),
        1e-4f);
}

// The BVH finds what testing every triangle finds: the same triangle at the same distance, or nothing.
TEST(Bvh, AgreesWithBruteForceOnRandomRays) {
  Pcg32 rng(11, 3);
  auto in_box = [&] { return V3{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1}; };
  std::vector<Triangle> soup;
  for (int i = 0; i < 600; ++i) {
    const V3 a = in_box(), size{0.3f * rng.uniform(), 0.3f * rng.uniform(), 0.3f * rng.uniform()};
    soup.push_back({a, a + V3{size.x, 0, size.z}, a + V3{0, size.y, -size.z}, i});  // material = its index
  }
  const Bvh bvh(soup);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    // Rays from outside the soup towards it, from inside it, and axis-parallel ones (1/d infinite).
    V3 o = i % 4 == 0 ? in_box() : 3.0f * normalize(in_box());
    V3 d = normalize(in_box() - o);
    if (i % 5 == 0) {
      d = i % 3 == 0 ? V3{0, 0, 1} : i % 3 == 1 ? V3{0, -1, 0} : V3{1, 0, 0};
      o = in_box() - 2.0f * d;
    }
    Hit brute, tree;
    bool brute_hit = false;
    for (const Triangle& t : soup) brute_hit |= t.intersect({o, d}, brute_hit ? brute.t : 1e30f, brute);
    ASSERT_EQ(bvh.intersect({o, d}, 1e30f, tree), brute_hit) << "ray " << i;
    if (!brute_hit) continue;
    ++hits;
    EXPECT_EQ(tree.material, brute.material) << "ray " << i;
    EXPECT_EQ(tree.t, brute.t) << "ray " << i;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_LT(hits, 3900);  // and misses too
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
  EXPECT_EQ(s.lights.size(), 2u);  // the lamp quad and the lamp sphere (a zero-area quad is now refused)
}

TEST(Render, DefaultSceneIsLitAndColoured) {
  const Scene s = default_scene(compiled_metals());
  RenderSettings rs;
  rs.width = 64, rs.height = 64, rs.spp = 16;
  RenderStats stats;
  const Image img = render(s, rs, stats);
  V3 left{}, right{};
  for (int y = 16; y < 48; ++y) left += img.at(2, y), right += img.at(61, y);
  EXPECT_GT(left.x, 2 * left.y);       // red wall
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
        if (sample_bsdf(m, lib, wo, true, {rng.uniform(), rng.uniform()}, rng.uniform(), bs))
          by_sampling += bs.weight.r;
        const float z = rng.uniform(), phi = 2 * kPi * rng.uniform(), r = std::sqrt(1 - z * z);
        float pdf;
        by_uniform += eval_bsdf(m, lib, wo, {r * std::cos(phi), r * std::sin(phi), z}, pdf).r * 2 * kPi;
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
    EXPECT_EQ(std::memcmp(a.luts[i].rgb, b.luts[i].rgb, sizeof(float) * 3 * a.luts[i].meta.size), 0)
        << a.luts[i].meta.name;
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
  const nk::test::ScratchDir dir(std::string("scene_") + GetParam().name);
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
        BadScene{
            "unknown_metal",
            R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"metal": "unobtainium"}}]})",
            "objects[0].material.metal: unknown metal 'unobtainium'; known metals: gold, silver, copper"},
        BadScene{
            "negative_radius",
            R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": -1, "material": {"type": "diffuse"}}]})",
            "objects[0].radius: expected a positive radius"},
        BadScene{"missing_field",
                 R"({"objects": [{"type": "quad", "corner": [0,0,0], "u": [1,0,0], "material": {"type": "diffuse"}}]})",
                 "objects[0].v: missing, expected [x, y, z]"},
        BadScene{"missing_material", R"({"objects": [{}, {"type": "sphere", "center": [0,0,0], "radius": 1}]})",
                 "objects[0].material: missing"},
        BadScene{
            "unknown_field",
            R"({"objects": [{"type": "sphere", "centre": [0,0,0], "radius": 1, "material": {"type": "diffuse"}}]})",
            "objects[0].centre: unknown field"},
        BadScene{"bad_vector", R"({"camera": {"position": [0, 1]}, "objects": []})",
                 "camera.position: expected an array of three numbers"},
        BadScene{"undefined_material",
                 R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "steel"}]})",
                 "objects[0].material: no material named 'steel'"},
        BadScene{"bad_type", R"({"objects": [{"type": "cone", "material": {"type": "diffuse"}}]})",
                 "objects[0].type: expected \"sphere\", \"quad\", \"mesh\", \"torus\" or \"coin\""},
        BadScene{"bad_obj",
                 R"({"objects": [{"type": "mesh", "file": "nothere.obj", "material": {"type": "diffuse"}}]})",
                 "nothere.obj: cannot open"}),
    [](const testing::TestParamInfo<BadScene>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace nkr
