// Dispersive dielectrics: a scene's `"ior_dataset"` (a refractiveindex.info YAML file or any dataset
// lib/datasets reads), its real index n(λ) tabulated every nanometre over the range spectral transport
// samples. The extinction k a dataset may carry is ignored: the material is a clear dielectric, its interface
// a real-index Fresnel, with no absorption inside. RGB transport uses one index, the dataset's at the
// helium d line (how glass catalogs quote n_d); spectral transport its index at each path's hero wavelength.
#pragma once
#include <string>
#include <vector>

namespace nkr {

constexpr double kDLineNm = 587.56;                               // He d line
constexpr double kDispersionMinNm = 360, kDispersionMaxNm = 830;  // spectral transport's wavelengths

struct DielectricIor {
  std::string file;      // as the scene file names it
  std::vector<float> n;  // at 360, 361, ..., 830 nm
  float n_d = 0;         // at kDLineNm
  // n at nm in [360, 830] (clamped), linearly interpolated.
  float at(float nm) const;
};

// Reads `file` (relative: through the data search path `roots`; absolute: as given). Throws
// std::runtime_error naming the file when it is missing, unreadable, or does not cover 360-830 nm (naming
// its range), or when an index is not positive.
DielectricIor load_dielectric_ior(const std::string& file, const std::vector<std::string>& roots);

}  // namespace nkr
