#include "catalog.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "data_path.h"
#include "input_error.h"
#include "json_file.h"

namespace nk {
namespace {

using nlohmann::json;

bool valid_identifier(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

FilmSpec film_at(const std::string& path, const json& f, const std::string& where) {
  if (!f.is_object())
    throw InputError(path, 0, where + ": expected an object {\"dataset\": ..., \"thickness_nm\": [min, max]}");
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
    CatalogEntry e{string_at(path, m, where, "name"),
                   string_at(path, m, where, "display_name", false),
                   string_at(path, m, where, "dataset"),
                   string_at(path, m, where, "why", false),
                   {}};
    if (!valid_identifier(e.name))
      throw InputError(path, 0, where + ".name: '" + e.name + "' is not an identifier ([a-z][a-z0-9_]*)");
    for (const auto& other : c.materials)
      if (other.name == e.name) throw InputError(path, 0, where + ".name: '" + e.name + "' is listed twice");
    if (e.display_name.empty()) e.display_name = e.name;
    if (m.contains("film")) e.film = film_at(path, m["film"], where + ".film");
    c.materials.push_back(e);
  }
  if (c.materials.empty()) throw InputError(path, 0, "the 'materials' array is empty");
  return c;
}

void relabel_dataset(NkTable& t, const std::string& path, const std::string& as) {
  t.source = as;
  for (std::string& w : t.warnings)
    if (w.compare(0, path.size(), path) == 0) w = as + w.substr(path.size());
}

}  // namespace nk
