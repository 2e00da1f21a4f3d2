// metals.gltf: every material as a glTF 2.0 metallic-roughness material, for engines without custom shaders
// (Blender's importer, three.js, Babylon.js). A material library: materials only, no meshes or scenes.
//
// What glTF can and cannot carry (docs/using-the-luts.md, "glTF presets"):
// - baseColorFactor = F0 in linear sRGB (glTF's only space; a Rec.2020 or ACEScg compile is converted with
//   display_matrix, Bradford between the whites), clamped to [0, 1] as the schema requires.
// - glTF's metal BRDF is Schlick on the base colour (glTF 2.0 spec, Appendix B, "Metals"). KHR_materials_specular
//   changes the dielectric BRDF only ("The metal BRDF is not affected"), so the F82 tint it carries here is
//   for importers that map it onto OpenPBR / Adobe Standard Material's specular colour, not for glTF viewers.
// - Coated metals add KHR_materials_iridescence: one real film index (the film dataset's n at 550 nm) and the
//   catalog's thickness range; the engine's film has no absorption and no dispersion.
// Every material's extras hold the CIEDE2000 of what a glTF viewer renders against the exact LUT.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cheap_models.h"
#include "ciede2000.h"
#include "lut.h"
#include "outputs.h"
#include "spectral_grid.h"

