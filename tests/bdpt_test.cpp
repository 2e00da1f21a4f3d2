#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <stdexcept>

#include "bdpt.h"
#include "camera.h"
#include "image_stats.h"
#include "renderer.h"
#include "sampler.h"
#include "scene_file.h"

namespace nkr {
namespace {

using test::pixel_variance;
using test::region_mean;

const std::string kScenes = std::string(TESTS_DIR) + "/scenes/";

RenderSettings settings(int w, int h, int spp, const std::string& integrator, uint64_t seed = 1) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp, rs.seed = seed, rs.threads = 2;
  rs.integrator.name = integrator;
  return rs;
}
RenderSettings settings(int w, int h, int spp, bool bdpt, uint64_t seed = 1) {
  return settings(w, h, spp, std::string(bdpt ? "bdpt" : "path"), seed);
}

Image render_scene(const Scene& s, const RenderSettings& rs) {
  RenderStats stats;
  return render(s, rs, stats);
}

TEST(Camera, RasterInvertsRayForPinholeAndThinLens) {
  for (float aperture : {0.0f, 0.2f}) {
    Camera cam;
    cam.position = {0.3f, 1.2f, 4}, cam.look_at = {-0.1f, 0.9f, 0}, cam.vfov_deg = 35, cam.aperture = aperture,
    cam.focus_distance = 3;
    const float aspect = 1.5f;
    for (P2 s : {P2{0.5f, 0.5f}, P2{0.1f, 0.8f}, P2{0.93f, 0.07f}}) {
      const P2 u{0.3f, 0.7f};
      const Ray r = cam.ray(s.x, s.y, aspect, u);
      EXPECT_NEAR(length(r.o - cam.lens_point(u)), 0, 1e-5);  // the same lens point
      P2 back;
      ASSERT_TRUE(cam.raster(r.o, r.o + 7.0f * r.d, aspect, back));
      EXPECT_NEAR(back.x, s.x, 1e-4);
      EXPECT_NEAR(back.y, s.y, 1e-4);
    }
  }
}

TEST(Camera, ImportanceIntegratesToOneOverTheImage) {
  // ∫ We cos θ dω over the image's directions = 1 for a pinhole (pbrt-v3 §16.1.1's normalisation); the
  // directions ray() makes for uniform image points have density pdf_dir, so E[We cos θ / pdf_dir] = 1.
  Camera cam;
  const float aspect = 2;
  double sum = 0;
  const int n = 64;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Ray r = cam.ray((i + 0.5f) / n, (j + 0.5f) / n, aspect, {0.5f, 0.5f});
      const float c = -dot(r.d, normalize(cam.position - cam.look_at));
      sum += cam.importance(r.d, aspect) * c / cam.pdf_dir(r.d, aspect);
    }
  EXPECT_NEAR(sum / (n * n), 1.0, 1e-4);
  // And the density is a density: ∫ pdf_dir dω = 1, by a midpoint sum over the image plane at unit distance,
  // dω = cos³θ dA / 1 (A = 4 h² aspect).
  const float h = std::tan(cam.vfov_deg * kPi / 360);
  double integral = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = (2 * (i + 0.5f) / n - 1) * h * aspect, y = (2 * (j + 0.5f) / n - 1) * h;
      const float c = 1 / std::sqrt(1 + x * x + y * y);
      const float da = (2 * h * aspect / n) * (2 * h / n);
      integral += cam.pdf_dir(normalize(V3{x, y, -1}), aspect) * c * c * c * da;  // the default camera looks down −z
    }
  EXPECT_NEAR(integral, 1.0, 1e-4);
}

TEST(Bdpt, FurnaceOfEmittersRendersLeOverOneMinusAlbedo) {
  // Every surface emits 1 and reflects 0.5 diffusely: L = 1 / (1 − 0.5) = 2 everywhere (the sum over bounces
  // up to max_depth is 2 (1 − 0.5^(max_depth + 1))). All strategies contribute: every surface is a light.
  const Scene s = load_scene_file(kScenes + "bdpt_furnace.json", compiled_metals());
  RenderSettings rs = settings(24, 24, 48, true);
  rs.integrator.max_depth = 40;
  const Image img = render_scene(s, rs);
  EXPECT_NEAR(region_mean(img, 0, 0, 24, 24), 2.0, 0.02);
  for (float v : img.rgb) {
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_NEAR(v, 2.0f, 0.5f);
  }
}

