#include "metal_library.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cheap_fresnel.h"
#include "data_path.h"
#include "image_io.h"
#include "input_error.h"
#include "json_file.h"
#include "recipe.h"
#include "text_format.h"

namespace nkr {

int MetalLibrary::find(const std::string& name) const {
  for (size_t i = 0; i < luts.size(); ++i)
    if (name == luts[i].meta.name) return static_cast<int>(i);
  return -1;
}

std::string MetalLibrary::known_names() const {
  std::vector<std::string> names;
  for (const auto& l : luts) names.emplace_back(l.meta.name);
  return nk::join(names);
}

const nk::EnumNames<Multiscatter>& multiscatter_names() {
  static const nk::EnumNames<Multiscatter> names{
      "multiple-scattering mode",
      {{Multiscatter::none, "none"}, {Multiscatter::tables, "tables"}, {Multiscatter::random_walk, "random-walk"}}};
  return names;
}
std::string to_string(Multiscatter m) { return multiscatter_names().name(m); }

const nk::EnumNames<FresnelMode>& fresnel_mode_names() {
  static const nk::EnumNames<FresnelMode> names{"Fresnel mode",
                                                {{FresnelMode::lut, "lut"},
                                                 {FresnelMode::spectral, "spectral"},
                                                 {FresnelMode::schlick, "schlick"},
                                                 {FresnelMode::f82, "f82"}}};
  return names;
}
std::string to_string(FresnelMode f) { return fresnel_mode_names().name(f); }

void set_modes(MetalLibrary& lib, FresnelMode fresnel, Multiscatter multiscatter, const std::string& data_dir) {
  if (fresnel == FresnelMode::spectral) enable_spectral_fresnel(lib, data_dir);
  if (fresnel == FresnelMode::schlick) use_cheap_fresnel(lib, CheapFresnel::schlick);
  if (fresnel == FresnelMode::f82) use_cheap_fresnel(lib, CheapFresnel::f82_tint);
  lib.fresnel_mode = fresnel;
  lib.multiscatter = multiscatter;
  if (multiscatter == Multiscatter::tables && !lib.has_rough_tables())
    throw std::runtime_error(
        "--multiscatter tables: the metals have no rough tables (recompile them with this nkc), or pass "
        "--multiscatter none");
}

bool MetalLibrary::has_rough_tables() const {
  if (!albedo.e) return false;
  for (const auto& l : luts)
    if (!l.rough) return false;
  return true;
}

std::string MetalLibrary::color_space() const {
  if (luts.empty()) return "srgb";
  for (const auto& l : luts)
    if (std::string(l.meta.color_space) != luts[0].meta.color_space)
      throw std::runtime_error(std::string("the metals are in different colour spaces: ") + luts[0].meta.name + " in " +
                               luts[0].meta.color_space + ", " + l.meta.name + " in " + l.meta.color_space +
                               " (compile them with one --space)");
  return luts[0].meta.color_space;
}

namespace {

using nlohmann::json;

// Reads the parts of a manifest into a library that owns their storage.
struct ManifestReader {
  const std::string& path;
  MetalLibrary& lib;

  const char* keep(const std::string& v) { return lib.strings.emplace_back(std::make_shared<std::string>(v))->c_str(); }
  const float* keep_floats(std::vector<float> v) {
    return lib.storage.emplace_back(std::make_shared<std::vector<float>>(std::move(v)))->data();
  }
  std::string beside(const json& file) const {
    return (std::filesystem::path(path).parent_path() / file.get<std::string>()).string();
  }

  // The rough tables' E from metals_rough.exr (its first block) and E_avg from the manifest; returns the EXR's
  // pixels, every metal's E_F block, or nothing when the manifest has no rough tables.
  std::vector<float> rough_albedo(const json& j, int mu_n, int r_n) {
    std::vector<float> rough_px;
    if (!j.contains("rough_exr")) return rough_px;
    const std::string rexr = beside(j.at("rough_exr"));
    int rw = 0, rh = 0;
    rough_px = nk::read_exr_rgb(rexr, rw, rh);
    if (rw != mu_n || rh % r_n != 0)
      throw nk::InputError(rexr, 0, "size differs from the manifest's rough.mu_count x r_count blocks");
    std::vector<float> e(static_cast<size_t>(mu_n) * r_n);
    for (size_t i = 0; i < e.size(); ++i) e[i] = rough_px[i * 3];
    std::vector<float> e_avg;
    for (const json& v : j.at("ggx_albedo").at("e_avg")) e_avg.push_back(v.get<float>());
    if (static_cast<int>(e_avg.size()) != r_n)
      throw nk::InputError(path, 0, "ggx_albedo.e_avg: expected " + std::to_string(r_n) + " values");
    lib.albedo = {mu_n, r_n, keep_floats(std::move(e)), keep_floats(std::move(e_avg))};
    return rough_px;
  }

