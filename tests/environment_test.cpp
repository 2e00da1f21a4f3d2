// The environment light: the lat-long mapping, the sampling density (integrates to one, matches the
// samples), and renders against a uniform environment and a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "environment.h"
#include "environment_generators.h"
#include "image_io.h"
#include "input_error.h"
#include "metals.h"
#include "pcg.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

float distance(Color a, Color b) {
  const Color d = a - b;
  return std::sqrt(d.r * d.r + d.g * d.g + d.b * d.b);
}

// A map whose every pixel is distinct and positive, a dark band, and one bright patch: not uniform, not
// separable, with zeros the sampler must never draw.
std::vector<float> test_map(int w, int h) {
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float* p = &rgb[(static_cast<size_t>(j) * w + i) * 3];
      const float base = 0.2f + 0.8f * std::abs(std::sin(0.37f * i + 1.3f * j)) * (1 + 0.5f * std::cos(0.11f * i * j));
      const bool dark = i >= w / 8 && i < w / 4;                                       // a band of zeros
      const bool bright = i >= w / 2 && i < w / 2 + 3 && j >= h / 4 && j < h / 4 + 2;  // a patch 20× brighter
      const float v = dark ? 0 : bright ? 20 : base;
      p[0] = v, p[1] = v * 0.8f, p[2] = v * (0.5f + 0.5f * (i % 3));
    }
  return rgb;
}

V3 dir(float x, float y, float z) { return normalize({x, y, z}); }

