#include "ciede2000.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace nk {
namespace {

// The 34 test pairs of Sharma, Wu & Dalal (2005), Table 1: L*a*b* of both samples and ΔE00.
const double kPairs[34][7] = {
    {50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
    {50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615},
    {50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412},
    {50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669},
    {50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461},
    {50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065},
    {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
    {50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977},
    {50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030},
    {50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000},
    {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
    {63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630},
    {61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731},
    {35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645},
    {22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373},
    {36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146},
    {90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441},
    {90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381},
    {6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377},
    {2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082},
};

TEST(Ciede2000, SharmaWuDalalTestPairs) {
  for (int i = 0; i < 34; ++i) {
    const Lab a{kPairs[i][0], kPairs[i][1], kPairs[i][2]}, b{kPairs[i][3], kPairs[i][4], kPairs[i][5]};
    EXPECT_NEAR(ciede2000(a, b), kPairs[i][6], 5e-5) << "pair " << i + 1;
    EXPECT_NEAR(ciede2000(b, a), kPairs[i][6], 5e-5) << "pair " << i + 1 << " reversed";
  }
}

TEST(Ciede2000, BoundIsAboveEveryDifference) {
  // The bound against ΔE00 on the published pairs (both orders), and on random pairs from near-neutral to
  // saturated, near and far apart, across the hue discontinuity (opposite hues) and with a zero chroma. It is
  // also not loose beyond its derivation: on a pure lightness difference in mid-grey, S_L = 1 and ΔE00 = |ΔL|.
  for (int i = 0; i < 34; ++i) {
    const Lab a{kPairs[i][0], kPairs[i][1], kPairs[i][2]}, b{kPairs[i][3], kPairs[i][4], kPairs[i][5]};
    EXPECT_LE(ciede2000(a, b), ciede2000_bound(a, b)) << "pair " << i + 1;
    EXPECT_LE(ciede2000(b, a), ciede2000_bound(b, a)) << "pair " << i + 1;
  }
  uint64_t s = 12345;
  auto u = [&] {  // splitmix64 in [0, 1)
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  double tightest = 0;
  for (int n = 0; n < 300000; ++n) {
    const double c = std::pow(10.0, 4 * u() - 2), h = 2 * M_PI * u();
    const Lab a{100 * u(), c * std::cos(h), c * std::sin(h)};
    const double r = std::pow(10.0, 4 * u() - 3), k = n % 3;
    Lab b{a.l + r * (2 * u() - 1), a.a + r * (2 * u() - 1), a.b + r * (2 * u() - 1)};
    if (k == 1) b = Lab{a.l + r * (2 * u() - 1), -a.a * u(), -a.b * u()};  // opposite hue, near 180° apart
    if (n % 101 == 0) b.a = b.b = 0;                                         // neutral
    const double e = ciede2000(a, b), bound = ciede2000_bound(a, b);
    ASSERT_LE(e, bound) << a.l << " " << a.a << " " << a.b << " / " << b.l << " " << b.a << " " << b.b;
    tightest = std::max(tightest, e / bound);
  }
  EXPECT_GT(tightest, 0.9);  // some pair comes within 10% of the bound
  EXPECT_NEAR(ciede2000({49.5, 0, 0}, {50.5, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(ciede2000_bound({49.5, 0, 0}, {50.5, 0, 0}), 1.0, 1e-8);
}

TEST(Ciede2000, WhiteIsLightnessHundredAndIdenticalColoursDoNotDiffer) {
  const ColorSpace s = color_space("srgb");
  const Lab w = xyz_to_lab(mul(rgb_to_xyz(s), Vec3{1, 1, 1}), xyz_from_chromaticity(s.white));
  EXPECT_NEAR(w.l, 100, 1e-9);
  EXPECT_NEAR(w.a, 0, 1e-9);
  EXPECT_NEAR(w.b, 0, 1e-9);
  EXPECT_EQ(delta_e_rgb({0.9, 0.6, 0.3}, {0.9, 0.6, 0.3}, s), 0.0);
  EXPECT_GT(delta_e_rgb({0.9, 0.6, 0.3}, {0.9, 0.6, 0.31}, s), 0.1);
}

}  // namespace
}  // namespace nk
