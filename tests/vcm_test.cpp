// Vertex connection and merging (vcm.h): its three modes against closed forms, against the path tracer
// (block tests), merging's bias against its radius, determinism, option checks, and the specular-diffuse-
// specular caustic that only merging samples well.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "image_stats.h"
#include "renderer.h"
#include "sampler.h"
#include "scene_file.h"
#include "vcm.h"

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

Image render_scene(const Scene& s, const RenderSettings& rs, RenderStats* out = nullptr) {
  RenderStats stats;
  Image img = render(s, rs, stats);
  if (out) *out = stats;
  return img;
}

// The box of the built-in scene with its metal spheres made diffuse (grey): the diffuse box.
Scene diffuse_box() {
  Scene s = default_scene(compiled_metals());
  for (const Sphere& sp : s.spheres) {
    Material& m = s.materials[sp.material];
    m = Material{};
    m.albedo = {0.6f, 0.6f, 0.6f};
  }
  return s;
}

// bdpt_test's block test: 8 × 8 block means of `integrator` (with `is`'s other settings) and of the path
// tracer agree within the noise four renders of each show.
void expect_same_image(const Scene& s, int n, int spp_path, int spp, const IntegratorSettings& is) {
  const int b = 8, k = 4;
  std::vector<Image> p, q;
  for (int i = 0; i < k; ++i) {
    p.push_back(render_scene(s, settings(n, n, spp_path, "path", 1 + i)));
    RenderSettings rs = settings(n, n, spp, is.name, 1 + k + i);
    rs.integrator = is;
    q.push_back(render_scene(s, rs));
  }
  EXPECT_LT(test::block_chi2(p, q, n, b), 4.0) << is.name;
}

IntegratorSettings named(const std::string& name) {
  IntegratorSettings is;
  is.name = name;
  return is;
}

TEST(Vcm, FurnaceOfEmittersRendersLeOverOneMinusAlbedoInEveryMode) {
  // Every surface emits 1 and reflects 0.5: L = 2 everywhere. Uniform radiance makes merging unbiased at any
  // radius, so this checks the merges' normalisation 1 / (π r² N) and that the weights of all strategies,
  // merges included, sum to one (a weight sum of 1.1 would give 2.2).
  const Scene s = load_scene_file(kScenes + "bdpt_furnace.json", compiled_metals());
  for (const char* mode : {"vcm", "vm", "bpt"}) {
    SCOPED_TRACE(mode);
    RenderSettings rs = settings(16, 16, 24, mode);
    rs.integrator.max_depth = 40;
    rs.integrator.vcm_radius = 0.05f;
    const Image img = render_scene(s, rs);
    EXPECT_NEAR(region_mean(img, 0, 0, 16, 16), 2.0, 0.03);
    for (float v : img.rgb) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Vcm, BptConvergesToThePathTracer) {
  // Connections only: BDPT through VCM's code (its own light pass, chain weights, splats).
  Scene box = default_scene(compiled_metals());
  box.materials[box.spheres[1].material].roughness = 0.6f;
  box.materials[box.spheres[2].material].scratches = 40;
  expect_same_image(box, 32, 128, 32, named("bpt"));
  expect_same_image(load_scene_file(kScenes + "smallpt_quad_light.json", compiled_metals()), 32, 128, 32, named("bpt"));
}

TEST(Vcm, VcmConvergesToThePathTracer) {
  // The default radius (a pixel's footprint, shrinking) blurs the light over about a pixel: its bias is below
  // the noise of these renders' 8 × 8-pixel blocks.
  expect_same_image(diffuse_box(), 32, 128, 32, named("vcm"));
  expect_same_image(default_scene(compiled_metals()), 32, 128, 32, named("vcm"));
  expect_same_image(load_scene_file(kScenes + "smallpt_quad_light.json", compiled_metals()), 32, 128, 32, named("vcm"));
}

TEST(Vcm, MergingAloneConvergesToThePathTracerAsTheRadiusShrinks) {
  // vm at a fixed radius (alpha = 1) is biased by blurring the light over the radius (dark corners, soft
  // shadows). Its bias per 4 × 4 block, against a path-traced reference, is measured free of noise from two
  // independent renders a, b: E[(a − ref)(b − ref)] = bias² (+ the reference's small variance). It falls
  // with the radius.
  const Scene s = diffuse_box();
  const int n = 32, b = 4;
  const Image ref = render_scene(s, settings(n, n, 1024, "path", 99));
  auto rms_bias = [&](float radius) {
    RenderSettings rs = settings(n, n, 48, "vm", 7);
    rs.integrator.vcm_radius = radius, rs.integrator.vcm_alpha = 1;
    const Image a = render_scene(s, rs);
    rs.seed = 8;
    const Image c = render_scene(s, rs);
    double sum = 0;
    int blocks = 0;
    for (int y = 0; y < n; y += b)
      for (int x = 0; x < n; x += b, ++blocks) {
        const double r = region_mean(ref, x, y, x + b, y + b);
        sum += (region_mean(a, x, y, x + b, y + b) - r) * (region_mean(c, x, y, x + b, y + b) - r);
      }
    return std::sqrt(std::max(0.0, sum / blocks)) / region_mean(ref, 0, 0, n, n);
  };
  const double big = rms_bias(0.4f), mid = rms_bias(0.2f), small = rms_bias(0.1f);
  std::printf("vm relative RMS bias at r = 0.4, 0.2, 0.1: %.4f %.4f %.4f\n", big, mid, small);
  EXPECT_GT(big, 2 * mid) << big << " " << mid << " " << small;
  EXPECT_GT(mid, 1.3 * small) << big << " " << mid << " " << small;
  EXPECT_LT(small, 0.01) << small;  // at the noise floor: r² scaling predicts 0.005
}

TEST(Vcm, ImageIsIdenticalForOneTwoAndThreeThreads) {
  const Scene s = default_scene(compiled_metals());
  for (const char* mode : {"vcm", "vm", "bpt"}) {
    SCOPED_TRACE(mode);
    RenderSettings rs = settings(40, 36, 3, mode);
    rs.integrator.vcm_radius = 0.05f;
    rs.threads = 1;
    const Image a = render_scene(s, rs);
    for (int threads : {2, 3}) {
      rs.threads = threads;
      const Image b = render_scene(s, rs);
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)), 0) << threads;
    }
  }
}