TEST(Environment, MappingConventionIsAsDocumented) {
  const int w = 8, h = 4;
  std::vector<float> rgb(w * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      rgb[(j * w + i) * 3] = static_cast<float>(10 * j + i), rgb[(j * w + i) * 3 + 1] = 1;  // R = 10 row + column
  const EnvironmentMap map(w, h, rgb);
  auto pixel = [&](const EnvironmentMap& m, V3 d) { return static_cast<int>(std::lround(m.eval(d).r)); };
  EXPECT_EQ(pixel(map, dir(0.05f, 0.1f, -1)), 14);  // −z, just above the horizon and right of centre: the image centre
  EXPECT_EQ(pixel(map, dir(-0.05f, 0.1f, -1)), 13);    // just left of it
  EXPECT_EQ(pixel(map, dir(1, 0.1f, 0.05f)), 16);      // +x: u = 3/4
  EXPECT_EQ(pixel(map, dir(-1, 0.1f, -0.05f)), 12);    // −x, a little towards −z: u just above 1/4
  EXPECT_EQ(pixel(map, dir(0.05f, 0.1f, 1)), 17);      // +z, behind the camera: the right edge ...
  EXPECT_EQ(pixel(map, dir(-0.05f, 0.1f, 1)), 10);     // ... and the left edge
  EXPECT_EQ(pixel(map, dir(0.3f, 1, 0.2f)) / 10, 0);   // up: the top row
  EXPECT_EQ(pixel(map, dir(0.3f, -1, 0.2f)) / 10, 3);  // down: the bottom row
  EXPECT_EQ(pixel(map, dir(0.05f, -0.1f, -1)), 24);    // just below the horizon
  // Rotated by 90° (counter-clockwise seen from above), the image centre moves from −z to −x.
  const EnvironmentMap turned(w, h, rgb, 90);
  EXPECT_EQ(pixel(turned, dir(-1, 0.1f, -0.05f)), 14);
  EXPECT_EQ(pixel(turned, dir(0.05f, 0.1f, -1)), 16);  // and what the image has at +x (u = 3/4) is now at −z
  // The inverse map.
  for (P2 uv : {P2{0.5f, 0.5f}, P2{0.1f, 0.2f}, P2{0.9f, 0.7f}, P2{0.75f, 0.01f}}) {
    const P2 back = EnvironmentMap::direction_to_uv(EnvironmentMap::uv_to_direction(uv));
    EXPECT_NEAR(back.x, uv.x, 1e-5f);
    EXPECT_NEAR(back.y, uv.y, 1e-5f);
  }
  EXPECT_NEAR(length(EnvironmentMap::uv_to_direction({0.5f, 0.5f}) - V3{0, 0, -1}), 0, 1e-6f);
}

TEST(Environment, IntensityScalesAndBlackMapsDoNotEmit) {
  const EnvironmentMap map(4, 2, std::vector<float>(24, 0.5f), 0, 3);
  EXPECT_FLOAT_EQ(map.eval(dir(0.2f, 0.4f, -1)).g, 1.5f);
  EXPECT_FALSE(EnvironmentMap(4, 2, std::vector<float>(24, 0.0f)).emits());
  EXPECT_FALSE(EnvironmentMap(4, 2, std::vector<float>(24, 1.0f), 0, 0).emits());
  std::vector<float> negative(24, -1.0f);
  negative[3] = 2;  // one pixel's red
  const EnvironmentMap clamped(4, 2, negative);
  EXPECT_TRUE(clamped.emits());
  EXPECT_EQ(clamped.eval(EnvironmentMap::uv_to_direction({0.3f, 0.25f})).r, 2.0f);
  EXPECT_EQ(clamped.eval(EnvironmentMap::uv_to_direction({0.1f, 0.25f})).r, 0.0f);
}

// ∫ pdf dω = ∫∫ pdf sin θ dθ dφ by the midpoint rule on a grid that does not line up with the pixels.
TEST(Environment, PdfIntegratesToOneOverTheSphere) {
  for (float rotation : {0.0f, 30.0f}) {
    const EnvironmentMap map(64, 32, test_map(64, 32), rotation);
    const int nt = 701, np = 1403;
    double sum = 0;
    for (int a = 0; a < nt; ++a) {
      const double theta = (a + 0.5) * M_PI / nt;
      double row = 0;
      for (int b = 0; b < np; ++b) {
        const double phi = (b + 0.5) * 2 * M_PI / np;
        row += map.pdf({static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
                        static_cast<float>(std::sin(theta) * std::sin(phi))});
      }
      sum += row * std::sin(theta);
    }
    EXPECT_NEAR(sum * (M_PI / nt) * (2 * M_PI / np), 1.0, 2e-3) << "rotation " << rotation;
  }
}

// χ² of sampled directions over 24 × 12 cells (12 bands equal in cos θ, 24 sectors), the expected counts
// from the pdf by quadrature. A uniform sampler judged against the same pdf must fail.
double chi_square(const EnvironmentMap& map, bool uniform_instead, int n, int& dof) {
  const int sectors = 24, bands = 12, sub = 48;
  auto cell_of = [&](V3 d) {
    const int band = std::clamp(static_cast<int>((1 - d.y) / 2 * bands), 0, bands - 1);
    double phi = std::atan2(d.z, d.x);
    if (phi < 0) phi += 2 * M_PI;
    return band * sectors + std::clamp(static_cast<int>(phi / (2 * M_PI) * sectors), 0, sectors - 1);
  };
  std::vector<double> expected(sectors * bands, 0), seen(sectors * bands, 0);
  for (int band = 0; band < bands; ++band)
    for (int sector = 0; sector < sectors; ++sector) {
      double p = 0;  // dω = dφ dz: the midpoint rule in (φ, z) over the cell
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double y = 1 - 2 * (band + (a + 0.5) / sub) / bands,
                       phi = 2 * M_PI * (sector + (b + 0.5) / sub) / sectors;
          const double s = std::sqrt(std::max(0.0, 1 - y * y));
          p += map.pdf(
              {static_cast<float>(s * std::cos(phi)), static_cast<float>(y), static_cast<float>(s * std::sin(phi))});
        }
      expected[band * sectors + sector] = n * p * (2.0 / bands) * (2 * M_PI / sectors) / (sub * sub);
    }
  Pcg32 rng(12345, 7);
  int boundary = 0;  // samples within rounding of a pixel edge, whose direction looks up the neighbour
  for (int i = 0; i < n; ++i) {
    const P2 u{rng.uniform(), rng.uniform()};
    V3 wi;
    Color le;
    float pdf;
    if (uniform_instead) {
      const float y = 1 - 2 * u.y, s = std::sqrt(std::max(0.0f, 1 - y * y));
      wi = {s * std::cos(2 * kPi * u.x), y, s * std::sin(2 * kPi * u.x)};
    } else {
      EXPECT_TRUE(map.sample(u, wi, le, pdf));
      EXPECT_NEAR(length(wi), 1, 1e-5f);
      EXPECT_GT(pdf, 0);
      // What the sample says is what the density and the map say in its direction; never a black pixel.
      if (std::abs(pdf - map.pdf(wi)) > 2e-3f * pdf || distance(le, map.eval(wi)) > 1e-6f ||
          !(luminance(map.eval(wi)) > 0))
        ++boundary;
    }
    seen[cell_of(wi)] += 1;
  }
  EXPECT_LE(boundary, n / 20000);
  // Cells expected to hold fewer than 5 are pooled into one, as pbrt's χ² tests do.
  double chi2 = 0, pooled_e = 0, pooled_s = 0;
  dof = -1;
  for (size_t c = 0; c < expected.size(); ++c) {
    if (expected[c] < 5) {
      pooled_e += expected[c], pooled_s += seen[c];
      continue;
    }
    chi2 += (seen[c] - expected[c]) * (seen[c] - expected[c]) / expected[c], ++dof;
  }
  if (pooled_e > 0) chi2 += (pooled_s - pooled_e) * (pooled_s - pooled_e) / pooled_e, ++dof;
  return chi2;
}