TEST(Bdpt, GreySphereInUniformEnvironmentRendersItsAlbedo) {
  // No lights: only camera paths reach the uniform environment (s = 0, weight 1). A convex sphere of albedo
  // 0.5 sees only the environment: 0.5 exactly.
  const Scene s = load_scene_file(kScenes + "furnace_half.json", compiled_metals());
  const Image img = render_scene(s, settings(32, 32, 4, true));
  EXPECT_NEAR(img.at(16, 16).x, 0.5f, 1e-5f);
  EXPECT_NEAR(img.at(0, 0).x, 1.0f, 1e-5f);
}

TEST(Bdpt, SphereLightOverFloorGivesItsClosedForm) {
  // Below a sphere light (R = 0.5, Le = 32, 2 above a floor of albedo 0.5) the floor's radiance is
  // albedo · Le · (R/d)² = 1 (render_test's closed form). Here the light subpath starts uniformly on the
  // sphere while next-event estimation samples its cone: MIS must weigh s = 1 by the cone's density.
  const Scene s = load_scene_file(kScenes + "sphere_light_over_floor.json", compiled_metals());
  RenderSettings rs = settings(9, 9, 1024, true);
  rs.integrator.max_depth = 1;
  const Image img = render_scene(s, rs);
  EXPECT_NEAR(img.at(4, 4).x, 1.0f, 0.03f);
}

TEST(Bdpt, GlassSphereInFurnaceRendersOne) {
  // Camera paths only (no lights): 1/1.5² in, 1.5² out, exactly 1.
  const Scene s = load_scene_file(kScenes + "furnace_glass.json", compiled_metals());
  RenderSettings rs = settings(16, 16, 4, true);
  rs.integrator.max_depth = 200, rs.integrator.rr_depth = 1000;
  const Image img = render_scene(s, rs);
  for (size_t i = 0; i < img.rgb.size(); ++i) ASSERT_NEAR(img.rgb[i], 1.0f, 1e-5f) << "pixel " << i / 3;
}

TEST(Bdpt, ConvergesToThePathTracersImageOnTheBuiltInBox) {
  // Two renders of each integrator give each one's noise; the 8 × 8-pixel block means of BDPT and of the
  // path tracer must then agree within that noise (a systematic difference, a bias, would not average out).
  const Scene s = default_scene(compiled_metals());
  const int n = 32, b = 8;
  const Image p1 = render_scene(s, settings(n, n, 128, false, 1)), p2 = render_scene(s, settings(n, n, 128, false, 2));
  const Image q1 = render_scene(s, settings(n, n, 32, true, 3)), q2 = render_scene(s, settings(n, n, 32, true, 4));
  double chi2 = 0;
  int blocks = 0;
  for (int y = 0; y < n; y += b)
    for (int x = 0; x < n; x += b) {
      const double mp = (region_mean(p1, x, y, x + b, y + b) + region_mean(p2, x, y, x + b, y + b)) / 2;
      const double mq = (region_mean(q1, x, y, x + b, y + b) + region_mean(q2, x, y, x + b, y + b)) / 2;
      // Variance of a mean of two: (difference of the two)² / 4, per integrator.
      const double dp = region_mean(p1, x, y, x + b, y + b) - region_mean(p2, x, y, x + b, y + b);
      const double dq = region_mean(q1, x, y, x + b, y + b) - region_mean(q2, x, y, x + b, y + b);
      const double var = (dp * dp + dq * dq) / 4 + 1e-8;
      chi2 += (mp - mq) * (mp - mq) / var;
      ++blocks;
    }
  // Each term is ~χ²-ish with mean about 1 (its variance estimate has one degree of freedom per integrator,
  // so the tail is heavy); a bias of a few per cent gives hundreds.
  EXPECT_LT(chi2 / blocks, 4.0);
  // And the whole image's mean, within 4 σ of the two integrators' noise.
  const double dp = region_mean(p1, 0, 0, n, n) - region_mean(p2, 0, 0, n, n),
               dq = region_mean(q1, 0, 0, n, n) - region_mean(q2, 0, 0, n, n);
  const double mp = region_mean(p1, 0, 0, n, n) + region_mean(p2, 0, 0, n, n),
               mq = region_mean(q1, 0, 0, n, n) + region_mean(q2, 0, 0, n, n);
  EXPECT_LT(std::abs(mp - mq) / 2, 4 * std::sqrt((dp * dp + dq * dq) / 4)) << mp / 2 << " " << mq / 2;
}

