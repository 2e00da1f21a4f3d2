// Row order and defects: either direction is valid; defects outside the range a compile uses are warnings.
#include <gtest/gtest.h>

#include "dataset.h"
#include "input_error.h"
#include "test_support.h"

namespace nk {
namespace {

bool has_warning(const NkTable& t, const std::string& text) {
  for (const auto& w : t.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

std::string error_of(const std::string& path) {
  try {
    load_dataset(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RowOrder, DescendingFreeSnellInNanometresIsReversed) {
  test::ScratchDir dir("desc_nk");
  const NkTable t = load_dataset(test::write_file(dir, "d.nk", ";S\n nm n k\n900 0.2 5.0\n600 0.3 3.0\n300 1.5 1.9\n"));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(t.rows[0].wavelength_nm, 300);
  EXPECT_DOUBLE_EQ(t.rows[0].n, 1.5);
  EXPECT_EQ(t.rows[0].line, 5);
  EXPECT_DOUBLE_EQ(t.rows[2].k, 5.0);
  EXPECT_TRUE(t.warnings.empty());
}

TEST(RowOrder, DescendingYamlIsReversed) {
  test::ScratchDir dir("desc_yml");
  const NkTable t = load_dataset(test::write_file(
      dir, "d.yml",
      "DATA:\n  - type: tabulated nk\n    data: |\n        0.9 0.2 5.0\n        0.6 0.3 3.0\n        0.3 1.5 1.9\n"));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(t.rows[0].wavelength_nm, 300);
  EXPECT_EQ(t.rows[0].line, 6);
  EXPECT_DOUBLE_EQ(t.rows[2].wavelength_nm, 900);
}

// Rows at 2000 nm and beyond: the row at 1000 nm is the last one interpolation touches (beyond 830 nm).
const char* kFarRows = ";S\n nm n k\n300 1.5 1.9\n600 0.3 3.0\n1000 0.2 5.0\n";

TEST(RowOrder, TypoFarOutsideTheVisibleIsDroppedWithAWarning) {
  test::ScratchDir dir("typo_far");
  const NkTable t =
      load_dataset(test::write_file(dir, "t.nk", std::string(kFarRows) + "3000 1 9\n2500 1 8\n3100 1 10\n"));
  ASSERT_EQ(t.rows.size(), 5u);  // 2500 nm (line 7) dropped
  EXPECT_DOUBLE_EQ(t.rows[4].wavelength_nm, 3100);
  EXPECT_TRUE(
      has_warning(t, "t.nk:7: wavelength 2500 nm out of order after 3000 nm on line 6, outside the 360-830 nm"));
}

TEST(RowOrder, ExactRepeatIsDroppedWithAWarning) {
  test::ScratchDir dir("repeat");
  const NkTable t =
      load_dataset(test::write_file(dir, "r.nk", ";S\n nm n k\n300 1.5 1.9\n600 0.3 3.0\n600 0.3 3.0\n1000 0.2 5.0\n"));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_TRUE(has_warning(t, "r.nk:5: repeats line 4 exactly"));
}

TEST(RowOrder, DefectInsideTheUsedRangeIsAnError) {
  test::ScratchDir dir("typo_in");
  EXPECT_NE(
      error_of(test::write_file(dir, "a.nk", ";S\n nm n k\n300 1.5 1.9\n600 0.3 3.0\n500 0.3 3.0\n1000 0.2 5.0\n"))
          .find("a.nk:5: wavelength 500 nm out of order after 600 nm on line 4: rows must be strictly monotonic"),
      std::string::npos);
  // The nearest row beyond 830 nm is used by interpolation: a conflict with it is an error too.
  EXPECT_NE(error_of(test::write_file(dir, "b.nk", std::string(kFarRows) + "900 0.2 4.0\n2000 1 1\n")).find("b.nk:6:"),
            std::string::npos);
  EXPECT_NE(error_of(test::write_file(dir, "c.nk", ";S\n nm n k\n300 1.5 1.9\n600 0.3 -3.0\n1000 0.2 5.0\n"))
                .find("c.nk:4: k must be non-negative"),
            std::string::npos);
}

TEST(RowOrder, NegativeKFarOutsideIsDropped) {
  test::ScratchDir dir("negk_far");
  const NkTable t = load_dataset(test::write_file(dir, "n.nk", std::string(kFarRows) + "5000 3 -0.1\n"));
  EXPECT_EQ(t.rows.size(), 3u);
  EXPECT_TRUE(has_warning(t, "n.nk:6: k must be non-negative (absorption), got -0.1 at 5000 nm, outside"));
}

// The database's own defects (../shared/data/README.md), each at the line the README names.
TEST(RowOrder, RealDatabaseDefectsAreWarnings) {
  REQUIRE_DATA();
  const NkTable fe2o3 = load_dataset(test::data("nk/refractiveindex/Fe2O3-Querry-o.yml"));
  EXPECT_TRUE(
      has_warning(fe2o3, "Fe2O3-Querry-o.yml:386: wavelength 3691.1 nm out of order after 3876 nm on line 385"));
  EXPECT_TRUE(has_warning(fe2o3, "k must be non-negative, got -0.074"));
  EXPECT_TRUE(has_warning(load_dataset(test::data("nk/refractiveindex/Fe3O4-Querry.yml")),
                          "Fe3O4-Querry.yml:295: wavelength 2890.2 nm"));
  EXPECT_TRUE(has_warning(load_dataset(test::data("nk/refractiveindex/Nb-Weaver.yml")),
                          "Nb-Weaver.yml:154: repeats line 153 exactly"));
}

}  // namespace
}  // namespace nk