// The 0.1% critical value of χ² with k degrees of freedom (Wilson & Hilferty 1931).
double chi2_critical(int k) {
  const double z = 3.09, a = 2.0 / (9 * k);
  return k * std::pow(1 - a + z * std::sqrt(a), 3);
}

TEST(Environment, SampledDirectionsFollowThePdf) {
  const EnvironmentMap map(64, 32, test_map(64, 32), 30);
  int dof;
  const double chi2 = chi_square(map, false, 200000, dof);
  EXPECT_GT(dof, 200);
  EXPECT_LT(chi2, chi2_critical(dof)) << "dof " << dof;
  std::printf("chi2 %.1f, %d dof (0.1%% critical %.1f)\n", chi2, dof, chi2_critical(dof));
  int dof_uniform;
  const double chi2_uniform = chi_square(map, true, 200000, dof_uniform);
  EXPECT_GT(chi2_uniform, 10 * chi2_critical(dof_uniform));
  std::printf("uniform directions: chi2 %.1f, %d dof\n", chi2_uniform, dof_uniform);
}

// Scenes for the renders: a temporary folder with the map as an EXR beside the scene file.
struct MapScene {
  nk::test::ScratchDir dir;
  explicit MapScene(const std::string& name) : dir(name) {}
  std::string write_map(int w, int h, const std::vector<float>& rgb) {
    nk::write_exr_rgb(dir / "env.exr", Imf::Header(w, h), rgb);
    return "env.exr";
  }
  Scene load(const std::string& json) const { return load_scene_text(dir / "scene.json", json, compiled_metals()); }
};

Image render_scene(const Scene& s, int w, int h, int spp, uint64_t seed = 1) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp, rs.seed = seed;
  RenderStats stats;
  return render(s, rs, stats);
}

std::string objects_on_a_floor() {
  return R"("camera": {"position": [0, 1.4, 3.2], "look_at": [0, 0.4, 0], "fov": 40},
    "objects": [
      {"type": "quad", "corner": [-3, 0, 3], "u": [6, 0, 0], "v": [0, 0, -6], "material": {"type": "diffuse", "albedo": [0.6, 0.6, 0.6]}},
      {"type": "sphere", "center": [-0.55, 0.5, 0], "radius": 0.5, "material": {"type": "diffuse", "albedo": [0.7, 0.3, 0.2]}},
      {"type": "sphere", "center": [0.55, 0.5, 0], "radius": 0.5, "material": {"metal": "gold", "roughness": 0.3}}]})";
}

