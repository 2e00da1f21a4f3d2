// Coated metals through the whole chain: the shipped film tables, their lookup in the generated contract,
// the renderer's LUT against its spectral (exact Airy) mode, and scene-file errors.
#include <gtest/gtest.h>

#include <cmath>

#include "ciede2000.h"
#include "input_error.h"
#include "metals.h"
#include "renderer.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

// nklut::lookup_film (float, as a user's renderer runs it) against the exact integral, at random points of
// every shipped coated metal: within the ΔE00 0.5 that nkc chose the entry counts for.
TEST(Film, ShippedTablesInterpolateWithinHalfADeltaE) {
  REQUIRE_DATA();
  MetalLibrary lib = compiled_metals();
  enable_spectral_fresnel(lib, "");
  const nk::ColorSpace srgb = nk::color_space("srgb");
  uint64_t state = 99;
  auto next = [&] {
    return static_cast<float>(((state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 40) * 0x1p-24);
  };
  int coated = 0;
  for (size_t m = 0; m < lib.luts.size(); ++m) {
    const nklut::FilmLut* f = lib.luts[m].film;
    if (!f) continue;
    ++coated;
    double worst = 0;
    for (int k = 0; k < 150; ++k) {
      const float mu = next(), d = static_cast<float>(f->d_min_nm + (f->d_max_nm - f->d_min_nm) * next());
      const nklut::Rgb a = nklut::lookup_film(*f, mu, d);
      const auto b = lib.exact[m].film_rgb(mu, d);
      worst = std::max(worst, nk::delta_e_rgb({a.r, a.g, a.b}, b, srgb));
    }
    EXPECT_LT(worst, 0.5) << lib.luts[m].meta.name;
    // The d = d_min row is the bare metal when the range starts at 0: the film's table meets the bare LUT.
    if (f->d_min_nm == 0) {
      const nklut::Rgb bare = nklut::lookup(lib.luts[m], 1.0f), film0 = nklut::lookup_film(*f, 1.0f, 0.0f);
      EXPECT_NEAR(bare.r, film0.r, 1e-6f) << lib.luts[m].meta.name;
      EXPECT_NEAR(bare.b, film0.b, 1e-6f) << lib.luts[m].meta.name;
    }
  }
  EXPECT_EQ(coated, 5);  // anodised titanium, tantalum, aluminium, heat-tinted iron, silica on silver
}

Scene scene_with(const std::string& material, MetalLibrary lib) {
  nk::test::ScratchDir dir("film_scene");
  const std::string path = nk::test::write_file(dir, "s.json",
                                                R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30},
    "environment": [1, 1, 1], "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": )" +
                                                    material + "}]}");
  return load_scene_file(path, std::move(lib));
}

TEST(Film, LutRenderMatchesTheSpectralAirySum) {
  REQUIRE_DATA();
  MetalLibrary spectral = compiled_metals();
  enable_spectral_fresnel(spectral, "");
  const std::string m =
      R"({"metal": "anodised_titanium", "film_ramp": {"from": [-1, 0, 0], "to": [1, 0, 0], "thickness_nm": [0, 300]}})";
  RenderSettings rs;
  rs.width = rs.height = 24, rs.spp = 2, rs.integrator.max_depth = 1;
  RenderStats stats;
  const Image a = render(scene_with(m, compiled_metals()), rs, stats),
              b = render(scene_with(m, std::move(spectral)), rs, stats);
  const nk::ColorSpace srgb = nk::color_space("srgb");
  double worst = 0, spread = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const V3 p = a.at(x, y), q = b.at(x, y);
      worst = std::max(worst, nk::delta_e_rgb({p.x, p.y, p.z}, {q.x, q.y, q.z}, srgb));
      spread =
          std::max(spread, nk::delta_e_rgb({p.x, p.y, p.z}, {a.at(12, 12).x, a.at(12, 12).y, a.at(12, 12).z}, srgb));
    }
  EXPECT_LT(worst, 0.5);
  EXPECT_GT(spread, 20);  // the ramp really shows the interference colours
}

TEST(Film, SceneErrorsNameTheField) {
  auto error_of = [](const std::string& material) {
    try {
      scene_with(material, compiled_metals());
    } catch (const nk::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"metal": "gold", "film_nm": 100})").find("objects[0].material.metal: 'gold' has no film"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"metal": "anodised_titanium", "film_nm": 400})")
                .find("film_nm: expected a thickness in the compiled range"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          R"({"metal": "anodised_titanium", "film_ramp": {"from": [0, 0, 0], "to": [0, 0, 0], "thickness_nm": [0, 10]}})")
          .find("film_ramp.to: expected a point other than 'from'"),
      std::string::npos);
}

}  // namespace
}  // namespace nkr