  // A coated material's film table: <name>_film.exr, its axes in the manifest.
  const nklut::FilmLut* film_of(const json& m) {
    if (!m.contains("film") || m["film"].is_null()) return nullptr;
    const json& f = m["film"];
    const std::string fexr = beside(f.at("exr"));
    int fw = 0, fh = 0;
    std::vector<float> px = nk::read_exr_rgb(fexr, fw, fh);
    if (fw != f.at("mu_count").get<int>() || fh != f.at("d_count").get<int>())
      throw nk::InputError(fexr, 0, "size differs from the manifest's film mu_count x d_count");
    const auto range = f.at("thickness_nm").get<std::vector<double>>();
    if (range.size() != 2 || !(range[1] > range[0]))
      throw nk::InputError(path, 0,
                           "film.thickness_nm of " + m.at("name").get<std::string>() + ": expected [min, max]");
    return lib.film_storage
        .emplace_back(std::make_shared<nklut::FilmLut>(nklut::FilmLut{
            fw, fh, range[0], range[1], keep_floats(std::move(px)), keep(f.at("dataset")), keep(f.at("citation"))}))
        .get();
  }

  // A metal's rough tables: its E_F block of metals_rough.exr, F_avg and F_ms from the manifest.
  const nklut::RoughLut* rough_of(const json& m, const std::vector<float>& rough_px, int mu_n, int r_n) {
    if (rough_px.empty() || !m.contains("rough")) return nullptr;
    const size_t block = m.at("rough_exr_block").get<size_t>(), cells = static_cast<size_t>(mu_n) * r_n;
    if ((block + 1) * cells * 3 > rough_px.size())
      throw nk::InputError(path, 0, "rough_exr_block of " + m.at("name").get<std::string>() + " is outside the EXR");
    std::vector<float> f_avg, f_ms;
    for (const json& v : m.at("rough").at("f_avg")) f_avg.push_back(v.get<float>());
    for (const json& rgb : m.at("rough").at("f_ms"))
      for (const json& v : rgb) f_ms.push_back(v.get<float>());
    if (f_avg.size() != 3 || f_ms.size() != static_cast<size_t>(r_n) * 3)
      throw nk::InputError(path, 0, "rough tables of " + m.at("name").get<std::string>() + " have the wrong size");
    const float* e_f = keep_floats(std::vector<float>(rough_px.begin() + static_cast<long>(block * cells * 3),
                                                      rough_px.begin() + static_cast<long>((block + 1) * cells * 3)));
    return lib.rough_storage
        .emplace_back(std::make_shared<nklut::RoughLut>(nklut::RoughLut{e_f, keep_floats(f_avg), keep_floats(f_ms)}))
        .get();
  }

  // A metal's LUT metadata: its own fields from the manifest entry, the recipe's for the rest.
  nklut::Metadata metadata(const json& m, const nk::Recipe& recipe, int size) {
    return {keep(m.at("name")),
            keep(m.at("display_name")),
            keep(m.at("citation")),
            keep(m.at("source")),
            keep(m.at("sha256")),
            size,
            recipe.param,
            keep(recipe.illuminant),
            keep(recipe.space),
            recipe.ambient_ior,
            keep(nk::to_string(recipe.interpolation)),
            keep(nk::to_string(recipe.extrapolation)),
            keep(recipe.observer),
            recipe.grid.start_nm,
            recipe.grid.end_nm,
            recipe.grid.step_nm};
  }
};

}  // namespace

MetalLibrary load_manifest_metals(const std::string& path) {
  const json j = nk::read_json_file(path);
  MetalLibrary lib;
  try {
    const nk::Recipe recipe = nk::recipe_from_json(j.at("settings"), path);
    lib.catalog = recipe.catalog, lib.cie_catalog = recipe.cie_catalog;
    ManifestReader read{path, lib};
    const std::string exr = read.beside(j.at("exr"));
    int w = 0, h = 0;
    const std::vector<float> px = nk::read_exr_rgb(exr, w, h);
    if (w != recipe.angles) throw nk::InputError(exr, 0, "width differs from the manifest's angle count");
    const std::vector<float> rough_px = read.rough_albedo(j, recipe.rough_mu, recipe.rough_r);
    for (const json& m : j.at("materials")) {
      const int row = m.at("exr_row").get<int>();
      if (row < 0 || row >= h)
        throw nk::InputError(path, 0, "exr_row of " + m.at("name").get<std::string>() + " is outside the atlas");
      auto data = std::make_shared<std::vector<float>>(px.begin() + static_cast<long>(row) * w * 3,
                                                       px.begin() + static_cast<long>(row + 1) * w * 3);
      const nklut::Metadata meta = read.metadata(m, recipe, w);
      const nklut::RoughLut* rough = read.rough_of(m, rough_px, recipe.rough_mu, recipe.rough_r);
      lib.luts.push_back({meta, data->data(), rough, read.film_of(m)});
      lib.storage.push_back(data);
    }
  } catch (const json::exception& e) {
    throw nk::InputError(path, 0, std::string("manifest is missing a field nkrender needs: ") + e.what());
  }
  return lib;
}

void enable_spectral_fresnel(MetalLibrary& lib, const std::string& data_dir) {
  const auto roots = nk::data_search_path(data_dir);
  lib.exact.clear();
  for (const auto& l : lib.luts)
    lib.exact.push_back(nk::spectral_fresnel(nk::recipe_of(l.meta, lib.catalog, lib.cie_catalog), l.meta.source, roots,
                                             l.film ? l.film->film : ""));
  lib.spectral = true;
}

}  // namespace nkr
