#include "spectral_grid.h"

#include <algorithm>
#include <cstdio>

#include "input_error.h"

namespace nk {

Resampled resample(const NkTable& t, const WavelengthGrid& grid, Interpolation interp, Extrapolation extrap) {
  const double lo = t.min_nm(), hi = t.max_nm();
  // A tolerance of 1e-9 nm absorbs the rounding of unit conversion (e.g. 3.444 eV is 360.0000... nm).
  const double eps = 1e-9;
  if ((lo > grid.start_nm + eps || hi < grid.end_nm - eps) && extrap == Extrapolation::error) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "covers %.2f-%.2f nm but %.0f-%.0f nm is needed (pass --extrapolate clamp to hold the end values)",
                  lo, hi, grid.start_nm, grid.end_nm);
    throw InputError(t.source, 0, msg);
  }
  Resampled out;
  const int n = grid.size();
  out.n.resize(n), out.k.resize(n);
  size_t j = 1;
  for (int i = 0; i < n; ++i) {
    const double l = grid.at(i);
    if (l <= lo || l >= hi) {
      const NkRow& r = l <= lo ? t.rows.front() : t.rows.back();
      out.n[i] = r.n, out.k[i] = r.k;
      if (l < lo - eps || l > hi + eps) ++out.clamped;
      continue;
    }
    while (t.rows[j].wavelength_nm < l) ++j;
    const NkRow &a = t.rows[j - 1], &b = t.rows[j];
    const double u = interp == Interpolation::wavelength
                         ? (l - a.wavelength_nm) / (b.wavelength_nm - a.wavelength_nm)
                         : (1 / l - 1 / a.wavelength_nm) / (1 / b.wavelength_nm - 1 / a.wavelength_nm);
    out.n[i] = a.n + u * (b.n - a.n);
    out.k[i] = a.k + u * (b.k - a.k);
  }
  return out;
}

}  // namespace nk