TEST(EnvironmentRender, ConstantMapRendersLikeTheUniformEnvironment) {
  MapScene m("env_constant");
  std::vector<float> rgb;
  for (int i = 0; i < 16 * 8; ++i) rgb.insert(rgb.end(), {0.8f, 0.9f, 1.0f});
  m.write_map(16, 8, rgb);
  const Scene uniform = m.load(R"({"environment": [0.8, 0.9, 1.0], )" + objects_on_a_floor());
  const Scene mapped = m.load(R"({"environment": {"file": "env.exr", "rotation_deg": 10}, )" + objects_on_a_floor());
  ASSERT_TRUE(mapped.environment_map);
  ASSERT_EQ(mapped.light_count(), 1);  // the map is the one light
  const int w = 48, h = 36;
  const Image a = render_scene(uniform, w, h, 48), b = render_scene(mapped, w, h, 48, 2);
  // Sky seen directly is the same number whichever estimator; elsewhere they agree within noise: the mean
  // difference per channel, over blocks of 12 × 12 pixels, within 4.5 standard errors of the per-pixel
  // differences (pixels are independent).
  EXPECT_EQ(a.at(0, 0).x, b.at(0, 0).x);
  EXPECT_NEAR(a.at(0, 0).x, 0.8f, 1e-6f);
  for (int c = 0; c < 3; ++c)
    for (int by = 0; by < h; by += 12)
      for (int bx = 0; bx < w; bx += 12) {
        double sum = 0, sum2 = 0;
        int n = 0;
        for (int y = by; y < by + 12; ++y)
          for (int x = bx; x < bx + 12; ++x) {
            const double d = a.at(x, y)[c] - b.at(x, y)[c];
            sum += d, sum2 += d * d, ++n;
          }
        const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1));
        EXPECT_LE(std::abs(mean), 4.5 * se + 1e-6) << "block " << bx << "," << by << " channel " << c << " se " << se;
      }
}

TEST(EnvironmentRender, ConstantMapGivesTheSameImageExactlyOnMirrorPaths) {
  // A mirror has no next-event estimation: the escaped ray takes weight 1 under either environment, and
  // the two renders are the same numbers.
  MapScene m("env_mirror");
  std::vector<float> rgb;
  for (int i = 0; i < 8 * 4; ++i) rgb.insert(rgb.end(), {0.5f, 0.25f, 1.0f});
  m.write_map(8, 4, rgb);
  const std::string objects = R"("camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"metal": "gold"}}]})";
  const Image a = render_scene(m.load(R"({"environment": [0.5, 0.25, 1.0], )" + objects), 24, 24, 4);
  const Image b = render_scene(m.load(R"({"environment": {"file": "env.exr"}, )" + objects), 24, 24, 4);
  EXPECT_EQ(a.rgb, b.rgb);
}

