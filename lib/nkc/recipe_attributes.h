// The recipe as the attributes and metadata every output carries: one list of named values for every EXR
// and KTX2 nkc writes, and one nklut::Metadata for the C++ headers and the renderer.
#pragma once
#include <ImfForward.h>

#include <string>
#include <variant>
#include <vector>

#include "nk_lut.h"
#include "recipe.h"

namespace nk {

// One named value of a file's header: typed in OpenEXR, text in KTX2's key/value data.
struct Attribute {
  std::string key;
  std::variant<int, double, std::string> value;
};

// The LUT recipe (everything but the catalog paths, which are this machine's): nkc_parametrisation,
// nkc_angles, nkc_illuminant, nkc_color_space, nkc_ambient_ior, nkc_interpolation, nkc_extrapolation,
// nkc_observer, nkc_wavelength_grid_nm ("start end step").
std::vector<Attribute> recipe_attributes(const Recipe& r);

std::string attribute_text(const Attribute& a);  // the value as KTX2 stores it (shortest round-trip numbers)

// Adds each attribute to an OpenEXR header as an int, double or string attribute.
void insert_exr_attributes(Imf::Header& h, const std::vector<Attribute>& attributes);

// A LUT's identity, as the catalog and its dataset give it.
struct LutIdentity {
  std::string name, display_name, citation, source, sha256;
};

// The nklut::Metadata of a LUT compiled by `r`. It points into `id` and `r`, which must outlive it.
nklut::Metadata lut_metadata(const LutIdentity& id, const Recipe& r);
nklut::Metadata lut_metadata(LutIdentity&&, const Recipe&) = delete;  // it would point into a temporary
nklut::Metadata lut_metadata(const LutIdentity&, Recipe&&) = delete;

}  // namespace nk