TEST(Vcm, RenderForSumsItsIterationsIntoTheSppRenderOfTheCountReached) {
  // --time with vcm continues one run of iterations (the radius schedule with them) instead of re-rendering
  // per pass: the image after k iterations is the --spp k image, byte for byte (Sobol's point sets included:
  // iterations come in rounds of 1, 2, 4, ... of their own sets).
  const Scene s = default_scene(compiled_metals());
  for (const char* mode : {"vcm", "vm"}) {
    SCOPED_TRACE(mode);
    RenderSettings rs = settings(24, 20, 1, mode);
    rs.sampler = "sobol";
    RenderStats timed_stats;
    const Image timed = render_for(0.5, s, rs, timed_stats);
    ASSERT_GT(timed_stats.spp, 7) << "half a second is many iterations of 480 pixels";
    EXPECT_LE(timed_stats.seconds, 5.0);  // the iteration running at the end is dropped, not waited for
    rs.spp = timed_stats.spp;
    const Image fixed = render_scene(s, rs);
    ASSERT_EQ(timed.rgb.size(), fixed.rgb.size());
    EXPECT_EQ(std::memcmp(timed.rgb.data(), fixed.rgb.data(), timed.rgb.size() * sizeof(float)), 0)
        << timed_stats.spp << " iterations";
  }
}

