#include "r0_validation.h"

#include <gtest/gtest.h>

#include "dataset.h"
#include "test_support.h"

namespace nk {
namespace {

// Computed normal-incidence reflectance against each file's own R(th=0) column, inside 360-830 nm.
TEST(R0Column, MetalsAgreeWithTheirTabulatedReflectance) {
  REQUIRE_DATA();
  for (const char* m : {"ag", "al", "cu", "cr", "fe", "ni", "ti", "w"}) {
    const R0Validation v =
        validate_r0(load_dataset(test::data(std::string("nk/freesnell/") + m + ".nk")), WavelengthGrid{});
    EXPECT_GE(v.rows_checked, 5) << m;
    EXPECT_LT(v.max_abs_dr, 0.0025) << m << " at line " << v.max_line;
    EXPECT_FALSE(v.inconsistent) << m;
  }
  const R0Validation au = validate_r0(load_dataset(test::data("nk/freesnell/au.nk")), WavelengthGrid{});
  EXPECT_LT(au.max_abs_dr, 0.005);
  EXPECT_GT(au.max_abs_dr, 0.0025);  // gold's column is the loosest of the shipped metals
  EXPECT_TRUE(au.warned_lines.empty());
}

TEST(R0Column, ZirconiumIsReportedInconsistent) {
  REQUIRE_DATA();
  const R0Validation v = validate_r0(load_dataset(test::data("nk/freesnell/zr.nk")), WavelengthGrid{});
  EXPECT_TRUE(v.inconsistent);
  EXPECT_GT(v.max_abs_dr, 0.1);
  EXPECT_GT(2 * v.warned_lines.size(), static_cast<size_t>(v.rows_checked));
}

TEST(R0Column, OneBadRowIsAWarningNotAnInconsistency) {
  const test::ScratchDir dir("r0");
  // n = 0.2, k = 3: R = 0.9234; the third row's column says 0.90.
  const std::string p = test::write_file(
      dir, "m.nk", ";S\n nm n k R(th=0)\n400 0.2 3 0.923\n500 0.2 3 0.923\n600 0.2 3 0.900\n700 0.2 3 0.923\n");
  const R0Validation v = validate_r0(load_dataset(p), WavelengthGrid{});
  EXPECT_EQ(v.rows_checked, 4);
  ASSERT_EQ(v.warned_lines, std::vector<int>{5});
  EXPECT_NEAR(v.max_abs_dr, 9.64 / 10.44 - 0.9, 1e-12);
  EXPECT_FALSE(v.inconsistent);
}

}  // namespace
}  // namespace nk
