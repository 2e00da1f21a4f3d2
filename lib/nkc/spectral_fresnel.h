// The one door from the renderer into the compiler: the exact per-wavelength Fresnel integral a LUT was
// compiled from, rebuilt from the LUT's recipe and dataset, for ground-truth renders and reports.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "nk_lut.h"
#include "spectral_grid.h"

namespace nk {

struct Recipe;
struct SpectralFresnelData;  // the media on the grid and the colorimetry (compiler types, kept out of here)

class SpectralFresnel {
 public:
  // RGB reflectance at an angle of incidence (cos θ clamped to [0, 1]): the same sum the LUT entries hold.
  std::array<double, 3> rgb(double cos_theta) const;
  // Under a film film_nm thick (a coated material: the exact Airy sum per wavelength).
  std::array<double, 3> film_rgb(double cos_theta, double film_nm) const;
  // RGB of the product of reflectances along a walk, per wavelength: Σ_λ w(λ) Π_b R(λ, cos_h[b]) (under the
  // film when film_nm ≥ 0 and the material is coated).
  std::array<double, 3> walk_rgb(const float* cos_h, int bounces, double film_nm = -1) const;
  const SpectralFresnelData& data() const { return *data_; }

 private:
  friend SpectralFresnel spectral_fresnel(const Recipe&, const std::string&, const std::vector<std::string>&,
                                          const std::string&);
  std::shared_ptr<const SpectralFresnelData> data_;
};

// The recipe a compiled LUT records in its metadata, with the catalogs it was compiled against.
Recipe recipe_of(const nklut::Metadata& m, const std::string& catalog, const std::string& cie_catalog);

// n, k of `dataset` (as the catalog names it: beside the recipe's catalog, then in `roots`) on the recipe's
// grid, interpolated and extrapolated as the recipe says: what every consumer of a LUT's spectra reads.
Resampled resample_dataset(const Recipe& r, const std::string& dataset, const std::vector<std::string>& roots);

// The integral for `dataset` (as the catalog names it, resolved beside the catalog, then in `roots`), with a
// film of `film_dataset` over it if that is not empty.
SpectralFresnel spectral_fresnel(const Recipe& r, const std::string& dataset, const std::vector<std::string>& roots,
                                 const std::string& film_dataset = "");

}  // namespace nk