// A black map with one small bright patch of pixels over an infinite diffuse plane facing up: the plane's
// irradiance is E = L ∫_patch cos θ dω = L Σ_pixels Δφ (sin² θ1 − sin² θ0) / 2 (θ from +y, the plane's normal),
// its radiance albedo / π × E, everywhere on it.
TEST(EnvironmentRender, SmallBrightPatchOnADiffusePlaneConvergesToItsClosedForm) {
  const int w = 256, h = 128, i0 = 40, i1 = 44, j0 = 29, j1 = 32;  // 4 × 3 pixels, θ from 40.8° to 45°
  const float patch = 40;
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3, 0.0f);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i)
      for (int c = 0; c < 3; ++c) rgb[(static_cast<size_t>(j) * w + i) * 3 + c] = patch;
  MapScene m("env_patch");
  m.write_map(w, h, rgb);
  const Scene s = m.load(R"({"environment": {"file": "env.exr", "rotation_deg": 37, "intensity": 0.5},
    "camera": {"position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30},
    "objects": [{"type": "quad", "corner": [-50, 0, 50], "u": [100, 0, 0], "v": [0, 0, -100],
                 "material": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}}]})");
  const double t0 = j0 * M_PI / h, t1 = j1 * M_PI / h, dphi = (i1 - i0) * 2 * M_PI / w;
  const double e = 0.5 * patch * dphi * (std::pow(std::sin(t1), 2) - std::pow(std::sin(t0), 2)) / 2;
  const double exact = 0.5 / M_PI * e;
  const double omega = dphi * (std::cos(t0) - std::cos(t1)),
               small_patch = 0.5 / M_PI * 0.5 * patch * omega * std::cos((t0 + t1) / 2);
  const Image img = render_scene(s, 32, 32, 64);
  double sum = 0, sum2 = 0;
  const int n = 32 * 32;
  for (int p = 0; p < n; ++p) sum += img.rgb[p * 3 + 1], sum2 += img.rgb[p * 3 + 1] * img.rgb[p * 3 + 1];
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
  std::printf("plane %.6f, closed form %.6f (small-patch approximation %.6f), standard error %.2g\n", mean, exact,
              small_patch, se);
  EXPECT_NEAR(mean, exact, 4.5 * se + 1e-5 * exact)
      << "small-patch approximation " << small_patch << ", standard error " << se;
  EXPECT_LT(se, 0.01 * exact);  // the map is sampled as a light: a few-pixel source is not found by chance
}

TEST(EnvironmentRender, SceneFileErrorsNameTheField) {
  MapScene m("env_errors");
  m.write_map(4, 2, std::vector<float>(24, 1.0f));
  const std::string objects = R"("objects": [])";
  auto error = [&](const std::string& env) {
    try {
      m.load(R"({"environment": )" + env + ", " + objects + "}");
    } catch (const nk::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"file": "env.exr", "size": 3})").find("environment.size: unknown field"), std::string::npos);
  EXPECT_NE(error(R"({"rotation_deg": 3})").find("environment.file: missing"), std::string::npos);
  EXPECT_NE(error(R"({"file": "nothere.exr"})").find("environment.file"), std::string::npos);
  EXPECT_NE(error(R"({"file": "nothere.exr"})").find("nothere.exr"), std::string::npos);
  EXPECT_NE(error(R"({"file": "env.exr", "intensity": -1})").find("environment.intensity"), std::string::npos);
  EXPECT_NE(error(R"("sky")").find("expected a uniform radiance [r, g, b] or a map"), std::string::npos);
  EXPECT_EQ(error(R"({"file": "env.exr", "rotation_deg": 45, "intensity": 2})"), "no error");
}

// The generators, with the analytic observer (no tables needed).
const nk::WavelengthGrid kGrid;

TEST(EnvironmentGenerators, BlackbodyColoursHaveUnitLuminanceAndTheirHue) {
  const nk::Observer obs = analytic_observer(kGrid);
  const V3 d65ish = blackbody_srgb(6504, obs, kGrid), tungsten = blackbody_srgb(3200, obs, kGrid),
           blue = blackbody_srgb(12000, obs, kGrid);
  for (V3 c : {d65ish, tungsten, blue}) EXPECT_NEAR(luminance(c), 1, 2e-3);            // Y = 1 (nothing clamped)
  EXPECT_LT(max_component(d65ish) / std::min({d65ish.x, d65ish.y, d65ish.z}), 1.06f);  // 6504 K is near D65 white
  EXPECT_GT(tungsten.x, tungsten.y);
  EXPECT_GT(tungsten.y, tungsten.z);
  EXPECT_GT(blue.z, blue.x);
}

