// nkc report end to end, small: the plots exist, have their size, and hold curves of the channel colours.
#include <gtest/gtest.h>

#include "image_io.h"
#include "test_support.h"

namespace nk {
namespace {

int pixels_near(const std::vector<unsigned char>& rgb, int r, int g, int b) {
  int n = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3)
    n += std::abs(rgb[i] - r) < 30 && std::abs(rgb[i + 1] - g) < 30 && std::abs(rgb[i + 2] - b) < 30;
  return n;
}

TEST(Report, WritesPlotsSwatchesAndPage) {
  REQUIRE_DATA();
  const std::string out = test::scratch_dir("report");
  const std::string cmd = std::string(NKC_EXE) + " report --manifest " + NKC_SOURCE_DIR + "/generated/manifest.json --out " + out +
                          " --swatch-size 24 --swatch-spp 2 > " + out + "/log.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(out + "/log.txt");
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
  EXPECT_EQ(h, 3 * 24 + 8 + 64);
  const std::string page = test::read_file(out + "/index.html");
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(page.find("Palladium"), std::string::npos);
  EXPECT_NE(page.find("Olson, C. G."), std::string::npos);  // gold's citation
}

}  // namespace
}  // namespace nk
