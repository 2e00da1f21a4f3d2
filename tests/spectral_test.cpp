// Spectral transport (spectral.h): the uplift's round trip, furnaces, one bounce equal to RGB transport, the
// two-bounce periscope against its closed form, a diffuse plane, every integrator on one image, determinism.
#include <ImfHeader.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "ciede2000.h"
#include "environment_generators.h"
#include "periscope.h"
#include "render_output.h"
#include "image_stats.h"
#include "renderer.h"
#include "scene_file.h"
#include "spectral.h"
#include "recipe.h"
#include "spectral_fresnel.h"
#include "test_support.h"

namespace nkr {
namespace {

const std::string kTests = std::string(TESTS_DIR);

RenderSettings settings(int n, int spp, const std::string& integrator = "path", uint64_t seed = 1, int threads = 2) {
  RenderSettings rs;
  rs.width = rs.height = n, rs.spp = spp, rs.seed = seed, rs.threads = threads;
  rs.integrator.name = integrator;
  return rs;
}

Image render_scene(const Scene& s, const RenderSettings& rs) {
  RenderStats stats;
  return render(s, rs, stats);
}

Scene spectral_scene(const std::string& json) {
  Scene s = load_scene_text("test.json", json, compiled_metals());
  enable_spectral_transport(s, nk::test::data_root());
  return s;
}

// Channel c's mean over the square [x0, x1)².
double mean(const Image& img, int c, int x0, int x1) {
  double sum = 0;
  for (int y = x0; y < x1; ++y)
    for (int x = x0; x < x1; ++x) sum += img.at(x, y)[c];
  return sum / ((x1 - x0) * (x1 - x0));
}

// Every "albedo" array in a scene file, wherever it is.
void collect_albedos(const nlohmann::json& j, std::vector<Color>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() == "albedo" && it->is_array() && it->size() == 3)
        out.push_back({(*it)[0].get<float>(), (*it)[1].get<float>(), (*it)[2].get<float>()});
      else
        collect_albedos(*it, out);
  } else if (j.is_array()) {
    for (const auto& e : j) collect_albedos(e, out);
  }
}

TEST(Spectral, VisibleWavelengthSamplingCoversTheRangeWithItsDensity) {
  EXPECT_NEAR(sample_visible_wavelength(0), 360, 0.05);
  EXPECT_NEAR(sample_visible_wavelength(0.999999f), 830, 0.1);
  // The density integrates to 1 and is the derivative of the inverse CDF: du/dλ = pdf.
  double sum = 0;
  for (double nm = 360.05; nm < 830; nm += 0.1) sum += visible_wavelength_pdf(static_cast<float>(nm)) * 0.1;
  EXPECT_NEAR(sum, 1, 2e-3);
  for (float u : {0.1f, 0.5f, 0.9f}) {
    const float h = 1e-3f, dl = sample_visible_wavelength(u + h) - sample_visible_wavelength(u - h);
    EXPECT_NEAR(2 * h / dl, visible_wavelength_pdf(sample_visible_wavelength(u)), 2e-5);
  }
}

TEST(Spectral, EveryShippedAlbedoRoundTripsUnderTheIlluminant) {
  REQUIRE_DATA();
  const SpectralTransport t(compiled_metals(), nk::test::data_root());
  std::vector<Color> albedos;
  for (const std::string& dir : {kTests + "/../scenes", kTests + "/scenes"})
    for (const auto& f : std::filesystem::directory_iterator(dir))
      if (f.path().extension() == ".json") {
        std::ifstream in(f.path());
        collect_albedos(nlohmann::json::parse(in), albedos);
      }
  albedos.push_back({0.2f, 0.5f, 0.8f});  // the plane below, and saturated ones
  albedos.push_back({0.9f, 0.1f, 0.05f});
  albedos.push_back({0.05f, 0.3f, 0.9f});
  ASSERT_GE(albedos.size(), 10u);
  for (const Color& a : albedos) {
    const RgbSpectrum s = t.reflectance(a);
    const Color back = t.rgb_of(s);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], a[c], 1e-3) << a.r << " " << a.g << " " << a.b;
    for (float x = 0; x <= 1; x += 0.05f) {  // bounded, as a reflectance must be
      const float v = sigmoid((s.c0 * x + s.c1) * x + s.c2);
      EXPECT_TRUE(v >= 0 && v <= 1);
    }
  }
  // An emitter's colour is its RGB, whatever its brightness; RGB (1, 1, 1) emits the illuminant itself.
  for (const Color& e : {Color{17, 12, 4}, Color{32, 32, 32}, Color{0.5f, 2, 9}}) {
    const Color back = t.rgb_of(t.emitter(e));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], e[c], 1e-3 * e[c]);
  }
  const PathSpectrum p = t.path(0.3f);
  const Color white = p.lanes(t.emitter({1, 1, 1}));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(white[i], p.illuminant[i], 1e-6 * p.illuminant[i]);
}

