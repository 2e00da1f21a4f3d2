// CIE colorimetry on the integration grid: the 1931 2° observer and the illuminants, as the colorimetry
// catalog (cie/catalog.json) names them.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "spectral_grid.h"

namespace nk {

struct Observer {
  std::string name;
  std::vector<double> x, y, z;  // x̄ ȳ z̄ on the grid
};

struct Illuminant {
  std::string name;
  std::string definition;  // e.g. "tabulated cie/cie_d65_1nm.csv", "Planck 2856 K (CIE 15:2004)"
  std::vector<double> s;   // relative spectral power on the grid
};

// Columns of a CSV table (header line, then "wavelength,v1,v2,...") sampled at the grid's wavelengths by
// linear interpolation; the table must cover the grid.
std::vector<std::vector<double>> read_spectral_csv(const std::string& path, const WavelengthGrid& grid, size_t columns);

// CIE A: Planck's law at 2856 K in the CIE's own form, S(λ) = 100 (560/λ)^5 (e^(c2/(2848·560)) − 1)/(e^(c2/(2848 λ)) −
// 1), c2 = 1.435e7 nm·K (CIE 15:2004, eq. 2.1).
double cie_a(double lambda_nm);

// Perfect-reflector tristimulus weights: X = Σ R wx, with wx = S x̄ / Σ S ȳ (so a perfect reflector has Y = 1).
struct TristimulusWeights {
  std::vector<double> x, y, z;
  std::array<double, 3> white() const;  // XYZ of a perfect reflector under the illuminant
};
TristimulusWeights tristimulus_weights(const Observer& obs, const Illuminant& ill);

}  // namespace nk
