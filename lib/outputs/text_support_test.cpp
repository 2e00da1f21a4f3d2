// The text writers' numbers through std::to_chars must be printf's bytes (generated/ was defined by snprintf).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "text_support.h"

namespace nk {
namespace {

std::string printf_of(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

TEST(TextSupport, NumIsPrintfForEveryFormatTheWritersUse) {
  std::vector<double> values{0.0,    -0.0,  1.0, 0.1, 1e-5, 9.9999999995e-5, 123456789.0, 1e21, -2.5e-300,
                             5e-324, 1e300, 0.5, 2.5, 1e-4, 999999.5,        0.0009765625};
  uint64_t s = 0x9e3779b97f4a7c15ull;  // splitmix64: reproducible doubles of every exponent and float32 values
  for (int i = 0; i < 20000; ++i) {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    double d;
    std::memcpy(&d, &z, sizeof d);
    if (!std::isfinite(d)) continue;
    values.push_back(d);
    values.push_back(static_cast<float>(static_cast<double>(z >> 11) * 0x1.0p-53 * 2 - 0.5));
  }
  for (const char* f : {"%.9g", "%.10g", "%.17g", "%g", "%.3f"})
    for (double v : values) {
      if (std::strcmp(f, "%.3f") == 0 && std::fabs(v) > 1e30) continue;  // printf's 300-digit integers: not used
      ASSERT_EQ(num(f, v), printf_of(f, v)) << f << " " << printf_of("%a", v);
    }
  std::string out;
  append_floats(out, {0.25, 1.0 / 3, -2e-7}, ",");
  EXPECT_EQ(out, "0.25,0.333333343,-2.00000002e-07");  // float32, %.9g
}

// The integer %.9g of float32 against printf: every 997th float32 from below 1e-4 to above 1e6 (both signs), and
// the floats next to every power of ten and every rounding boundary of the range's ends.
TEST(TextSupport, Float9IsPrintf) {
  uint32_t lo, hi;
  const float flo = 5e-5f, fhi = 2e6f;
  std::memcpy(&lo, &flo, sizeof lo), std::memcpy(&hi, &fhi, sizeof hi);
  std::vector<float> values;
  for (uint32_t b = lo; b < hi; b += 997) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    values.push_back(f);
  }
  for (double p = 1e-5; p < 1e7; p *= 10)
    for (float f = std::nextafter(static_cast<float>(p), 0.0f), k = 0; k < 5; ++k, f = std::nextafter(f, 1e30f))
      values.push_back(f);
  for (float f : {1e-4f, 1e6f, 9.99999975e-05f, 999999.9375f, 0.5f, 1.0f, 0.25f, 0.125f, 3.0f}) values.push_back(f);
  long fast = 0;
  for (float f : values)
    for (float v : {f, -f}) {
      std::string out;
      if (append_float9(out, v)) {
        ++fast;
        ASSERT_EQ(out, printf_of("%.9g", v)) << printf_of("%a", v);
      } else {
        ASSERT_TRUE(out.empty());
        ASSERT_FALSE(std::fabs(v) >= 1e-4 && std::fabs(v) < 1e6 && std::fabs(v) >= 1e-4f) << printf_of("%a", v);
      }
    }
  EXPECT_GT(fast, 500000);
}

}  // namespace
}  // namespace nk
