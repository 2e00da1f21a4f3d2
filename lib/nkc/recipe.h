// How a LUT was made: one typed value that travels with the LUT into every output and back out of the
// manifest. Each setting has one spelling, written and read by the to_string/from_string pair below.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "enum_names.h"
#include "nk_lut.h"
#include "spectral_grid.h"

namespace nk {

// The LUT's angle axis: the generated contract's own enum, so compiler and renderer cannot disagree.
using AngleParam = nklut::Param;

struct Recipe {
  int angles = 1024;                         // entries from normal (0) to grazing (angles − 1) inclusive
  AngleParam param = AngleParam::cos_theta;  // spacing of the entries
  WavelengthGrid grid;                       // the integral's wavelengths
  Interpolation interpolation = Interpolation::wavelength;       // n, k onto the grid
  Extrapolation extrapolation = Extrapolation::error;            // outside a dataset's range
  std::string observer = "CIE 1931 2-degree standard observer";  // as the colorimetry catalog names it
  std::string illuminant = "D65";                                // a name in the colorimetry catalog
  std::string space = "srgb";                                    // linear RGB space of the values
  double ambient_ior = 1.0;                                      // real index of the medium light arrives from
  int rough_mu = 32, rough_r = 32;               // rough-metal tables: entries along μ and along r (α = r²)
  std::string catalog = "nk_data/catalog.json";  // the material catalog the datasets are resolved against
  std::string cie_catalog = "cie/catalog.json";  // observer and illuminants
};

// The largest recipe nkc compiles: with the whole catalog, a few GB at most.
constexpr int kMaxAngles = 1 << 20;      // LUT entries
constexpr int kMaxRoughEntries = 512;    // rough-table entries per axis (512 × 512 per metal)
constexpr double kMinStepNm = 0.1;       // the integral's wavelength step (4701 wavelengths over 380-850 nm)
constexpr double kMaxAmbientIor = 10.0;  // the ambient medium's real index

// White is always Bradford-adapted from the illuminant's integrated white to the space's white.
constexpr const char* kWhiteHandling =
    "Bradford adaptation from the illuminant's integrated white to the space's white";

// Each setting's spellings, canonical first, with the command line's short names as aliases (cos, theta;
// wavelength, energy): parsing, to_string, the CLI's checks and the error messages all read these tables.
const EnumNames<AngleParam>& angle_param_names();       // "uniform-cos-theta" (cos), "uniform-theta" (theta)
const EnumNames<Interpolation>& interpolation_names();  // "linear-in-wavelength" (wavelength), "linear-in-energy"
const EnumNames<Extrapolation>& extrapolation_names();  // "none", "clamp"
std::string to_string(AngleParam);
std::string to_string(Interpolation);
std::string to_string(Extrapolation);
const char* interpolation_name(Interpolation);  // the same spellings, as static strings (nklut::Metadata's)
const char* extrapolation_name(Extrapolation);
// The inverse of to_string, aliases included. Throws std::invalid_argument listing the spellings for anything else.
AngleParam angle_param_from_string(const std::string&);
Interpolation interpolation_from_string(const std::string&);
Extrapolation extrapolation_from_string(const std::string&);

// Throws std::invalid_argument for a recipe no compile can follow (fewer than 2 angles, a step that does
// not divide the grid's range, a non-positive ambient index).
void validate(const Recipe&);

// The recipe as the manifest's "settings" (catalog paths relative to `manifest_dir`, so that committed
// outputs do not depend on the machine), and back (paths resolved against the manifest's folder again).
nlohmann::json recipe_json(const Recipe&, const std::string& manifest_dir);
Recipe recipe_from_json(const nlohmann::json& settings, const std::string& manifest_path);

}  // namespace nk