// The block test of the built-in box, for any scene: 8 × 8 block means of BDPT and path tracing agree within
// the noise that four renders of each show (four, not two: with one degree of freedom per variance estimate
// the statistic's tail is too heavy to test).
// env_scene_fraction: how the map's light subpaths start (IntegratorSettings).
void expect_same_image(const Scene& s, int n, int spp_path, int spp_bdpt, const std::string& m = "bdpt",
                       float env_scene_fraction = IntegratorSettings{}.env_scene_fraction) {
  const int b = 8, k = 4;
  std::vector<Image> p, q;
  for (int i = 0; i < k; ++i) {
    p.push_back(render_scene(s, settings(n, n, spp_path, false, 1 + i)));
    RenderSettings rs = settings(n, n, spp_bdpt, m, 1 + k + i);
    rs.integrator.env_scene_fraction = env_scene_fraction;
    q.push_back(render_scene(s, rs));
  }
  EXPECT_LT(test::block_chi2(p, q, n, b), 4.0);
}

TEST(Bdpt, ConvergesToThePathTracerOnRoughAndScratchedMetals) {
  // The multiscatter compensation lobe (--multiscatter tables, on by default) matters on a very rough metal;
  // scratches make the shading normal differ from the geometric one, where light paths need the adjoint
  // correction. Platinum at α = 0.6 with the lobe, copper scratched.
  Scene s = default_scene(compiled_metals());
  ASSERT_EQ(s.metals.multiscatter, Multiscatter::tables);
  s.materials[s.spheres[1].material].roughness = 0.6f;
  s.materials[s.spheres[2].material].scratches = 40;
  expect_same_image(s, 32, 128, 32);
}

TEST(Bdpt, ConvergesToThePathTracerOnTheShippedScenes) {
  // The scenes without an environment file (metals_studio and rings_and_coins need out/env/studio.exr; the
  // environment-map test above covers them): coated films, the roughness wedge, scratched metals, smallpt.
  for (const char* name :
       {"coated_metals.json", "roughness_wedge.json", "scratched_metals.json", "smallpt_cornell.json"}) {
    SCOPED_TRACE(name);
    expect_same_image(load_scene_file(std::string(TESTS_DIR) + "/../scenes/" + name, compiled_metals()), 32, 64, 16);
  }
}

TEST(Bdpt, CausticConvergesWithFarLessVarianceThanPathTracing) {
  // The floor under the glass sphere sees the light only through the glass. Path tracing finds those paths
  // when a diffuse bounce happens to hit the 20 cm light through the sphere; BDPT traces them from the light
  // (light tracing, t = 1, which path+light keeps).
  for (const std::string m : {"bdpt", "path+light"}) {
    SCOPED_TRACE(m);
    const Scene s = load_scene_file(kScenes + "caustic.json", compiled_metals());
    const int w = 32, h = 32;
    const Image p1 = render_scene(s, settings(w, h, 64, false, 1)), p2 = render_scene(s, settings(w, h, 64, false, 2));
    const Image q1 = render_scene(s, settings(w, h, 16, m, 3)), q2 = render_scene(s, settings(w, h, 16, m, 4));
    // The caustic region: the floor below the sphere.
    const int x0 = 8, y0 = 16, x1 = 24, y1 = 27;
    const double var_path = pixel_variance(p1, p2, x0, y0, x1, y1) * 64,
                 var_bdpt = pixel_variance(q1, q2, x0, y0, x1, y1) * 16;  // per sample
    EXPECT_GT(var_path / var_bdpt, 20.0) << var_path << " " << var_bdpt;
    // Both estimate the same mean over the region, within the path tracer's noise (4 σ).
    const double mp = (region_mean(p1, x0, y0, x1, y1) + region_mean(p2, x0, y0, x1, y1)) / 2;
    const double mq = (region_mean(q1, x0, y0, x1, y1) + region_mean(q2, x0, y0, x1, y1)) / 2;
    const double dp = region_mean(p1, x0, y0, x1, y1) - region_mean(p2, x0, y0, x1, y1);
    const double dq = region_mean(q1, x0, y0, x1, y1) - region_mean(q2, x0, y0, x1, y1);
    EXPECT_GT(mq, 0.1);  // there is a caustic to speak of
    EXPECT_LT(std::abs(mp - mq), 4 * std::sqrt((dp * dp + dq * dq) / 4) + 1e-3) << mp << " " << mq;
  }
}

