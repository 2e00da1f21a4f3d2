// The colorimetry of a LUT: observer, illuminant, RGB space, the tristimulus weights and the XYZ → RGB matrix,
// and the CIE catalog (cie/catalog.json) that names the tables.
#pragma once
#include <string>
#include <vector>

#include "cie.h"
#include "color_space.h"

namespace nk {

// Everything between a spectrum and an RGB triple: observer, illuminant, weights and the matrix.
struct Colorimetry {
  Observer observer;
  Illuminant illuminant;
  ColorSpace space;
  TristimulusWeights weights;
  Vec3 white_xyz;                  // the perfect reflector under the illuminant, integrated from the tables
  Mat3 xyz_to_rgb;                 // Bradford from white_xyz to the space's white, then the space's XYZ → RGB
  std::vector<std::string> files;  // the tables it was read from (for build-system dependency files)
};
Colorimetry make_colorimetry(Observer obs, Illuminant ill, const ColorSpace& space);

// The observer and the named illuminant (D65, E, A, or any the catalog adds) on the grid.
Colorimetry load_colorimetry(const std::string& cie_catalog, const std::vector<std::string>& roots,
                             const WavelengthGrid& grid, const std::string& illuminant, const ColorSpace& space);

}  // namespace nk
