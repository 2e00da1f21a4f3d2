// The catalogs: nk_data/catalog.json (the materials the project compiles) and cie/catalog.json
// (the observer and the illuminants). Files they name are looked up beside the catalog first (datasets
// users add), then in the data search path.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "lut.h"
#include "nk_table.h"

namespace nk {

// A coating: one film of a dataset's n + ik over the material's dataset (the substrate), compiled over a
// range of thicknesses.
struct FilmSpec {
  std::string dataset;  // as written in the catalog
  double d_min_nm = 0, d_max_nm = 1000;
};

struct CatalogEntry {
  std::string name;  // identifier: [a-z][a-z0-9_]*, used for file and C++ names
  std::string display_name;
  std::string dataset;           // as written in the catalog
  std::string why;               // why this dataset was chosen
  std::optional<FilmSpec> film;  // a coated material: "film": {"dataset": ..., "thickness_nm": [min, max]}
};

struct Catalog {
  std::string path;
  std::vector<CatalogEntry> materials;
};

Catalog load_catalog(const std::string& path);

// The outputs name a dataset by its catalog path `as`, never by this machine's absolute `path` (its
// warnings included).
void relabel_dataset(NkTable& t, const std::string& path, const std::string& as);

}  // namespace nk
