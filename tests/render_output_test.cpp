// What every nkrender command shares: the metals for a Fresnel mode (make_metals), the one writer of a render
// (write_render: every nkrender_* attribute, the PNG converted to sRGB) and the display matrix it uses.
#include <ImfDoubleAttribute.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "cheap_fresnel.h"
#include "color_space.h"
#include "image_io.h"
#include "render_output.h"
#include "test_support.h"

namespace {

using nk::test::ScratchDir;

TEST(DisplayMatrix, IsTheIdentityForSrgbAndMapsAnotherSpacesWhiteToSrgbWhite) {
  const nk::Mat3 id = nk::display_matrix(nk::color_space("srgb"));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(id[r][c], r == c ? 1.0 : 0.0);
  // Bradford maps the source white onto the destination's, and RGB (1, 1, 1) is each space's white.
  for (const std::string name : {"acescg", "rec2020"}) {
    const nk::Vec3 w = nk::mul(nk::display_matrix(nk::color_space(name)), nk::Vec3{1, 1, 1});
    for (double v : w) EXPECT_NEAR(v, 1.0, 1e-12) << name;
  }
  // rec2020 shares sRGB's white: its green primary lies outside sRGB, so it maps to a negative red.
  const nk::Vec3 g = nk::mul(nk::display_matrix(nk::color_space("rec2020")), nk::Vec3{0, 1, 0});
  EXPECT_LT(g[0], 0);
  EXPECT_GT(g[1], 1);
  // display_rgb leaves sRGB alone (bit for bit) and applies the matrix otherwise.
  const std::vector<float> px{0.25f, 0.5f, 0.125f};
  EXPECT_EQ(nk::display_rgb(px, nk::color_space("srgb")), px);
  const nk::Vec3 v = nk::mul(nk::display_matrix(nk::color_space("acescg")), nk::Vec3{0.25, 0.5, 0.125});
  const std::vector<float> out = nk::display_rgb(px, nk::color_space("acescg"));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(out[c], static_cast<float>(v[c]));
}

TEST(FresnelMode, NamesRoundTripAndUnknownNamesListTheTable) {
  for (auto m : {nkr::FresnelMode::lut, nkr::FresnelMode::spectral, nkr::FresnelMode::schlick, nkr::FresnelMode::f82})
    EXPECT_EQ(nkr::fresnel_mode_names().parse(nkr::to_string(m)), m);
  for (auto m : {nkr::Multiscatter::none, nkr::Multiscatter::tables, nkr::Multiscatter::random_walk})
    EXPECT_EQ(nkr::multiscatter_names().parse(nkr::to_string(m)), m);
  EXPECT_EQ(nkr::to_string(nkr::Multiscatter::random_walk), "random-walk");
  try {
    nkr::fresnel_mode_names().parse("phong");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown Fresnel mode 'phong': expected lut, spectral, schlick or f82");
  }
}

TEST(MakeMetals, AppliesEachModeAsTheLibraryFunctionsDo) {
  REQUIRE_DATA();
  using nkr::FresnelMode;
  const nkr::MetalLibrary lut = nkr::make_metals("", FresnelMode::lut, nkr::Multiscatter::tables, "");
  const nkr::MetalLibrary compiled = nkr::compiled_metals();
  ASSERT_EQ(lut.luts.size(), compiled.luts.size());
  EXPECT_EQ(lut.luts[0].rgb, compiled.luts[0].rgb);  // the compiled-in tables themselves
  EXPECT_FALSE(lut.spectral);
  EXPECT_EQ(lut.fresnel_mode, FresnelMode::lut);

  const nkr::MetalLibrary spectral = nkr::make_metals("", FresnelMode::spectral, nkr::Multiscatter::none, "");
  EXPECT_TRUE(spectral.spectral);
  EXPECT_EQ(spectral.exact.size(), spectral.luts.size());
  EXPECT_EQ(spectral.multiscatter, nkr::Multiscatter::none);

  nkr::MetalLibrary by_hand = nkr::compiled_metals();
  nkr::use_cheap_fresnel(by_hand, nkr::CheapFresnel::f82_tint);
  const nkr::MetalLibrary f82 = nkr::make_metals("", FresnelMode::f82, nkr::Multiscatter::tables, "");
  EXPECT_EQ(f82.luts[0].meta.size, nkr::kCheapFresnelNodes);
  for (int i = 0; i < 3 * nkr::kCheapFresnelNodes; i += 97) EXPECT_EQ(f82.luts[0].rgb[i], by_hand.luts[0].rgb[i]);
  EXPECT_EQ(f82.fresnel_mode, FresnelMode::f82);
}

TEST(MakeMetals, TablesWithoutRoughTablesIsAnErrorNamingTheOption) {
  nkr::MetalLibrary lib = nkr::compiled_metals();
  lib.albedo = {};  // as metals compiled before the rough tables existed
  try {
    nkr::set_modes(lib, nkr::FresnelMode::lut, nkr::Multiscatter::tables, "");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--multiscatter tables: the metals have no rough tables"), std::string::npos);
  }
  EXPECT_NO_THROW(nkr::set_modes(lib, nkr::FresnelMode::lut, nkr::Multiscatter::none, ""));
}

std::string attribute(const Imf::Header& h, const char* name) {
  if (const auto* s = h.findTypedAttribute<Imf::StringAttribute>(name)) return s->value();
  if (const auto* i = h.findTypedAttribute<Imf::IntAttribute>(name)) return std::to_string(i->value());
  if (const auto* d = h.findTypedAttribute<Imf::DoubleAttribute>(name)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", d->value());
    return buf;
  }
  return "(missing)";
}

TEST(WriteRender, EveryAttributeAndThePngInSrgb) {
  ScratchDir dir("write_render");
  RenderRecord r;
  r.settings.spp = 7, r.settings.seed = 42, r.settings.sampler = "sobol";
  r.settings.integrator.name = "bdpt";
  r.settings.sampler_options.capitulum = nkr::CapitulumRandomisation::offset;
  r.fresnel = nkr::FresnelMode::schlick, r.multiscatter = nkr::Multiscatter::random_walk, r.color_space = "acescg";
  // One pixel of the acescg white at 0.5 and one of pure acescg green at 0.25.
  const nkr::Image img{2, 1, {0.5f, 0.5f, 0.5f, 0, 0.25f, 0}};
  write_render(dir / "sub/x", img, r);
  Imf::InputFile f((dir / "sub/x.exr").c_str());
  const Imf::Header& h = f.header();
  EXPECT_EQ(attribute(h, "nkrender_color_space"), "acescg (linear)");
  EXPECT_EQ(attribute(h, "nkrender_spp"), "7");
  EXPECT_EQ(attribute(h, "nkrender_seed"), "42");
  EXPECT_EQ(attribute(h, "nkrender_sampler"), "sobol");
  EXPECT_EQ(attribute(h, "nkrender_integrator"), "bdpt");
  EXPECT_EQ(attribute(h, "nkrender_capitulum_randomisation"), "offset");
  EXPECT_EQ(attribute(h, "nkrender_fresnel"), "schlick");
  EXPECT_EQ(attribute(h, "nkrender_multiscatter"), "random-walk");
  int w = 0, hh = 0;
  EXPECT_EQ(nk::read_exr_rgb(dir / "sub/x.exr", w, hh), img.rgb);  // the EXR stays linear acescg
  const std::vector<unsigned char> png = nk::read_png_rgb(dir / "sub/x.png", w, hh);
  ASSERT_EQ(png.size(), 6u);
  const int grey = static_cast<int>(std::lround(255 * nk::srgb_encode(0.5f)));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(png[c], grey, 1) << c;  // white stays white through Bradford
  const nk::Vec3 g = nk::mul(nk::display_matrix(nk::color_space("acescg")), nk::Vec3{0, 0.25, 0});
  EXPECT_EQ(png[3], 0);  // acescg green is outside sRGB: its red is negative, clamped
  EXPECT_NEAR(png[4], std::lround(255 * nk::srgb_encode(static_cast<float>(g[1]))), 1);
  EXPECT_EQ(image_base("out/a.png"), "out/a");
  EXPECT_EQ(image_base("out/a.exr"), "out/a");
  EXPECT_EQ(image_base("out/a"), "out/a");
}

TEST(RenderFor, TheImageEqualsAnSppRenderOfTheSppItReached) {
  // --time renders passes until the time is spent; which spp it reaches depends on the machine, but the image
  // must be exactly the --spp render of that spp (here Sobol, whose point sets depend on the spp, and BDPT,
  // whose splats do too).
  ScratchDir dir("render_for");
  const std::string base = std::string(NKRENDER_EXE) + " -q --width 24 --height 20 --sampler sobol --integrator bdpt";
  std::string out;
  ASSERT_EQ(nk::test::run_capturing(base + " --time 1 -o " + (dir / "timed"), dir, out), 0) << out;
  EXPECT_NE(out.find("passes, the last finished one"), std::string::npos) << out;
  Imf::InputFile f((dir / "timed.exr").c_str());
  const std::string spp = attribute(f.header(), "nkrender_spp");
  EXPECT_EQ(attribute(f.header(), "nkrender_time_budget_s"), "1");
  ASSERT_GT(std::stoi(spp), 1) << "a second is many passes of 480 pixels";
  ASSERT_EQ(nk::test::run_capturing(base + " --spp " + spp + " -o " + (dir / "fixed"), dir, out), 0) << out;
  int w = 0, h = 0;
  const std::vector<float> timed = nk::read_exr_rgb(dir / "timed.exr", w, h),
                           fixed = nk::read_exr_rgb(dir / "fixed.exr", w, h);
  ASSERT_EQ(timed.size(), 24u * 20 * 3);
  EXPECT_EQ(timed, fixed) << spp << " spp";
  // --spp and --time together are an error.
  EXPECT_NE(nk::test::run_capturing(base + " --time 1 --spp 4 -o " + (dir / "both"), dir, out), 0);
  EXPECT_NE(out.find("excludes"), std::string::npos) << out;
}

}  // namespace
