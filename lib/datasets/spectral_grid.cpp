#include "spectral_grid.h"

#include <fmt/format.h>

#include <algorithm>

#include "input_error.h"
#include "interpolate.h"

namespace nk {

Resampled resample(const NkTable& t, const WavelengthGrid& grid, Interpolation interp, Extrapolation extrap) {
  const double lo = t.min_nm(), hi = t.max_nm();
  // A tolerance of 1e-9 nm absorbs the rounding of unit conversion (e.g. 3.444 eV is 360.0000... nm).
  const double eps = 1e-9;
  if ((lo > grid.start_nm + eps || hi < grid.end_nm - eps) && extrap == Extrapolation::error)
    throw InputError(t.source, 0,
                     fmt::format("covers {:.2f}-{:.2f} nm but {:.0f}-{:.0f} nm is needed (pass --extrapolate clamp to "
                                 "hold the end values)",
                                 lo, hi, grid.start_nm, grid.end_nm));
  std::vector<double> wl, n, k;
  for (const NkRow& r : t.rows) wl.push_back(r.wavelength_nm), n.push_back(r.n), k.push_back(r.k);
  Resampled out;
  out.n.resize(grid.size()), out.k.resize(grid.size());
  for (int i = 0; i < grid.size(); ++i) {
    const double l = grid.at(i);
    if (l <= lo || l >= hi) {
      const NkRow& r = l <= lo ? t.rows.front() : t.rows.back();
      out.n[i] = r.n, out.k[i] = r.k;
      if (l < lo - eps || l > hi + eps) ++out.clamped;
      continue;
    }
    Bracket b = bracket(wl, l);
    if (interp == Interpolation::energy)  // the same interval, the fraction along it in photon energy ∝ 1/λ
      b.u = (1 / l - 1 / wl[b.i - 1]) / (1 / wl[b.i] - 1 / wl[b.i - 1]);
    out.n[i] = lerp(n, b);
    out.k[i] = lerp(k, b);
  }
  return out;
}

}  // namespace nk
