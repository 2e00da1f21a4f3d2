// A measured complex refractive index n + ik, as parsed from a dataset: rows ascending in wavelength.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace nk {

struct NkRow {
  double wavelength_nm;
  double n, k;
  std::optional<double> r0;  // the file's own tabulated normal-incidence reflectance, if it has one
  int line;                  // line in the source file, for messages naming rows
};

struct NkTable {
  std::string source;                 // path as the user gave it
  std::string format;                 // "freesnell", "sopra", "refractiveindex-yaml"
  std::string unit;                   // spectral unit of the file: eV, um, nm, 1/cm
  std::string citation;               // literature source
  std::string description;            // the material, as the file describes it
  std::vector<NkRow> rows;            // ascending in wavelength
  std::vector<std::string> warnings;  // rows dropped or repaired while reading, each naming its line

  double min_nm() const { return rows.front().wavelength_nm; }
  double max_nm() const { return rows.back().wavelength_nm; }
};

// hc in eV·nm (CODATA 2018), for converting photon energy to wavelength.
constexpr double kHcEvNm = 1239.8419843320026;

}  // namespace nk
