// nkc report: its parts one by one (the plotting, the labelled sheet, the crop grid, the manifest's metals),
// then one small end-to-end run over a two-metal catalog compiled into the scratch folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "gnuplot.h"
#include "image_compare.h"
#include "image_io.h"
#include "metal_library.h"
#include "test_support.h"

namespace nk {
namespace {

int pixels_near(const std::vector<unsigned char>& rgb, int r, int g, int b) {
  int n = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3)
    n += std::abs(rgb[i] - r) < 30 && std::abs(rgb[i + 1] - g) < 30 && std::abs(rgb[i + 2] - b) < 30;
  return n;
}

TEST(ReportParts, GnuplotDrawsCurvesInTheirColoursAtTheAskedSize) {
  const test::ScratchDir dir("report_plot");
  const std::string png = dir / "plot.png";
  nkr::run_gnuplot("set terminal pngcairo size 320,200\nset output '" + png +
                   "'\nset xrange [0:1]\n"
                   "plot x with lines lw 2.5 lc rgb '#d62728', 1 - x with lines lw 2.5 lc rgb '#1f77b4'\n");
  int w, h;
  const auto rgb = read_png_rgb(png, w, h);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 200);
  EXPECT_GT(pixels_near(rgb, 0xd6, 0x27, 0x28), 200);
  EXPECT_GT(pixels_near(rgb, 0x1f, 0x77, 0xb4), 200);
  EXPECT_LT(pixels_near(rgb, 0x2c, 0xa0, 0x2c), 10);  // no green curve was asked for
}

TEST(ReportParts, GnuplotsComplaintIsAnError) {
  try {
    nkr::run_gnuplot("plot no_such_function(x)\n");
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot failed"), std::string::npos) << e.what();
  }
}

TEST(ReportParts, LabelledSheetAddsTheBandAboveTheImage) {
  const test::ScratchDir dir("report_label");
  const int w = 40, h = 20;
  std::vector<float> grey(static_cast<size_t>(w) * h * 3, 0.5f);
  write_png_srgb(dir / "in.png", w, h, grey);
  nkr::label_image(dir / "in.png", dir / "out.png", w, h, 64, 2, {"Gold\nmax 1e-05", "Copper"});
  int ow, oh;
  const auto rgb = read_png_rgb(dir / "out.png", ow, oh);
  EXPECT_EQ(ow, w);
  EXPECT_EQ(oh, h + 64);
  // The image sits below the band, unchanged: sRGB-encoded 0.5 is 188.
  const size_t below = (static_cast<size_t>(oh - 5) * ow + ow / 2) * 3;
  EXPECT_NEAR(rgb[below], 188, 2);
  EXPECT_GT(pixels_near(rgb, 255, 255, 255), 5);  // white label text in the band
}

TEST(ReportParts, CropGridPutsTheSameCropOfEachImageSideBySide) {
  nkr::Image a{4, 4, std::vector<float>(48, 0.25f)}, b{4, 4, std::vector<float>(48, 0.75f)};
  const nkr::Image g = nkr::crop_grid({&a, &b}, {1, 1, 2, 2}, 2, 3);
  EXPECT_EQ(g.width, 2 * 2 * 2 + 3);
  EXPECT_EQ(g.height, 4);
  EXPECT_EQ(g.at(0, 0).x, 0.25f);
  EXPECT_EQ(g.at(4, 0).x, 0.0f);  // the gap is black
  EXPECT_EQ(g.at(7, 3).x, 0.75f);
}

// The report's end to end run, small: two metals compiled into the scratch folder, then the report of
// that manifest. It rebuilds each metal's n, k and spectral truth from the manifest's own recipe.
TEST(Report, TwoMetalCatalogEndToEnd) {
  REQUIRE_DATA();
  const test::ScratchDir dir("report");
  test::write_file(dir, "catalog.json", R"({"materials": [
    {"name": "gold", "display_name": "Gold", "dataset": "nk/freesnell/au.nk"},
    {"name": "copper", "display_name": "Copper", "dataset": "nk/freesnell/cu.nk"}]})");
  const std::string compile = std::string(NKC_EXE) + " compile --catalog " + dir / "catalog.json" + " --cie " +
                              NKC_SOURCE_DIR + "/cie/catalog.json --angles 256 --out " + dir / "lut" + " > " +
                              dir / "compile.txt" + " 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << test::read_file(dir / "compile.txt");
  const std::string out = dir / "report";
  const std::string cmd = std::string(NKC_EXE) + " report --manifest " + dir / "lut/manifest.json" + " --out " + out +
                          " --swatch-size 24 --swatch-spp 2 > " + dir / "report.txt" + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir / "report.txt");
  EXPECT_NE(test::read_file(dir / "report.txt").find("nkc report: 2 materials"), std::string::npos)
      << test::read_file(dir / "report.txt");
  int w, h;
  const auto plot = read_png_rgb(out + "/gold_reflectance.png", w, h);
  EXPECT_EQ(w, 720);
  EXPECT_EQ(h, 420);
  // The exact curves are drawn 2.5 px wide in #d62728, #2ca02c, #1f77b4: hundreds of pixels each.
  EXPECT_GT(pixels_near(plot, 0xd6, 0x27, 0x28), 500);
  EXPECT_GT(pixels_near(plot, 0x2c, 0xa0, 0x2c), 500);
  EXPECT_GT(pixels_near(plot, 0x1f, 0x77, 0xb4), 500);
  const auto nk_plot = read_png_rgb(out + "/copper_nk.png", w, h);
  EXPECT_EQ(w, 720);
  EXPECT_GT(pixels_near(nk_plot, 0x94, 0x67, 0xbd), 300);  // n
  EXPECT_GT(pixels_near(nk_plot, 0xff, 0x7f, 0x0e), 300);  // k
  read_png_rgb(out + "/swatches.png", w, h);
  EXPECT_EQ(w, 2 * 24 + 4);       // two swatches, 4 px apart
  EXPECT_EQ(h, 3 * 24 + 8 + 64);  // LUT, spectral and difference rows under the label band
  EXPECT_FALSE(std::filesystem::exists(out + "/swatches_unlabelled.png"));
  const std::string page = test::read_file(out + "/index.html");
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(page.find(": 2 materials, 256 angles"), std::string::npos);
  EXPECT_NE(page.find("Copper"), std::string::npos);
  EXPECT_NE(page.find("Olson, C. G."), std::string::npos);  // gold's citation
  // The table quotes the manifest's F0, to three decimals.
  const auto manifest = nlohmann::json::parse(test::read_file(dir / "lut/manifest.json"));
  char f0[64];
  const auto& g = manifest["materials"][0]["f0"];
  std::snprintf(f0, sizeof f0, "%.3f, %.3f, %.3f", g[0].get<double>(), g[1].get<double>(), g[2].get<double>());
  EXPECT_NE(page.find(f0), std::string::npos) << f0;
}

