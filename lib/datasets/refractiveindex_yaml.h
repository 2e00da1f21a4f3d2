// refractiveindex.info database files (YAML, wavelengths in µm): tabulated nk, tabulated n + tabulated k,
// and dispersion formulas 1-9 (with an optional tabulated k). Formulas are sampled every 1 nm over their
// valid range, which makes their linear interpolation exact to ~1e-9 for the smooth dispersions they model.
#pragma once
#include <string>

#include "nk_table.h"

namespace nk {

NkTable parse_refractiveindex_yaml(const std::string& path);
// The same from the file's text; `name` is used in messages.
NkTable parse_refractiveindex_yaml_text(const std::string& name, const std::string& text);

// n(λ) of a refractiveindex.info dispersion formula (1-9), λ in µm.
double dispersion_formula(int formula, const std::vector<double>& c, double lambda_um);

}  // namespace nk