TEST(EnvironmentGenerators, StudioIsTheGradientPlusItsBoxes) {
  StudioSettings st;
  st.width = 256, st.height = 128;
  st.boxes = {{90, 30, 40, 20, 5600, 10}};
  const LatLongImage img = make_studio(st, analytic_observer(kGrid), kGrid);
  const EnvironmentMap map(img.width, img.height, img.rgb);
  auto at = [&](float azimuth, float elevation) {
    const float a = azimuth * kPi / 180, e = elevation * kPi / 180;
    return map.eval({std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)});
  };
  const V3 box = blackbody_srgb(5600, analytic_observer(kGrid), kGrid) * 10;
  const float grey30 = 0.015f + (0.05f - 0.015f) * 30 / 90;  // the gradient at 30° elevation
  EXPECT_NEAR(at(90, 30).r, box.x + grey30, 0.01f);          // the box's centre, towards +x
  EXPECT_NEAR(at(90, 30).b, box.z + grey30, 0.01f);
  EXPECT_NEAR(at(-90, 30).g, grey30, 2e-3f);      // opposite it: the gradient alone
  EXPECT_NEAR(at(0, 89).g, 0.05f, 2e-3f);         // zenith
  EXPECT_NEAR(at(0, -89).g, 0.005f, 2e-3f);       // nadir
  EXPECT_NEAR(at(90 + 25, 30).g, grey30, 2e-3f);  // beyond the box's edge and its feather
}

TEST(EnvironmentGenerators, SkyIsNormalisedSoAWhitePlaneFacingUpHasRadianceOne) {
  SkySettings sk;
  sk.width = 256, sk.height = 128, sk.sun_radius_deg = 1.5f;
  SkyInfo info;
  const LatLongImage img = make_sky(sk, analytic_observer(kGrid), kGrid, &info);
  EXPECT_NEAR(luminance(horizontal_irradiance(img)), kPi, 1e-4 * kPi);
  EXPECT_GT(info.sun_illuminance_klx, info.sky_illuminance_klx);  // a clear sky at 35°: the sun dominates
  EXPECT_NEAR(luminance(EnvironmentMap(img.width, img.height, img.rgb).eval({0, -1, 0})), sk.ground_albedo, 1e-4);
  // The zenith is bluer than the sky near the horizon opposite the sun (Rayleigh).
  const EnvironmentMap map(img.width, img.height, img.rgb);
  const Color zenith = map.eval({0, 1, 0}), horizon = map.eval(normalize(V3{0, 0.05f, 1}));
  EXPECT_GT(zenith.b / zenith.r, horizon.b / horizon.r);
  // A low sun is redder than a high one.
  auto sun_colour = [&](float elevation) {
    SkySettings low = sk;
    low.sun_elevation_deg = elevation;
    SkyInfo i;
    make_sky(low, analytic_observer(kGrid), kGrid, &i);
    return i.sun_rgb.z / i.sun_rgb.x;
  };
  EXPECT_LT(sun_colour(5), 0.8f * sun_colour(60));
  // Rendered: a white diffuse plane facing up under the map (sun and sky by next-event estimation and MIS).
  MapScene m("env_sky");
  m.write_map(img.width, img.height, img.rgb);
  const Scene s = m.load(R"({"environment": {"file": "env.exr"},
    "camera": {"position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30},
    "objects": [{"type": "quad", "corner": [-50, 0, 50], "u": [100, 0, 0], "v": [0, 0, -100], "material": {"type": "diffuse", "albedo": [1, 1, 1]}}]})");
  const Image plane = render_scene(s, 24, 24, 32);
  double sum = 0, sum2 = 0;
  const int n = 24 * 24;
  for (int p = 0; p < n; ++p) {
    const double y = luminance(plane.at(p % 24, p / 24));
    sum += y, sum2 += y * y;
  }
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
  std::printf("white plane under the sky: %.5f, standard error %.2g\n", mean, se);
  EXPECT_NEAR(mean, 1, 4.5 * se + 1e-4) << "standard error " << se;
  EXPECT_LT(se, 0.02);  // the sun is drawn by next-event estimation; found only by BSDF sampling, it is 0.2
}

}  // namespace
}  // namespace nkr
