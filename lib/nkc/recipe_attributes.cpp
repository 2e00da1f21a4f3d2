#include "recipe_attributes.h"

#include <ImfDoubleAttribute.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <fmt/format.h>

namespace nk {

std::vector<Attribute> recipe_attributes(const Recipe& r) {
  const WavelengthGrid& g = r.grid;
  return {{"nkc_parametrisation", to_string(r.param)},
          {"nkc_angles", r.angles},
          {"nkc_illuminant", r.illuminant},
          {"nkc_color_space", r.space},
          {"nkc_ambient_ior", r.ambient_ior},
          {"nkc_interpolation", to_string(r.interpolation)},
          {"nkc_extrapolation", to_string(r.extrapolation)},
          {"nkc_observer", r.observer},
          {"nkc_wavelength_grid_nm",
           std::to_string(g.start_nm) + " " + std::to_string(g.end_nm) + " " + std::to_string(g.step_nm)}};
}

std::string attribute_text(const Attribute& a) {
  if (const auto* s = std::get_if<std::string>(&a.value)) return *s;
  if (const auto* i = std::get_if<int>(&a.value)) return std::to_string(*i);
  return fmt::format("{}", std::get<double>(a.value));
}

void insert_exr_attributes(Imf::Header& h, const std::vector<Attribute>& attributes) {
  for (const Attribute& a : attributes) {
    if (const auto* s = std::get_if<std::string>(&a.value))
      h.insert(a.key, Imf::StringAttribute(*s));
    else if (const auto* i = std::get_if<int>(&a.value))
      h.insert(a.key, Imf::IntAttribute(*i));
    else
      h.insert(a.key, Imf::DoubleAttribute(std::get<double>(a.value)));
  }
}

nklut::Metadata lut_metadata(const LutIdentity& id, const Recipe& r) {
  return {id.name.c_str(),
          id.display_name.c_str(),
          id.citation.c_str(),
          id.source.c_str(),
          id.sha256.c_str(),
          r.angles,
          r.param,
          r.illuminant.c_str(),
          r.space.c_str(),
          r.ambient_ior,
          interpolation_name(r.interpolation),
          extrapolation_name(r.extrapolation),
          r.observer.c_str(),
          r.grid.start_nm,
          r.grid.end_nm,
          r.grid.step_nm};
}

}  // namespace nk
