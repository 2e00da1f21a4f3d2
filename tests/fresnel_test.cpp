#include "fresnel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nk {
namespace {

TEST(Fresnel, NormalIncidenceMatchesHandDerivedValue) {
  // ((0.2 − 1)² + 3²) / ((0.2 + 1)² + 3²) = 9.64 / 10.44
  EXPECT_NEAR(FresnelMedium(0.2, 3.0, 1.0).reflectance(1.0), 9.64 / 10.44, 1e-15);
  EXPECT_NEAR(fresnel_reference(0.2, 3.0, 1.0, 1.0), 9.64 / 10.44, 1e-15);
  // Under water, n0 = 1.33: ((0.2 − 1.33)² + 9) / ((0.2 + 1.33)² + 9) = 10.2769 / 11.3409
  EXPECT_NEAR(FresnelMedium(0.2, 3.0, 1.33).reflectance(1.0), 10.2769 / 11.3409, 1e-14);
  EXPECT_NEAR(fresnel_normal(0.2, 3.0, 1.33), 10.2769 / 11.3409, 1e-14);
}

TEST(Fresnel, GrazingIncidenceReflectsEverything) {
  for (double n : {0.2, 1.5, 3.0})
    for (double k : {0.0, 0.5, 4.0}) {
      EXPECT_NEAR(FresnelMedium(n, k, 1.0).reflectance(0.0), 1.0, 1e-12) << n << " " << k;
      EXPECT_NEAR(fresnel_reference(n, k, 1.0, 1e-9), 1.0, 1e-6) << n << " " << k;
    }
}

TEST(Fresnel, BrewsterAngleHasNoPPolarisedReflection) {
  // At tan θB = n the p wave vanishes and Rs = ((n² − 1)/(n² + 1))², so R = Rs / 2 = (5/13)² / 2 for n = 1.5.
  const double cos_b = std::cos(std::atan(1.5));
  EXPECT_NEAR(FresnelMedium(1.5, 0, 1.0).reflectance(cos_b), 25.0 / 338.0, 1e-14);
  EXPECT_NEAR(fresnel_reference(1.5, 0, 1.0, cos_b), 25.0 / 338.0, 1e-14);
  // A degree away, Rp is no longer zero and R rises above Rs/2.
  const double c1 = std::cos(std::atan(1.5) + M_PI / 180);
  const double s1 = std::sqrt(1 - c1 * c1), ct = std::sqrt(1 - s1 * s1 / 2.25);
  const double rs = std::pow((c1 - 1.5 * ct) / (c1 + 1.5 * ct), 2);
  EXPECT_GT(FresnelMedium(1.5, 0, 1.0).reflectance(c1), rs / 2 + 1e-6);
}

TEST(Fresnel, TotalInternalReflectionInsideGlass) {
  // From glass (n0 = 1.5) into air (n = 1): the critical angle is asin(1/1.5) = 41.81°.
  const double critical = std::asin(1 / 1.5);
  for (double deg : {42.0, 60.0, 89.0}) {
    const double c = std::cos(deg * M_PI / 180);
    EXPECT_NEAR(FresnelMedium(1.0, 0, 1.5).reflectance(c), 1.0, 1e-12) << deg;
    EXPECT_NEAR(fresnel_reference(1.0, 0, 1.5, c), 1.0, 1e-12) << deg;
  }
  EXPECT_LT(FresnelMedium(1.0, 0, 1.5).reflectance(std::cos(critical - 0.05)), 0.5);
  EXPECT_NEAR(FresnelMedium(1.0, 0, 1.5).reflectance(1.0), 0.04, 1e-12);  // (0.5/2.5)²
}

TEST(Fresnel, RealArithmeticMatchesComplexReference) {
  for (double n : {0.05, 0.27, 1.0, 1.5, 4.0})
    for (double k : {0.0, 0.01, 2.0, 7.5})
      for (double n0 : {1.0, 1.33})
        for (int i = 0; i <= 40; ++i) {
          const double c = i / 40.0;
          if (c == 0 && n == n0 && k == 0) continue;  // no interface at all: the reference is 0/0
          EXPECT_NEAR(FresnelMedium(n, k, n0).reflectance(c), fresnel_reference(n, k, n0, c), 1e-12)
              << "n=" << n << " k=" << k << " n0=" << n0 << " cos=" << c;
        }
}

TEST(Fresnel, FortyFiveDegreeIdentityRpEqualsRsSquared) {
  // Abelès: at 45° every interface has Rp = Rs², so R = (Rs + Rs²)/2 (Born & Wolf §1.5.3 problem).
  using C = std::complex<double>;
  const C eta(0.27, 2.8);
  const double c = std::sqrt(0.5);
  const C ct = std::sqrt(1.0 - 0.5 / (eta * eta));
  const double rs = std::norm((c - eta * ct) / (c + eta * ct));
  EXPECT_NEAR(FresnelMedium(0.27, 2.8, 1.0).reflectance(c), (rs + rs * rs) / 2, 1e-13);
}

}  // namespace
}  // namespace nk
