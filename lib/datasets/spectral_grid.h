// The wavelength grid the colour integral runs on, and n, k resampled onto it.
#pragma once
#include <string>
#include <vector>

#include "nk_table.h"

namespace nk {

struct WavelengthGrid {
  double start_nm = 360, end_nm = 830, step_nm = 1;  // the CIE 1931 table's own range and step
  int size() const { return static_cast<int>((end_nm - start_nm) / step_nm + 0.5) + 1; }
  double at(int i) const { return start_nm + step_nm * i; }
};

enum class Interpolation { wavelength, energy };  // linear in λ, or linear in photon energy hc/λ
enum class Extrapolation { error, clamp };        // clamp: hold the first/last row's n, k

struct Resampled {
  std::vector<double> n, k;  // one per grid point
  int clamped = 0;           // grid points outside the dataset, filled by clamping
};

// Throws InputError naming the file, its range and the range needed when the table does not cover the
// grid and the policy is `error`.
Resampled resample(const NkTable& table, const WavelengthGrid& grid, Interpolation interp, Extrapolation extrap);

}  // namespace nk
