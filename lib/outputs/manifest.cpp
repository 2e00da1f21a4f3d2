// manifest.json: the recipe, every material's facts and files, the warnings; what nkrender and the
// reports read back.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "outputs.h"

namespace nk {
namespace {

nlohmann::json rgb_json(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

nlohmann::json error_json(const ModelError& e) {
  return {{"max_de00", static_cast<float>(e.max_de)},
          {"mean_de00", static_cast<float>(e.mean_de)},
          {"angle_of_max_deg", e.angle_of_max_deg},
          {"max_de00_0_to_60_deg", static_cast<float>(e.max_de_below_60)}};
}

nlohmann::json models_json(const CheapModels& m) {
  return {
      {"about",
       "CIEDE2000 against the exact integral at theta = 0, 0.5, ..., 90 deg, through CIELAB with the space's white"},
      {"schlick", {{"f0", rgb_json(m.f82.f0)}, {"error", error_json(m.schlick_error)}}},
      {"f82_tint",
       {{"f0", rgb_json(m.f82.f0)},
        {"f82_at_mu_1_7", rgb_json(m.f82.f82)},
        {"tint", rgb_json(m.f82.tint)},
        {"a", rgb_json(m.f82.a)},
        {"formula", "F = F0 + (1-F0)(1-mu)^5 - a mu (1-mu)^6, a = (Schlick(1/7) - F82)/(1/7 (6/7)^6)"},
        {"error", error_json(m.f82_error)}}},
      {"rgb_projected_ior",
       {{"n", rgb_json(m.projected.n)}, {"k", rgb_json(m.projected.k)}, {"error", error_json(m.projected_error)}}},
      {"rgb_sampled_ior",
       {{"wavelengths_nm", {kRgbWavelengthsNm[0], kRgbWavelengthsNm[1], kRgbWavelengthsNm[2]}},
        {"n", rgb_json(m.sampled.n)},
        {"k", rgb_json(m.sampled.k)},
        {"error", error_json(m.sampled_error)}}}};
}

nlohmann::json film_json(const CompiledMaterial& m) {
  const FilmTables& f = *m.film;
  return {{"dataset", f.table.source},
          {"citation", f.table.citation},
          {"sha256", f.sha256},
          {"thickness_nm", {f.axes.d_min_nm, f.axes.d_max_nm}},
          {"d_count", f.axes.d_count},
          {"mu_count", f.axes.mu_count},
          {"axes",
           "column i: mu = (1 - i/(mu_count-1))^2 (uniform in sqrt(cos theta), normal incidence first); row j: d = "
           "d_min + (d_max - d_min) j/(d_count-1); d-major"},
          {"physics",
           "exact Airy sum of one film (n_f + i k_f, thickness d) on the substrate, s and p amplitudes with phases, R "
           "= (|rs|^2 + |rp|^2)/2 (Born & Wolf 1.6.4, 14.4)"},
          {"bilinear_max_de00", static_cast<float>(f.error.worst)},
          {"bilinear_max_de00_at", {static_cast<float>(f.error.worst_mu), static_cast<float>(f.error.worst_d_nm)}},
          {"points_checked", f.error.points},
          {"target_de00", kFilmDeltaE},
          {"target_met", f.met},
          {"csv", m.entry.name + "_film.csv"},
          {"exr", m.entry.name + "_film.exr"}};
}

nlohmann::json rough_json(const RoughTables& t) {
  nlohmann::json f_ms = nlohmann::json::array(), f_ms_rgb = nlohmann::json::array(), de = nlohmann::json::array();
  for (size_t i = 0; i < t.f_ms.size(); ++i)
    f_ms.push_back(rgb_json(t.f_ms[i])), f_ms_rgb.push_back(rgb_json(t.f_ms_rgb[i])),
        de.push_back(static_cast<float>(t.f_ms_de[i]));
  return {
      {"f_avg", rgb_json(t.f_avg)},
      {"f_ms", f_ms},
      {"f_ms_from_rgb_f_avg", f_ms_rgb},
      {"f_ms_de00", de},
      {"about",
       "per r_i: f_ms = Kulla-Conty F_avg^2 E_avg / (1 - F_avg (1 - E_avg)) per wavelength, then integrated; "
       "f_ms_from_rgb_f_avg = the same "
       "from the RGB F_avg (what engines do); f_ms_de00 = CIEDE2000 between them. E_F per metal: metals_rough.exr"}};
}

std::string manifest_json(const CompileResult& r, const std::string& manifest_dir) {
  using nlohmann::json;
  const Colorimetry& c = r.colorimetry;
  const Chromaticity w = chromaticity(c.white_xyz);
  json settings = recipe_json(r.recipe, manifest_dir);
  settings["illuminant"]["definition"] = c.illuminant.definition;
  settings["illuminant"]["white_xy"] = {w.x, w.y};
  settings["color_space"]["primaries_xy"] = {
      {c.space.red.x, c.space.red.y}, {c.space.green.x, c.space.green.y}, {c.space.blue.x, c.space.blue.y}};
  settings["color_space"]["white_xy"] = {c.space.white.x, c.space.white.y};
  settings["fresnel"] = "exact unpolarised (Rs+Rp)/2, complex index, real ambient index";
  settings["normalisation"] = "X = sum R S xbar / sum S ybar (perfect reflector: Y = 1)";
  settings["clamping"] = "none";
  json materials = json::array();
  for (const CompiledMaterial& m : r.materials) {
    json v = {{"r0_rows_checked", m.r0.rows_checked}, {"r0_max_abs_delta", m.r0.max_abs_dr},
              {"r0_max_delta_line", m.r0.max_line},   {"r0_warning_threshold", kR0WarnThreshold},
              {"r0_warned_lines", m.r0.warned_lines}, {"r0_inconsistent", m.r0.inconsistent}};
    materials.push_back({{"name", m.entry.name},
                         {"display_name", m.entry.display_name},
                         {"source", m.table.source},
                         {"format", m.table.format},
                         {"citation", m.table.citation},
                         {"description", m.table.description},
                         {"why", m.entry.why},
                         {"sha256", m.sha256},
                         {"dataset_range_nm", {m.table.min_nm(), m.table.max_nm()}},
                         {"extrapolated_grid_points", m.nk.clamped},
                         {"f0", rgb_json(m.f0)},
                         {"f82", rgb_json(m.f82)},
                         {"out_of_gamut", {{"negative", m.negative}, {"above_one", m.above_one}}},
                         {"validation", v},
                         {"models", models_json(m.models)},
                         {"rough", rough_json(m.rough)},
                         {"film", m.film ? film_json(m) : json(nullptr)},
                         {"csv", m.entry.name + ".csv"},
                         {"header", m.entry.name + ".h"},
                         {"exr_row", &m - r.materials.data()},
                         {"rough_exr_block", &m - r.materials.data() + 1},
                         {"rough_csv", m.entry.name + "_rough.csv"}});
  }
  json j = {{"generator", "nkc"},
            {"settings", settings},
            {"exr", "metals.exr"},
            {"rough_exr", "metals_rough.exr"},
            {"gltf", "metals.gltf"},
            {"ggx_albedo", {{"e_avg", r.albedo.e_avg}, {"e", "metals_rough.exr block 0 (all three channels)"}}},
            {"materials", materials},
            {"warnings", r.warnings}};
  return j.dump(2) + "\n";
}

}  // namespace

void write_manifest(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  files.write_text((std::filesystem::path(dir) / "manifest.json").string(), manifest_json(r, dir));
}

}  // namespace nk