TEST(Spectral, StudioEnvironmentTexelsRoundTripAsEmitters) {
  REQUIRE_DATA();
  // nkenv's studio (blackbody soft boxes, its defaults): every distinct texel's emitter spectrum has the
  // texel's colour, within 1e-3 of its brightest channel.
  const SpectralTransport t(compiled_metals(), nk::test::data_root());
  const nk::WavelengthGrid grid;
  const LatLongImage studio = make_studio(StudioSettings{}, analytic_observer(grid), grid);
  std::map<std::array<float, 3>, int> texels;
  for (size_t k = 0; k + 2 < studio.rgb.size(); k += 3) texels[{studio.rgb[k], studio.rgb[k + 1], studio.rgb[k + 2]}]++;
  ASSERT_GT(texels.size(), 10u);
  double worst = 0;
  for (const auto& [rgb, count] : texels) {
    const Color e{rgb[0], rgb[1], rgb[2]}, back = t.rgb_of(t.emitter(e));
    const float m = std::max({e.r, e.g, e.b});
    for (int c = 0; c < 3; ++c) worst = std::max<double>(worst, std::abs(back[c] - e[c]) / std::max(m, 1e-6f));
  }
  EXPECT_LT(worst, 1e-3) << texels.size() << " distinct texels";
}

TEST(Spectral, WhiteFurnaceIsOneInBothTransports) {
  REQUIRE_DATA();
  // Albedo 1 under RGB (1, 1, 1): every lane is the illuminant at its wavelength, and the film makes it 1.
  const std::string json = nk::test::read_file(kTests + "/scenes/furnace.json");
  const Scene s = spectral_scene(json);
  const Image img = render_scene(s, settings(16, 64));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(img, c, 0, 16), 1.0, 0.01) << "channel " << c;
}

TEST(Spectral, DiffusePlaneReadsItsAlbedoUnderAWhiteEnvironment) {
  REQUIRE_DATA();
  const Scene s = spectral_scene(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 10},
    "environment": [1, 1, 1],
    "objects": [{"type": "quad", "corner": [-5, -5, 0], "u": [10, 0, 0], "v": [0, 10, 0],
                 "material": {"type": "diffuse", "albedo": [0.2, 0.5, 0.8]}}]})");
  const Image img = render_scene(s, settings(16, 64));
  const double expected[3] = {0.2, 0.5, 0.8};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(img, c, 0, 16), expected[c], 0.01) << "channel " << c;
}

TEST(Spectral, SmoothGoldSphereMatchesRgbTransportAtEveryPixel) {
  REQUIRE_DATA();
  // One bounce: the LUT is the spectral integral at that angle, so both transports agree within the noise.
  const std::string json = nk::test::read_file(kTests + "/scenes/mirror_gold.json");
  const Scene rgb = load_scene_text("mirror_gold.json", json, compiled_metals());
  const Scene spec = spectral_scene(json);
  const int n = 12;
  const Image a1 = render_scene(rgb, settings(n, 64, "path", 3)), a2 = render_scene(rgb, settings(n, 64, "path", 4));
  const Image s1 = render_scene(spec, settings(n, 256, "path", 1)),
              s2 = render_scene(spec, settings(n, 256, "path", 2));
  // The noise of the difference of the two means of two, pooled per channel over the image (a per-pixel
  // estimate from two renders has too heavy a tail to test against).
  auto diff = [&](const Image& p, const Image& q, int x, int y, int c) { return p.at(x, y)[c] - q.at(x, y)[c]; };
  double var[3] = {0, 0, 0};
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 3; ++c)
        var[c] += (std::pow(diff(s1, s2, x, y, c), 2) + std::pow(diff(a1, a2, x, y, c), 2)) / 4 / (n * n);
  int outliers = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 3; ++c) {
        const double ms = (s1.at(x, y)[c] + s2.at(x, y)[c]) / 2, ma = (a1.at(x, y)[c] + a2.at(x, y)[c]) / 2;
        if (std::abs(ms - ma) > 4 * std::sqrt(var[c])) ++outliers;
      }
  EXPECT_LE(outliers, n * n * 3 / 50);  // a per-pixel σ from two samples has a heavy tail: allow 2%
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(s1, c, 0, n), mean(a1, c, 0, n), 0.01);
}