TEST(Bdpt, PathPlusLightUsesOnlyPathAndLightTracingAndConvergesToThePathTracer) {
  // Its MIS weights sum over its own strategies only, so dropping the others leaves it unbiased: the box with
  // rough and scratched metals, and the box under an environment map, against the path tracer.
  Scene s = default_scene(compiled_metals());
  s.materials[s.spheres[1].material].roughness = 0.6f;
  s.materials[s.spheres[2].material].scratches = 40;
  expect_same_image(s, 32, 128, 48, "path+light");
  auto sampler = make_sampler("random", 7);
  std::vector<Splat> splats;
  std::vector<StrategyRecord> record;
  const IntegratorSettings is;
  for (int i = 0; i < 256; ++i) {
    sampler->start(8, 8, i, 256);
    const P2 pixel = sampler->next2(), lens = sampler->next2();
    bdpt_radiance(s, s.camera.ray((8 + pixel.x) / 16, (8 + pixel.y) / 16, 1.0f, lens), *sampler, is, 16, 16, splats,
                  &record, Strategies::path_and_light);
  }
  std::set<std::pair<int, int>> seen;
  for (const StrategyRecord& r : record) {
    EXPECT_TRUE(r.s <= 1 || r.t == 1) << r.s << "," << r.t;
    seen.insert({std::min(r.s, 2), std::min(r.t, 2)});
  }
  EXPECT_TRUE(seen.count({0, 2}) && seen.count({1, 2}) && seen.count({2, 1}));  // all three kinds happen
}

TEST(Bdpt, EveryStrategyContributesFiniteValues) {
  const Scene s = default_scene(compiled_metals());
  auto sampler = make_sampler("random", 7);
  std::vector<Splat> splats;
  std::vector<StrategyRecord> record;
  const int w = 16, h = 16;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int i = 0; i < 4; ++i) {
        sampler->start(x, y, i, 4);
        const P2 pixel = sampler->next2(), lens = sampler->next2();
        const Ray ray = s.camera.ray((x + pixel.x) / w, (y + pixel.y) / h, 1.0f, lens);
        const Color l = bdpt_radiance(s, ray, *sampler, IntegratorSettings{}, w, h, splats, &record);
        ASSERT_TRUE(finite(l));
      }
  std::set<std::pair<int, int>> seen;
  for (const StrategyRecord& r : record) {
    ASSERT_TRUE(finite(r.l)) << r.s << "," << r.t;
    EXPECT_LE(r.s + r.t - 2, IntegratorSettings{}.max_depth);
    seen.insert({r.s, r.t});
  }
  for (const Splat& sp : splats) {
    ASSERT_TRUE(finite(sp.l));
    ASSERT_LT(sp.pixel, static_cast<uint32_t>(w * h));
  }
  // Each kind of strategy is there: s = 0, s = 1, t = 1, and an inner connection.
  for (auto st : {std::pair{0, 2}, std::pair{0, 3}, std::pair{1, 2}, std::pair{1, 3}, std::pair{2, 1}, std::pair{3, 1},
                  std::pair{2, 2}, std::pair{2, 3}})
    EXPECT_TRUE(seen.count(st)) << st.first << "," << st.second;
  EXPECT_FALSE(splats.empty());
}