namespace nk {
namespace {

constexpr double kFilmIorNm = 550;  // where the film's single real index is taken

nlohmann::json rgb_json(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

Vec3 clamp01(const Vec3& v) {
  return {std::clamp(v[0], 0.0, 1.0), std::clamp(v[1], 0.0, 1.0), std::clamp(v[2], 0.0, 1.0)};
}

// The compile's linear RGB to glTF's linear sRGB (the identity, exactly, for an sRGB compile).
struct ToSrgb {
  bool identity;
  Mat3 m;
  Vec3 operator()(const Vec3& v) const { return identity ? v : mul(m, v); }
};

// What a glTF viewer renders at normal-to-grazing incidence (Schlick on the clamped base colour) against the
// exact LUT, at every LUT entry, as CIEDE2000 in linear sRGB.
nlohmann::json viewer_error(const CompiledMaterial& m, const Recipe& s, const ToSrgb& to_srgb, const Vec3& base) {
  const ColorSpace srgb = color_space("srgb");
  const int n = static_cast<int>(m.rgb.size());
  double max_de = 0, mean_de = 0, at_deg = 0;
  for (int i = 0; i < n; ++i) {
    const double mu = lut_cos_theta(s.param, i, n);
    const double de = delta_e_rgb(schlick(base, mu), to_srgb(m.rgb[i]), srgb);
    mean_de += de / n;
    if (de > max_de) max_de = de, at_deg = std::acos(std::clamp(mu, 0.0, 1.0)) * 180 / M_PI;
  }
  return {{"model", "glTF metal BRDF: Schlick on baseColorFactor (specular and its colour do not apply to metals)"},
          {"against", "the exact LUT at each of its " + std::to_string(n) + " entries, linear sRGB"},
          {"max_de00", static_cast<float>(max_de)},
          {"mean_de00", static_cast<float>(mean_de)},
          {"angle_of_max_deg", static_cast<float>(at_deg)}};
}

nlohmann::json iridescence_json(const FilmTables& f, const Recipe& s) {
  const Resampled at = resample(f.table, WavelengthGrid{kFilmIorNm, kFilmIorNm, 1}, s.interpolation, s.extrapolation);
  return {{"iridescenceFactor", 1.0},
          {"iridescenceIor", static_cast<float>(at.n[0])},
          {"iridescenceThicknessMinimum", static_cast<float>(f.axes.d_min_nm)},
          {"iridescenceThicknessMaximum", static_cast<float>(f.axes.d_max_nm)}};
}

nlohmann::json film_extras(const FilmTables& f, const Recipe& s) {
  const Resampled at = resample(f.table, WavelengthGrid{kFilmIorNm, kFilmIorNm, 1}, s.interpolation, s.extrapolation);
  return {{"dataset", f.table.source},
          {"n_k_at_550nm", {at.n[0], at.k[0]}},
          {"about",
           "iridescenceIor is the film dataset's n at 550 nm; the engine's film model ignores the film's absorption "
           "(k) and dispersion (n over wavelength), and takes the base's Fresnel from baseColorFactor, not the "
           "substrate's n, k. Without a thickness texture the engine uses iridescenceThicknessMaximum for the whole "
           "surface; the minimum..maximum range is the catalog's, over which nkc's film table runs (<name>_film.exr). "
           "The exact film colour is that table, not this preset: its CIEDE2000 against the engine is not recorded."}};
}

nlohmann::json material_json(const CompiledMaterial& m, const CompileResult& r, const ToSrgb& to_srgb) {
  const Vec3 f0 = to_srgb(m.f0), base = clamp01(f0),
             f82 = to_srgb(m.models.f82.f82);  // F at mu = 1/7 (81.8 deg), not m.f82 (82 deg)
  const F82Tint t = fit_f82_tint(base, f82);   // OpenPBR's tint on the clamped base meets F(1/7) exactly
  const bool clamped = base != f0;
  const ModelError& e = m.models.f82_error;
  nlohmann::json extras = {
      {"nkc_material", m.entry.name},
      {"source", m.table.source},
      {"f0_linear_srgb", rgb_json(f0)},
      {"f_at_mu_1_7_linear_srgb", rgb_json(f82)},
      {"base_color_clamped", clamped},
      {"clamp_de00", static_cast<float>(delta_e_rgb(f0, base, color_space("srgb")))},
      {"viewer_error", viewer_error(m, r.recipe, to_srgb, base)},
      {"f82_tint_error",
       {{"about",
         "the F82-tint model (OpenPBR) against the exact integral, as the .mtlx presets record it, in the "
         "compile's space, before any clamp"},
        {"max_de00", static_cast<float>(e.max_de)},
        {"mean_de00", static_cast<float>(e.mean_de)},
        {"angle_of_max_deg", e.angle_of_max_deg}}},
      {"specular_note",
       "KHR_materials_specular's specularColorFactor is the F82 tint F(1/7) / Schlick(1/7) on the clamped base "
       "colour, OpenPBR's specular_color for a metal; glTF's own model applies it to the dielectric BRDF only, so a "
       "glTF viewer renders this metal as plain Schlick"}};
  if (m.film) extras["film"] = film_extras(*m.film, r.recipe);
  nlohmann::json ext = {
      {"KHR_materials_specular", {{"specularFactor", 1.0}, {"specularColorFactor", rgb_json(t.tint)}}}};
  if (m.film) ext["KHR_materials_iridescence"] = iridescence_json(*m.film, r.recipe);
  return {{"name", m.entry.name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor",
             {static_cast<float>(base[0]), static_cast<float>(base[1]), static_cast<float>(base[2]), 1.0}},
            {"metallicFactor", 1.0},
            {"roughnessFactor", 0.0}}},
          {"extensions", ext},
          {"extras", extras}};
}

std::string gltf_text(const CompileResult& r) {
  const ColorSpace& cs = r.colorimetry.space;
  const ToSrgb to_srgb{cs.name == "srgb", display_matrix(cs)};
  nlohmann::json materials = nlohmann::json::array();
  bool coated = false;
  for (const CompiledMaterial& m : r.materials) materials.push_back(material_json(m, r, to_srgb)), coated |= !!m.film;
  nlohmann::json used = {"KHR_materials_specular"};
  if (coated) used.push_back("KHR_materials_iridescence");
  const std::string converted =
      to_srgb.identity ? "none: the compile is in linear sRGB"
                       : "linear " + cs.name + " to linear sRGB, Bradford-adapted between the whites (display_matrix)";
  return nlohmann::json{{"asset",
                         {{"version", "2.0"},
                          {"generator", "nkc"},
                          {"extras",
                           {{"about",
                             "a material library (no meshes): F0 and the F82 tint of each metal; roughnessFactor 0 "
                             "(polished samples): set your surface's roughness"},
                            {"illuminant", r.recipe.illuminant},
                            {"compile_space", cs.name},
                            {"conversion", converted}}}}},
                        {"extensionsUsed", used},
                        {"materials", materials}}
             .dump(2) +
         "\n";
}

}  // namespace

void write_gltf(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  files.write_text((std::filesystem::path(dir) / "metals.gltf").string(), gltf_text(r));
}

}  // namespace nk