// Where the image is linear in F, RGB transport with the LUT (or with the exact integral per walk) is the
// spectral integral too: single-scattering GGX, the Kulla-Conty lobe (nkc's F_ms is per wavelength, then
// integrated) and the random walk against --fresnel spectral's per-wavelength product. A rough gold sphere
// under a white sky then renders the same in both transports, which tests each per-lane term.
TEST(Spectral, RoughGoldMatchesRgbTransportWhereTransportIsLinearInF) {
  REQUIRE_DATA();
  const std::string json = R"({"camera": {"position": [0, 0, 40], "look_at": [0, 0, 0], "fov": 3.2},
    "environment": [1, 1, 1],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"metal": "gold", "roughness": 0.5}}]})";
  for (Multiscatter ms : {Multiscatter::none, Multiscatter::tables, Multiscatter::random_walk}) {
    const FresnelMode f = ms == Multiscatter::random_walk ? FresnelMode::spectral : FresnelMode::lut;
    const Scene rgb = load_scene_text("t.json", json, make_metals("", f, ms, nk::test::data_root()));
    Scene spec = load_scene_text("t.json", json, make_metals("", FresnelMode::lut, ms, nk::test::data_root()));
    enable_spectral_transport(spec, nk::test::data_root());
    const int n = 16;
    const Image a = render_scene(rgb, settings(n, 64, "path", 1)), b = render_scene(spec, settings(n, 256, "path", 2));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mean(b, c, 4, 12), mean(a, c, 4, 12), 0.01) << to_string(ms) << " channel " << c;
  }
}

TEST(Spectral, PeriscopeOfTwoGoldMirrorsGivesTheSpectralClosedForm) {
  REQUIRE_DATA();
  const MetalLibrary lib = compiled_metals();
  const int gold = lib.find("gold");
  ASSERT_GE(gold, 0);
  const auto [lut2, spectral2] = nk::test::periscope_closed_form(lib, gold);

  const Scene rgb = load_scene_text("periscope.json", nk::test::kPeriscope, compiled_metals());
  const Scene spec = spectral_scene(nk::test::kPeriscope);
  const Image a = render_scene(rgb, settings(8, 4)), b = render_scene(spec, settings(8, 1024));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean(a, c, 0, 8), lut2[c], 1e-4) << "channel " << c;
    EXPECT_NEAR(mean(b, c, 0, 8), spectral2[c], 0.004) << "channel " << c;
  }
  // What RGB transport costs here: ΔE00 ≈ 3.1 for gold in sRGB (issue #23's table), measured on the renders.
  const nk::ColorSpace srgb = nk::color_space(lib.color_space());
  EXPECT_NEAR(nk::delta_e_rgb(lut2, spectral2, srgb), 3.1, 0.1);
  const nk::Vec3 ra{mean(a, 0, 0, 8), mean(a, 1, 0, 8), mean(a, 2, 0, 8)},
      rb{mean(b, 0, 0, 8), mean(b, 1, 0, 8), mean(b, 2, 0, 8)};
  EXPECT_NEAR(nk::delta_e_rgb(ra, rb, srgb), 3.1, 0.3);
}

TEST(Spectral, DeterministicForOneAndTwoThreads) {
  REQUIRE_DATA();
  Scene s = default_scene(compiled_metals());
  enable_spectral_transport(s, nk::test::data_root());
  for (const std::string integrator : {"path", "bdpt", "vcm"}) {
    const Image a = render_scene(s, settings(20, 4, integrator, 7, 1)),
                b = render_scene(s, settings(20, 4, integrator, 7, 2));
    EXPECT_EQ(a.rgb, b.rgb) << integrator;
  }
}

// 8 × 8 block means of path tracing and of `other` agree within the noise of four renders each (as
// bdpt_test.cpp's expect_same_image).
void expect_same_image(const Scene& s, int n, int spp_path, int spp_other, const std::string& other) {
  const int b = 8, k = 4;
  std::vector<Image> p, q;
  for (int i = 0; i < k; ++i) {
    p.push_back(render_scene(s, settings(n, spp_path, "path", 1 + i)));
    q.push_back(render_scene(s, settings(n, spp_other, other, 1 + k + i)));
  }
  EXPECT_LT(test::block_chi2(p, q, n, b), 4.0) << other;
}

TEST(Spectral, EveryIntegratorConvergesToTheSameImage) {
  REQUIRE_DATA();
  Scene s = default_scene(compiled_metals());  // diffuse walls, a lamp, rough gold, platinum and copper
  enable_spectral_transport(s, nk::test::data_root());
  expect_same_image(s, 32, 64, 16, "bdpt");
  expect_same_image(s, 32, 64, 32, "path+light");
  expect_same_image(s, 32, 64, 32, "vcm");  // one wavelength set per iteration (vcm.cpp): same limit
}

TEST(Spectral, TheEXRRecordsSpectralTransportAndRgbRendersStayAsTheyWere) {
  RenderRecord r;
  EXPECT_EQ(render_header(4, 4, r).findTypedAttribute<Imf::StringAttribute>("nkrender_transport"), nullptr);
  r.spectral = true;
  const Imf::Header h = render_header(4, 4, r);  // kept: the attribute lives in the header
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>("nkrender_transport");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->value(), "spectral");
}

}  // namespace
}  // namespace nkr