TEST(Bdpt, ImageIsIdenticalWhateverTheThreadCount) {
  // Light tracing splats into other tiles' pixels: they are summed in tile order, so 1 and 3 threads agree
  // to the bit.
  const Scene s = default_scene(compiled_metals());
  RenderSettings rs = settings(40, 36, 4, true);
  rs.threads = 1;
  const Image a = render_scene(s, rs);
  rs.threads = 3;
  const Image b = render_scene(s, rs);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)), 0);
}

// A dim map with a bright band behind the camera (the image's left and right edges are +z), which lights
// the box through its open front and shows in its metals.
std::shared_ptr<EnvironmentMap> banded_map() {
  const int w = 16, h = 8;
  std::vector<float> rgb(w * h * 3, 0.2f);
  for (int y = 2; y <= 4; ++y)
    for (int x : {0, 1, 14, 15})
      for (int c = 0; c < 3; ++c) rgb[(y * w + x) * 3 + c] = 20;
  return std::make_shared<EnvironmentMap>(w, h, rgb);
}

void switch_off_lamps(Scene& s) {
  for (const Light& l : s.lights) s.materials[s.quads[l.shape].material].emission = {0, 0, 0};
  s.collect_lights();
}

TEST(Bdpt, ConvergesToThePathTracerUnderAnEnvironmentMap) {
  // Every strategy now finds the map: camera paths escaping (s = 0), next-event estimation (s = 1), and light
  // subpaths starting on it (s ≥ 2, t = 1), the lamp and the map chosen by power. BDPT and path+light must
  // agree with the path tracer, with the lamp and without, the map's subpaths from the whole scene's disk
  // (1) or half of them aimed at the three metal spheres (0.5).
  for (const std::string m : {"bdpt", "path+light"})
    for (const float fraction : {1.0f, 0.5f}) {
      SCOPED_TRACE(m + " " + std::to_string(fraction));
      Scene s = default_scene(compiled_metals());
      const Image without = render_scene(s, settings(32, 32, 32, m));
      s.environment_map = banded_map();
      expect_same_image(s, 32, 128, 32, m, fraction);
      // The map matters: it brightens the image by far more than the noise.
      const Image with = render_scene(s, settings(32, 32, 32, m));
      EXPECT_GT(region_mean(with, 0, 0, 32, 32), 1.5 * region_mean(without, 0, 0, 32, 32));
      switch_off_lamps(s);  // the map alone: every light subpath starts on it
      ASSERT_TRUE(s.lights.empty());
      expect_same_image(s, 32, 128, 32, m, fraction);
    }
}

// The MIS weights of every strategy that can make a path sum to 1. Paths come from camera subpaths that end
// on a light (an area light or the map), their densities recomputed from the vertices' positions (the walk's
// own are from offset ray origins, a few 1e-4 apart); for each split (s, t) of such a path, the light subpath
// is its end reversed, with the densities the light walk would have given it: swapped forward and reverse
// ones, the light's origin density at x0 and its emission density at x1.
double mis_sum(const PathContext& c, Vertex* cam, int n, std::vector<Vertex>& light) {
  for (int k = 1; k < n; ++k) cam[k].pdf_fwd = pdf(c, cam[k - 1], k >= 2 ? &cam[k - 2] : nullptr, cam[k]);
  for (int k = 0; k + 2 < n; ++k) cam[k].pdf_rev = pdf(c, cam[k + 1], &cam[k + 2], cam[k]);
  double sum = 0;
  for (int t = 1; t <= n; ++t) {
    const int s = n - t;
    if (s + t < 3 || (s == 1 && t == 1) || !c.uses(s, t)) continue;
    light.assign(std::max(s, 1), Vertex{});
    for (int k = 0; k < s; ++k) {
      light[k] = cam[n - 1 - k];
      std::swap(light[k].pdf_fwd, light[k].pdf_rev);
    }
    if (s > 0) {
      light[0].type = Vertex::kLight, light[0].ns = light[0].ng, light[0].pdf_fwd = pdf_light_origin(c, light[0]);
      if (s > 1) light[1].pdf_fwd = pdf_emit(c, light[0], light[1]);
    }
    // Strategies that cannot make this path (a delta vertex at the connection) have no weight to sum.
    if (s >= 1 && t >= 2 && cam[t - 1].delta) continue;
    if (s >= 2 && light[s - 1].delta) continue;
    const Vertex& sampled = s == 1 ? light[0] : cam[0];
    sum += mis_weight(c, light.data(), s, cam, t, sampled);
  }
  return sum;
}

