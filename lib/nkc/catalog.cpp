#include "catalog.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "data_path.h"
#include "input_error.h"
#include "json_file.h"

namespace nk {
namespace {

using nlohmann::json;

std::string string_at(const std::string& path, const json& obj, const std::string& where, const char* key, bool required = true) {
  if (!obj.contains(key)) {
    if (!required) return {};
    throw InputError(path, 0, where + "." + key + ": missing, expected a string");
  }
  if (!obj[key].is_string()) throw InputError(path, 0, where + "." + key + ": expected a string");
  return obj[key].get<std::string>();
}

bool valid_identifier(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

FilmSpec film_at(const std::string& path, const json& f, const std::string& where) {
  if (!f.is_object()) throw InputError(path, 0, where + ": expected an object {\"dataset\": ..., \"thickness_nm\": [min, max]}");
  for (auto it = f.begin(); it != f.end(); ++it)
    if (it.key() != "dataset" && it.key() != "thickness_nm" && it.key() != "why")
      throw InputError(path, 0, where + "." + it.key() + ": unknown field (expected dataset, thickness_nm, why)");
  FilmSpec s{string_at(path, f, where, "dataset"), 0, 1000};
  if (f.contains("thickness_nm")) {
    const json& t = f["thickness_nm"];
    if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
      throw InputError(path, 0, where + ".thickness_nm: expected [min, max] in nm");
    s.d_min_nm = t[0].get<double>(), s.d_max_nm = t[1].get<double>();
    if (!(s.d_min_nm >= 0) || !(s.d_max_nm > s.d_min_nm) || !(s.d_max_nm <= 1e5))
      throw InputError(path, 0, where + ".thickness_nm: expected 0 <= min < max <= 100000 nm");
  }
  return s;
}

}  // namespace

Catalog load_catalog(const std::string& path) {
  const json j = read_json_file(path);
  if (!j.is_object() || !j.contains("materials") || !j["materials"].is_array())
    throw InputError(path, 0, "expected an object with a 'materials' array");
  Catalog c{path, {}};
  for (size_t i = 0; i < j["materials"].size(); ++i) {
    const json& m = j["materials"][i];
    const std::string where = "materials[" + std::to_string(i) + "]";
    if (!m.is_object()) throw InputError(path, 0, where + ": expected an object");
    CatalogEntry e{string_at(path, m, where, "name"), string_at(path, m, where, "display_name", false),
                   string_at(path, m, where, "dataset"), string_at(path, m, where, "why", false), {}};
    if (!valid_identifier(e.name)) throw InputError(path, 0, where + ".name: '" + e.name + "' is not an identifier ([a-z][a-z0-9_]*)");
    for (const auto& other : c.materials)
      if (other.name == e.name) throw InputError(path, 0, where + ".name: '" + e.name + "' is listed twice");
    if (e.display_name.empty()) e.display_name = e.name;
    if (m.contains("film")) e.film = film_at(path, m["film"], where + ".film");
    c.materials.push_back(e);
  }
  if (c.materials.empty()) throw InputError(path, 0, "the 'materials' array is empty");
  return c;
}

std::string resolve_catalog_file(const std::string& catalog_path, const std::string& file, const std::vector<std::string>& roots) {
  const auto beside = std::filesystem::path(catalog_path).parent_path() / file;
  if (std::filesystem::is_regular_file(beside)) return beside.lexically_normal().string();
  return resolve_data_file(file, roots);
}

Colorimetry load_colorimetry(const std::string& path, const std::vector<std::string>& roots, const WavelengthGrid& grid,
                             const std::string& name, const ColorSpace& space) {
  const json j = read_json_file(path);
  if (!j.contains("observer") || !j["observer"].is_object()) throw InputError(path, 0, "observer: missing, expected an object");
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
    for (int i = 0; i < grid.size(); ++i)
      ill.s.push_back(builtin == "equal-energy" ? 1.0 : cie_a(grid.at(i)));
    if (builtin == "equal-energy") ill.definition = "equal-energy (S = 1)";
    else if (builtin == "cie-a") ill.definition = "CIE A: Planck at 2856 K (CIE 15:2004 eq. 2.1)";
    else throw InputError(path, 0, where + ".builtin: '" + builtin + "', expected equal-energy or cie-a");
  }
  Colorimetry c = make_colorimetry(std::move(obs), std::move(ill), space);
  c.files = {path, observer_file};
  if (!illuminant_file.empty()) c.files.push_back(illuminant_file);
  return c;
}

}  // namespace nk
