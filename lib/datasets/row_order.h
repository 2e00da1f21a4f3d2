// Putting a table's rows in ascending wavelength order, and what to do with the rows that break it.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace nk {

// The wavelengths every compile needs (the CIE table's range): defects beyond them, and beyond the rows
// interpolation touches at their ends, cost the compile nothing.
constexpr double kNeededLoNm = 360, kNeededHiNm = 830;

struct RowKey {
  double nm;           // the row's wavelength
  int line;            // in the source file
  std::string defect;  // what is wrong with the row's values (e.g. a negative k); empty if nothing
};

// The indices of `rows` to keep, ascending in wavelength. Rows strictly monotonic in either direction
// are valid (a descending file is reversed). An exact repeat of a row (`same` says whether two rows' values
// are equal) is dropped with a warning. A row that breaks the order (a typo, or the same wavelength with
// other values) is dropped with a warning when neither it nor the row it conflicts with is one the compile
// uses (inside [lo, hi] nm or the nearest row beyond either end); otherwise it is an InputError naming the
// file and the line. A row with a `defect` follows the same rule. Warnings name the file and the line too.
std::vector<size_t> monotonic_rows(const std::string& file, const std::vector<RowKey>& rows,
                                   const std::function<bool(size_t, size_t)>& same, std::vector<std::string>& warnings,
                                   double lo = kNeededLoNm, double hi = kNeededHiNm);

}  // namespace nk