TEST(Bdpt, MisWeightsOfAllStrategiesSumToOneWithAreaLightsAndAnEnvironmentMap) {
  Scene box = default_scene(compiled_metals());
  box.materials[box.spheres[1].material].roughness = 0.3f;  // a glossy metal besides the mirror-like gold
  box.environment_map = banded_map();
  Scene dark_box = box;
  switch_off_lamps(dark_box);
  Scene glass = load_scene_file(kScenes + "caustic.json", compiled_metals());  // delta vertices in the glass
  glass.environment_map = banded_map();
  // Light subpaths from the map on the whole scene's disk only (1), or aimed at the metals and the glass
  // (0.3): the emission density in the weights is then the mixture's, 0.3 / (π R²) + 0.7 / A per aim covering
  // the line.
  for (const float fraction : {1.0f, 0.3f})
  for (const Scene* s : {&box, &dark_box, &glass})
    for (Strategies strategies : {Strategies::all, Strategies::path_and_light}) {
      SCOPED_TRACE(fraction);
      IntegratorSettings is;
      is.env_scene_fraction = fraction;
      const PathContext c{*s, is, 1.0f, strategies};
      ASSERT_EQ(c.emitters.aims.size(), fraction < 1 ? (s == &glass ? 1u : 3u) : 0u);
      auto sampler = make_sampler("random", 11);
      std::vector<Vertex> cam(is.max_depth + 2), light;
      int area = 0, env = 0;
      for (int i = 0; i < 20000; ++i) {
        sampler->start(i % 16, i / 16 % 16, i, 20000);
        const Ray ray = s->camera.ray(sampler->next1(), sampler->next1(), 1.0f, sampler->next2());
        Color escaped;
        const int nc = camera_subpath(c, ray, *sampler, cam.data(), escaped);
        for (int n = 3; n <= nc; ++n) {
          const Vertex& end = cam[n - 1];
          if (!nonzero(end.le) || end.light < 0) continue;
          ASSERT_NEAR(mis_sum(c, cam.data(), n, light), 1.0, 1e-4)
              << "path of " << n << " vertices, env " << end.infinite;
          ++(end.infinite ? env : area);
        }
      }
      EXPECT_GT(env, 100);
      if (!s->lights.empty()) {
        EXPECT_GT(area, 10);
      }
    }
}

// A glass sphere over a small diffuse floor under a map: a dim sky and a small bright sun, nothing else.
Scene sun_caustic_scene() {
  Scene s;
  Material floor, glass;
  floor.albedo = {0.8f, 0.8f, 0.8f};
  glass.type = MaterialType::dielectric, glass.ior = 1.5f;
  s.materials = {floor, glass};
  s.quads.emplace_back(V3{-1.5f, 0, 1.5f}, V3{3, 0, 0}, V3{0, 0, -3}, 0);
  s.spheres.push_back({{0, 1, 0}, 0.5f, 1});
  s.camera.position = {0, 2.2f, 3.2f}, s.camera.look_at = {0, 0.3f, 0}, s.camera.vfov_deg = 28;
  const int w = 64, h = 32;
  std::vector<float> rgb(w * h * 3, 0.02f);
  for (int y = 4; y <= 5; ++y)  // θ ≈ 25° from the zenith, towards −z: the caustic falls towards the camera
    for (int x = 31; x <= 32; ++x)
      for (int c = 0; c < 3; ++c) rgb[(y * w + x) * 3 + c] = 200;
  s.environment_map = std::make_shared<EnvironmentMap>(w, h, rgb);
  s.collect_lights();
  return s;
}

