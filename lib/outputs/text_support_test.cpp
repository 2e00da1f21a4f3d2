// The text writers' numbers through std::to_chars must be printf's bytes (generated/ was defined by snprintf).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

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

}  // namespace
}  // namespace nk