TEST(Vcm, AbsurdRadiusOrAlphaIsAnErrorNamingTheOption) {
  auto message = [](float radius, float alpha) {
    IntegratorSettings is = named("vcm");
    is.vcm_radius = radius, is.vcm_alpha = alpha;
    try {
      make_integrator(is);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(-0.1f, 0.75f).find("--vcm-radius"), std::string::npos);
  EXPECT_NE(message(NAN, 0.75f).find("--vcm-radius"), std::string::npos);
  EXPECT_NE(message(INFINITY, 0.75f).find("--vcm-radius"), std::string::npos);
  for (float alpha : {0.0f, -0.5f, 1.01f, NAN}) EXPECT_NE(message(0, alpha).find("--vcm-alpha"), std::string::npos);
  for (float pixels : {0.0f, -1.0f, NAN, INFINITY}) {
    IntegratorSettings is = named("vcm");
    is.vcm_radius_pixels = pixels;
    EXPECT_THROW(make_integrator(is), std::invalid_argument) << pixels;
  }
  EXPECT_EQ(message(0, 1), "");
  EXPECT_EQ(message(0.2f, 0.01f), "");
}

TEST(Vcm, RadiusFollowsThePixelFootprintTheCameraSees) {
  // The built-in box is [-1, 1] × [0, 2] × [-1, 1], open towards the camera: the first hits of the camera's
  // grid of rays span most of it (back wall, floor, ceiling and both side walls), half the diagonal √3 at most.
  const Scene s = default_scene(compiled_metals());
  const float r = vcm_scene_radius(s, 1);
  EXPECT_GT(r, 1.2f);
  EXPECT_LE(r, std::sqrt(3.0f) + 1e-4f);
  // A pixel's footprint: the camera (vfov 40°, at z = 3.8) sees the back wall (z = −1) from 4.8 away, the
  // floor and walls nearer; the image plane spans 2 tan 20° at unit distance over `height` pixels.
  const float pixel_angle = 2 * std::tan(20 * kPi / 180) / 64;
  const float f = vcm_pixel_footprint(s, 64, 64);
  EXPECT_GT(f, 2.5f * pixel_angle);
  EXPECT_LT(f, 4.8f * pixel_angle);
  EXPECT_NEAR(vcm_pixel_footprint(s, 128, 128), f / 2, 0.01f * f);  // a footprint halves with twice the pixels
  IntegratorSettings is;
  EXPECT_FLOAT_EQ(vcm_base_radius(s, is, 64, 64), is.vcm_radius_pixels * f);
  is.vcm_radius = 0.25f;
  EXPECT_FLOAT_EQ(vcm_base_radius(s, is, 64, 64), 0.25f);
}

TEST(Vcm, SpecularDiffuseSpecularCausticHasFarLessVarianceThanBdptAtEqualTime) {
  // tests/scenes/sds_caustic.json: the wall's caustic under a glass ball, seen in a mirror floor. BDPT finds
  // those paths only when a camera path hits the lamp through the ball (s = 0); vcm merges at the wall.
  // Variance per pixel over the caustic's image in the mirror from two renders each, times each render's
  // measured CPU time: the ratio of the efficiencies at equal time.
  const Scene s = load_scene_file(kScenes + "sds_caustic.json", compiled_metals());
  const int w = 48, h = 32, x0 = 20, y0 = 19, x1 = 28, y1 = 26;
  // A radius of 1.4% of the scene's: the default 0.3% suits 512² images; this one has 48 × 32 light paths per
  // iteration, too few photons per gather at the default (the ratio measures 2.4 there).
  const float radius = 0.05f;
  auto measure = [&](const std::string& m, int spp, double& mean, double& seconds) {
    RenderStats a_stats, b_stats;
    RenderSettings rs = settings(w, h, spp, m, 1);
    rs.integrator.vcm_radius = radius;
    const Image a = render_scene(s, rs, &a_stats);
    rs.seed = 2;
    const Image b = render_scene(s, rs, &b_stats);
    mean = (region_mean(a, x0, y0, x1, y1) + region_mean(b, x0, y0, x1, y1)) / 2;
    seconds = (a_stats.cpu_seconds + b_stats.cpu_seconds) / 2;
    return pixel_variance(a, b, x0, y0, x1, y1);
  };
  double mean_b, mean_v, t_b, t_v;
  const double var_b = measure("bdpt", 64, mean_b, t_b), var_v = measure("vcm", 16, mean_v, t_v);
  const double ratio = var_b * t_b / (var_v * t_v);
  std::printf("sds caustic: bdpt var %.4g in %.3f s, vcm var %.4g in %.3f s; means %.4f %.4f; ratio %.1f\n", var_b, t_b,
              var_v, t_v, mean_b, mean_v, ratio);
  EXPECT_GT(mean_v, 0.5);  // there is a caustic to speak of
  EXPECT_GT(ratio, 15.0);  // measured 58 (cpu time varies with the machine's load: a margin of about 4)
}

// Random paths in scene s: a camera subpath closed by a light sample (on the lamp, or on the map when
// `env`), every density recomputed from scratch along the full path. Each strategy's weight comes from its
// own split of the path, with the four densities a join changes recomputed as the integrator does; over the
// strategies a mode uses they sum to one.
void expect_weights_sum_to_one(const Scene& s, const IntegratorSettings& is, bool env) {
  const float aspect = 1;
  const PathContext pc{s, is, aspect};
  auto sampler = make_sampler("random", 3);
  int tested = 0, with_delta = 0, long_paths = 0;
  for (int k = 0; k < 600; ++k) {
    sampler->start(k % 32, k / 32, 0, 1);
    const Ray ray = s.camera.ray(sampler->next1(), sampler->next1(), aspect, {0.5f, 0.5f});
    std::vector<Vertex> cam(is.max_depth + 2);
    Color escaped;
    const int nc = camera_subpath(pc, ray, *sampler, cam.data(), escaped);
    if (nc < 2 || cam[nc - 1].delta || cam[nc - 1].infinite) continue;
    const Vertex& last = cam[nc - 1];
    const V3 x = last.p + last.ng * kRayEpsilon;
    LightSample ls;
    if (!sample_light(s, x, sampler->next1(), sampler->next2(), ls) || (ls.light < 0) != env) continue;
    std::vector<Vertex> v(1);
    v[0].type = Vertex::kLight, v[0].le = ls.le;
    if (env)  // at infinity, as the integrators' next-event estimation makes it
      v[0].infinite = true, v[0].light = pc.emitters.env, v[0].p = x + ls.wi, v[0].ng = v[0].ns = -ls.wi;
    else
      v[0].light = ls.light, v[0].p = ls.p, v[0].ng = v[0].ns = ls.n;
    for (int j = nc - 1; j >= 0; --j) v.push_back(cam[j]);
    const int n = static_cast<int>(v.size());
    for (int i = 0; i < n; ++i) {
      v[i].pdf_fwd = i == 0 ? pdf_light_origin(pc, v[0]) : pdf(pc, v[i - 1], i >= 2 ? &v[i - 2] : nullptr, v[i]);
      v[i].pdf_rev = i == n - 1 ? 0 : pdf(pc, v[i + 1], i + 2 < n ? &v[i + 2] : nullptr, v[i]);
    }
    ++tested, long_paths += n >= 5;
    for (const Vertex& x : v) with_delta += x.delta;
    for (VcmMode mode : {VcmMode::vcm, VcmMode::vm, VcmMode::bpt}) {
      const VcmStrategyWeights w = vcm_path_weights(s, is, mode, aspect, kPi * 0.05 * 0.05 * 1024, v);
      double sum = 0;
      for (double x : w.join) {
        EXPECT_GE(x, 0);
        sum += x;
      }
      for (int j = 0; j < n; ++j) {
        EXPECT_GE(w.merge[j], 0);
        if (mode == VcmMode::bpt) {
          EXPECT_EQ(w.merge[j], 0);
        }
        if (mode == VcmMode::vm && j > 0) {
          EXPECT_EQ(w.join[j], 0);
        }
        sum += w.merge[j];
      }
      ASSERT_NEAR(sum, 1.0, 1e-5) << "path " << k << ", " << n << " vertices, mode " << static_cast<int>(mode);
    }
  }
  EXPECT_GT(tested, env ? 150 : 300);
  EXPECT_GT(with_delta, 20);
  EXPECT_GT(long_paths, 50);
}

TEST(Vcm, WeightsOfEveryStrategyOfRandomPathsSumToOne) {
  // The built-in box (its gold mirror sphere makes delta vertices) closed on its lamp.
  expect_weights_sum_to_one(default_scene(compiled_metals()), IntegratorSettings{}, false);
}

TEST(Vcm, WeightsSumToOneOnPathsFromAnEnvironmentMapWhoseLightSubpathsAimAtTheMetals) {
  // The box under a map with a bright band behind the camera (through its open front), paths closed on the
  // map: the emission density in every split is the mixture's (30% on the scene's disk, 70% on the three
  // metal spheres'), as with the whole scene's disk alone.
  Scene s = default_scene(compiled_metals());
  const int w = 16, h = 8;
  std::vector<float> rgb(w * h * 3, 0.2f);
  for (int y = 2; y <= 4; ++y)
    for (int x : {0, 1, 14, 15})
      for (int c = 0; c < 3; ++c) rgb[(y * w + x) * 3 + c] = 20;
  s.environment_map = std::make_shared<EnvironmentMap>(w, h, rgb);
  for (const float fraction : {1.0f, 0.3f}) {
    SCOPED_TRACE(fraction);
    IntegratorSettings is;
    is.env_scene_fraction = fraction;
    ASSERT_EQ((PathContext{s, is, 1.0f}).emitters.aims.size(), fraction < 1 ? 3u : 0u);
    expect_weights_sum_to_one(s, is, true);
  }
}

}  // namespace
}  // namespace nkr