TEST(Bdpt, CausticLitByTheMapAloneConvergesWithLessVarianceThanPathTracing) {
  // Next-event estimation from the floor under the sphere is blocked by the glass; path tracing finds the
  // sun through it only when a diffuse bounce happens to refract into the sun's two texels. BDPT's light
  // subpaths start on the map (the sun drawn by its importance) and reach the floor through the glass (then
  // light tracing, t = 1, which path+light keeps: here the two make the same image).
  const Scene s = sun_caustic_scene();
  const int w = 32, h = 32;
  for (const std::string m : {"bdpt", "path+light"}) {
    SCOPED_TRACE(m);
    const Image p1 = render_scene(s, settings(w, h, 64, false, 1)), p2 = render_scene(s, settings(w, h, 64, false, 2));
    const Image q1 = render_scene(s, settings(w, h, 64, m, 3)), q2 = render_scene(s, settings(w, h, 64, m, 4));
    const int x0 = 8, y0 = 20, x1 = 24, y1 = 32;  // the caustic: the floor in front of the sphere
    const double var_path = pixel_variance(p1, p2, x0, y0, x1, y1), var_bdpt = pixel_variance(q1, q2, x0, y0, x1, y1);
    EXPECT_GT(var_path / var_bdpt, 15.0) << var_path << " " << var_bdpt;  // measured: 45 (seeds 1-4)
    const double mp = (region_mean(p1, x0, y0, x1, y1) + region_mean(p2, x0, y0, x1, y1)) / 2;
    const double mq = (region_mean(q1, x0, y0, x1, y1) + region_mean(q2, x0, y0, x1, y1)) / 2;
    const double dp = region_mean(p1, x0, y0, x1, y1) - region_mean(p2, x0, y0, x1, y1);
    const double dq = region_mean(q1, x0, y0, x1, y1) - region_mean(q2, x0, y0, x1, y1);
    EXPECT_LT(std::abs(mp - mq), 4 * std::sqrt((dp * dp + dq * dq) / 4) + 1e-3) << mp << " " << mq;
  }
}

// A small rough silver sphere on a wide diffuse floor (8 × 8, the sphere's radius 0.5) under the sun map: the
// scene's bounding disk is 130 times the sphere's, so few light subpaths from it reach the metal.
Scene metal_under_sun_scene() {
  Scene s = sun_caustic_scene();
  s.metals = compiled_metals();
  Material& m = s.materials[s.spheres[0].material];
  m = Material{};
  m.type = MaterialType::conductor, m.metal = s.metals.find("silver"), m.roughness = 0.1f;
  s.quads[0] = Quad(V3{-4, 0, 4}, V3{8, 0, 0}, V3{0, 0, -8}, 0);
  s.collect_lights();
  return s;
}

