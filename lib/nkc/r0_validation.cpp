#include "r0_validation.h"

#include <algorithm>
#include <cmath>

#include "fresnel.h"

namespace nk {

R0Validation validate_r0(const NkTable& t, const WavelengthGrid& grid) {
  R0Validation v;
  for (const NkRow& r : t.rows) {
    if (!r.r0 || r.wavelength_nm < grid.start_nm || r.wavelength_nm > grid.end_nm) continue;
    const double dr = std::abs(fresnel_normal(r.n, r.k) - *r.r0);  // the column is tabulated in vacuum
    ++v.rows_checked;
    if (dr > v.max_abs_dr) v.max_abs_dr = dr, v.max_line = r.line;
    if (dr > kR0WarnThreshold) v.warned_lines.push_back(r.line);
  }
  std::sort(v.warned_lines.begin(), v.warned_lines.end());
  v.inconsistent = v.rows_checked > 0 && 2 * static_cast<int>(v.warned_lines.size()) > v.rows_checked;
  return v;
}

}  // namespace nk
