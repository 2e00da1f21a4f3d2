#include "dispersion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "data_path.h"
#include "dataset.h"

namespace nkr {
namespace {

// n at nm from the table's rows (ascending; nm within them), linearly interpolated.
double n_at(const nk::NkTable& t, double nm) {
  const auto& r = t.rows;
  const auto hi =
      std::lower_bound(r.begin(), r.end(), nm, [](const nk::NkRow& row, double x) { return row.wavelength_nm < x; });
  if (hi == r.begin()) return hi->n;
  if (hi == r.end()) return r.back().n;
  const auto lo = hi - 1;
  const double s = (nm - lo->wavelength_nm) / (hi->wavelength_nm - lo->wavelength_nm);
  return lo->n + s * (hi->n - lo->n);
}

}  // namespace

float DielectricIor::at(float nm) const {
  const float t = std::clamp(nm - static_cast<float>(kDispersionMinNm), 0.0f, static_cast<float>(n.size() - 1));
  const size_t i = std::min(static_cast<size_t>(t), n.size() - 2);
  return n[i] + (t - static_cast<float>(i)) * (n[i + 1] - n[i]);
}

DielectricIor load_dielectric_ior(const std::string& file, const std::vector<std::string>& roots) {
  const std::string path = nk::resolve_data_file(file, roots);
  const nk::NkTable t = nk::load_dataset(path);
  if (t.rows.empty()) throw std::runtime_error(path + ": no rows");
  // The range a path's wavelengths come from; a little float slack at the ends (a formula's 0.36 µm).
  if (t.min_nm() > kDispersionMinNm + 1e-6 || t.max_nm() < kDispersionMaxNm - 1e-6)
    throw std::runtime_error(
        fmt::format("{}: covers {:g}-{:g} nm, expected at least 360-830 nm (spectral "
                    "transport's wavelengths)",
                    path, t.min_nm(), t.max_nm()));
  DielectricIor d{file, {}, static_cast<float>(n_at(t, kDLineNm))};
  for (int nm = static_cast<int>(kDispersionMinNm); nm <= static_cast<int>(kDispersionMaxNm); ++nm)
    d.n.push_back(static_cast<float>(n_at(t, nm)));
  for (const float n : d.n)
    if (!(n > 0)) throw std::runtime_error(path + ": expected a positive index over 360-830 nm");
  return d;
}

}  // namespace nkr
