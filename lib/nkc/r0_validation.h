// Data-quality check of a FreeSnell table against its own R(th=0) column: does the file's n, k give the
// reflectance it tabulates? Catches transcription errors and files whose columns come from different sources.
#pragma once
#include <vector>

#include "nk_table.h"
#include "spectral_grid.h"

namespace nk {

struct R0Validation {
  int rows_checked = 0;           // rows with an R(th=0) value inside the integration range
  double max_abs_dr = 0;          // largest |R computed − R tabulated|
  int max_line = 0;               // the line where it occurs
  std::vector<int> warned_lines;  // rows with |ΔR| above the warning threshold
  bool inconsistent = false;      // most rows disagree: n, k are not those of the R column
};

constexpr double kR0WarnThreshold = 0.005;  // the column is rounded to 3 decimals, so 0.0005 is noise

R0Validation validate_r0(const NkTable& t, const WavelengthGrid& grid);

}  // namespace nk
