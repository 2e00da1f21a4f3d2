#include "colorimetry.h"

#include <nlohmann/json.hpp>

#include "data_path.h"
#include "input_error.h"
#include "json_file.h"

namespace nk {

using nlohmann::json;

Colorimetry make_colorimetry(Observer obs, Illuminant ill, const ColorSpace& space) {
  Colorimetry c{std::move(obs), std::move(ill), space, {}, {}, {}, {}};
  c.weights = tristimulus_weights(c.observer, c.illuminant);
  c.white_xyz = c.weights.white();
  // Adapt rather than normalise: the white integrated from the tables (for D65, x,y = 0.31272, 0.32903)
  // is carried onto the space's nominal white, so a perfect reflector is RGB (1, 1, 1) under any illuminant.
  c.xyz_to_rgb = mul(inverse(rgb_to_xyz(space)), bradford(c.white_xyz, xyz_from_chromaticity(space.white)));
  return c;
}

Colorimetry load_colorimetry(const std::string& path, const std::vector<std::string>& roots, const WavelengthGrid& grid,
                             const std::string& name, const ColorSpace& space) {
  const json j = read_json_file(path);
  if (!j.contains("observer") || !j["observer"].is_object())
    throw InputError(path, 0, "observer: missing, expected an object");
  const json& o = j["observer"];
  Observer obs;
  obs.name = string_at(path, o, "observer", "name");
  const std::string observer_file = resolve_catalog_file(path, string_at(path, o, "observer", "file"), roots);
  auto xyz = read_spectral_csv(observer_file, grid, 3);
  obs.x = xyz[0], obs.y = xyz[1], obs.z = xyz[2];

  const json& ills = j.value("illuminants", json::object());
  if (!ills.contains(name)) {
    std::string known;
    for (auto it = ills.begin(); it != ills.end(); ++it) known += (known.empty() ? "" : ", ") + it.key();
    throw InputError(path, 0, "unknown illuminant '" + name + "': the catalog has " + known);
  }
  const json& e = ills[name];
  const std::string where = "illuminants." + name;
  Illuminant ill{name, {}, {}};
  std::string illuminant_file;
  if (e.contains("file")) {
    const std::string file = string_at(path, e, where, "file");
    illuminant_file = resolve_catalog_file(path, file, roots);
    ill.s = read_spectral_csv(illuminant_file, grid, 1)[0];
    ill.definition = "tabulated " + file;
  } else {
    const std::string builtin = string_at(path, e, where, "builtin");
    for (int i = 0; i < grid.size(); ++i) ill.s.push_back(builtin == "equal-energy" ? 1.0 : cie_a(grid.at(i)));
    if (builtin == "equal-energy")
      ill.definition = "equal-energy (S = 1)";
    else if (builtin == "cie-a")
      ill.definition = "CIE A: Planck at 2856 K (CIE 15:2004 eq. 2.1)";
    else
      throw InputError(path, 0, where + ".builtin: '" + builtin + "', expected equal-energy or cie-a");
  }
  Colorimetry c = make_colorimetry(std::move(obs), std::move(ill), space);
  c.files = {path, observer_file};
  if (!illuminant_file.empty()) c.files.push_back(illuminant_file);
  return c;
}

}  // namespace nk