TEST(Bdpt, EnvironmentEmissionDensityIsTheMixturesAndIntegratesToOne) {
  const Scene s = metal_under_sun_scene();
  ASSERT_GE(s.metals.find("silver"), 0);
  const EmitterChoice e = EmitterChoice::of(s, 0.3f);
  // The aim: the sphere's bounding box's bounding sphere; the scene's: the floor's (z from -4 to 4).
  ASSERT_EQ(e.aims.size(), 1u);
  EXPECT_NEAR(e.aims[0].radius, 0.5f * std::sqrt(3.0f), 1e-5f);
  EXPECT_NEAR(e.radius, 0.5f * std::sqrt(8 * 8 * 2 + 1.5f * 1.5f), 1e-4f);
  const float big = 1 / (kPi * e.radius * e.radius), small = 1 / (kPi * 0.75f);
  // A line through the sphere's centre and one passing 1 from it: both disks, then the big one alone.
  EXPECT_NEAR(e.line_density({0, 3, 0}, {0, -1, 0}), 0.3f * big + 0.7f * small, 1e-6f);
  EXPECT_NEAR(e.line_density({1, 3, 0}, {0, -1, 0}), 0.3f * big, 1e-7f);
  // Over the scene's disk perpendicular to any direction, the density integrates to 1 (the aim's disk lies
  // inside it): a midpoint sum over a 2000 × 2000 grid.
  for (const V3 w : {V3{0, -1, 0}, normalize(V3{1, -2, 0.5f})}) {
    const Frame f(w);
    const int k = 2000;
    double sum = 0;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        const float x = (2 * (i + 0.5f) / k - 1) * e.radius, y = (2 * (j + 0.5f) / k - 1) * e.radius;
        if (x * x + y * y < e.radius * e.radius) sum += e.line_density(e.center + f.to_world(V3{x, y, 0}), w);
      }
    EXPECT_NEAR(sum * (2 * e.radius / k) * (2 * e.radius / k), 1.0, 1e-3);
  }
  // p = 1, and no aim at all in a scene without non-diffuse shapes: the old disk.
  EXPECT_TRUE(EmitterChoice::of(s, 1).aims.empty());
  Scene diffuse = s;
  diffuse.materials[diffuse.spheres[0].material] = Material{};
  const EmitterChoice d = EmitterChoice::of(diffuse, 0.3f);
  EXPECT_TRUE(d.aims.empty());
  EXPECT_EQ(d.scene_fraction, 1);
  EXPECT_THROW(EmitterChoice::of(s, 0), std::invalid_argument);
  EXPECT_THROW(EmitterChoice::of(s, 1.5f), std::invalid_argument);
}

TEST(Bdpt, AimedEnvironmentEmissionMakesTheSameImage) {
  // The map's light subpaths all from the whole scene's disk (p = 1) or 70% aimed at the sphere (p = 0.3):
  // the same image within the noise (the block test on 4 renders of each), for every integrator that starts
  // light subpaths on the map.
  const Scene s = metal_under_sun_scene();
  const int n = 32;
  for (const std::string m : {"bdpt", "path+light", "vcm", "bpt"}) {
    SCOPED_TRACE(m);
    std::vector<Image> p, q;
    for (int i = 0; i < 4; ++i) {
      RenderSettings rs = settings(n, n, 32, m, 1 + i);
      rs.integrator.env_scene_fraction = 1;
      p.push_back(render_scene(s, rs));
      rs.seed = 5 + i, rs.integrator.env_scene_fraction = 0.3f;
      q.push_back(render_scene(s, rs));
    }
    EXPECT_LT(test::block_chi2(p, q, n, 8), 4.0);
  }
}

TEST(Bdpt, AimedEnvironmentEmissionLowersTheVarianceOfAGlassCausticOnAWideFloor) {
  // The metal scene with a glass sphere: under it the floor is lit only through the glass, by light
  // subpaths that reach the sphere. Aimed (p = 0.3), their density on the lines through it is
  // 0.3 + 0.7 R² / r² = 30.7 times the whole scene disk's (R² = 130.25 / 4, r² = 0.75): the variance there
  // falls about as much.
  Scene s = metal_under_sun_scene();
  Material& m = s.materials[s.spheres[0].material];
  m = Material{};
  m.type = MaterialType::dielectric, m.ior = 1.5f;
  const int w = 32, h = 32, x0 = 8, y0 = 20, x1 = 24, y1 = 32;  // the caustic (sun_caustic_scene's test)
  for (const std::string integrator : {"bdpt", "path+light"}) {
    SCOPED_TRACE(integrator);
    double var[2];
    for (int k = 0; k < 2; ++k) {
      RenderSettings rs = settings(w, h, 64, integrator, 1);
      rs.integrator.env_scene_fraction = k == 0 ? 1 : 0.3f;
      const Image a = render_scene(s, rs);
      rs.seed = 2;
      var[k] = pixel_variance(a, render_scene(s, rs), x0, y0, x1, y1);
    }
    std::printf("%s: caustic pixel variance p = 1 %.4g, p = 0.3 %.4g (ratio %.3g)\n", integrator.c_str(), var[0],
                var[1], var[0] / var[1]);
    EXPECT_GT(var[0] / var[1], 10.0);  // measured: 27.6 (seeds 1, 2)
  }
}

}  // namespace
}  // namespace nkr