// nkc film-report, small: one coated and one bare metal compiled into the scratch folder, a coarse thickness
// axis. The ramps' exact band at d = 0 is the bare substrate's F0 as the manifest records it.
TEST(FilmReport, OneCoatedMetalEndToEnd) {
  REQUIRE_DATA();
  const test::ScratchDir dir("film_report");
  test::catalog_of(dir, {"gold", "heat_tinted_iron"});
  const std::string compile = std::string(NKC_EXE) + " compile --catalog " + dir / "catalog.json" + " --cie " +
                              NKC_SOURCE_DIR + "/cie/catalog.json --angles 64 --out " + dir / "lut" + " > " +
                              dir / "compile.txt" + " 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << test::read_file(dir / "compile.txt");
  const std::string out = dir / "film";
  const std::string cmd = std::string(NKC_EXE) + " film-report --manifest " + dir / "lut/manifest.json" + " --out " +
                          out + " --d-step 20 --ramp-width 40 > " + dir / "film.txt" + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir / "film.txt");
  EXPECT_NE(test::read_file(dir / "film.txt").find("nkc film-report: 1 coated materials"), std::string::npos)
      << test::read_file(dir / "film.txt");

  int w, h;
  read_png_rgb(out + "/film_ramps.png", w, h);
  EXPECT_EQ(w, 1000);
  const auto plot = read_png_rgb(out + "/film_shortcuts.png", w, h);
  EXPECT_EQ(w, 1200);
  EXPECT_GT(pixels_near(plot, 0xd6, 0x27, 0x28), 300);  // the three-wavelength curves
  EXPECT_GT(pixels_near(plot, 0x94, 0x67, 0xbd), 100);  // F82-tint, at 60° only

  const std::vector<float> ramps = read_exr_rgb(out + "/film_ramps.exr", w, h);
  ASSERT_EQ(w, 40);
  ASSERT_EQ(h, 6);  // LUT, exact, ΔE00 at 0° and at 60°
  const auto manifest = nlohmann::json::parse(test::read_file(dir / "lut/manifest.json"));
  const auto& f0 = manifest["materials"][1]["f0"];
  ASSERT_EQ(manifest["materials"][1]["name"], "heat_tinted_iron");
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(ramps[static_cast<size_t>(w) * 3 + c], f0[c].get<double>(), 1e-6) << c;
  for (int x = 0; x < w; ++x)
    EXPECT_LT(ramps[(static_cast<size_t>(2) * w + x) * 3], 0.5) << "the LUT's own target, at d index " << x;

  const std::string csv = test::read_file(out + "/film_shortcuts.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'),
            3 + 2 * 51);  // two comment lines, a header, 0-1000 nm every 20 at 0° and 60°
  const std::string md = test::read_file(out + "/film_report.md");
  EXPECT_NE(md.find("| heat_tinted_iron | 60° | F82-tint |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| heat_tinted_iron | 0° | F82-tint |"), std::string::npos)
      << "exact at normal incidence by construction: not a finding";
  EXPECT_EQ(md.find("gold"), std::string::npos);
}

TEST(FilmReport, AManifestWithoutCoatingsIsAnError) {
  REQUIRE_DATA();
  const test::ScratchDir dir("film_report_bare");
  test::catalog_of(dir, {"gold"});
  const std::string compile = std::string(NKC_EXE) + " compile --catalog " + dir / "catalog.json" + " --cie " +
                              NKC_SOURCE_DIR + "/cie/catalog.json --angles 64 --out " + dir / "lut" + " > " +
                              dir / "compile.txt" + " 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << test::read_file(dir / "compile.txt");
  const std::string cmd = std::string(NKC_EXE) + " film-report --manifest " + dir / "lut/manifest.json" + " --out " +
                          dir / "film" + " > " + dir / "film.txt" + " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string said = test::read_file(dir / "film.txt");
  EXPECT_NE(said.find("manifest.json: materials: no coated material"), std::string::npos) << said;
}

}  // namespace
}  // namespace nk
