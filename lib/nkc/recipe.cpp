#include "recipe.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "input_error.h"
#include "text_format.h"

namespace nk {
namespace fs = std::filesystem;
namespace {

std::string relative_to(const std::string& path, const std::string& dir) {
  return fs::absolute(path)
      .lexically_normal()
      .lexically_relative(fs::absolute(dir).lexically_normal())
      .generic_string();
}

}  // namespace

const EnumNames<AngleParam>& angle_param_names() {
  static const EnumNames<AngleParam> names{
      "angle parametrisation",
      {{AngleParam::cos_theta, "uniform-cos-theta", {"cos"}}, {AngleParam::theta, "uniform-theta", {"theta"}}}};
  return names;
}
const EnumNames<Interpolation>& interpolation_names() {
  static const EnumNames<Interpolation> names{"interpolation",
                                              {{Interpolation::wavelength, "linear-in-wavelength", {"wavelength"}},
                                               {Interpolation::energy, "linear-in-energy", {"energy"}}}};
  return names;
}
const EnumNames<Extrapolation>& extrapolation_names() {
  static const EnumNames<Extrapolation> names{"extrapolation",
                                              {{Extrapolation::error, "none"}, {Extrapolation::clamp, "clamp"}}};
  return names;
}

std::string to_string(AngleParam p) { return angle_param_names().name(p); }
std::string to_string(Interpolation i) { return interpolation_names().name(i); }
std::string to_string(Extrapolation e) { return extrapolation_names().name(e); }
const char* interpolation_name(Interpolation i) { return interpolation_names().name(i); }
const char* extrapolation_name(Extrapolation e) { return extrapolation_names().name(e); }
AngleParam angle_param_from_string(const std::string& s) { return angle_param_names().parse(s); }
Interpolation interpolation_from_string(const std::string& s) { return interpolation_names().parse(s); }
Extrapolation extrapolation_from_string(const std::string& s) { return extrapolation_names().parse(s); }

void validate(const Recipe& r) {
  if (r.angles < 2 || r.angles > kMaxAngles)
    throw std::invalid_argument("--angles must be in [2, " + std::to_string(kMaxAngles) + "], got " +
                                std::to_string(r.angles));
  if (!(r.ambient_ior > 0) || !(r.ambient_ior <= kMaxAmbientIor))
    throw std::invalid_argument("--ambient-ior must be in (0, " + fmt::format("{}", kMaxAmbientIor) + "], got " +
                                fmt::format("{}", r.ambient_ior));
  if (r.rough_mu < 2 || r.rough_r < 2 || r.rough_mu > kMaxRoughEntries || r.rough_r > kMaxRoughEntries)
    throw std::invalid_argument("--rough-size must be in [2, " + std::to_string(kMaxRoughEntries) +
                                "] entries per axis, got " + std::to_string(r.rough_mu) + "," +
                                std::to_string(r.rough_r));
  if (!(r.grid.step_nm >= kMinStepNm))
    throw std::invalid_argument("--step must be at least " + fmt::format("{}", kMinStepNm) + " nm, got " +
                                fmt::format("{}", r.grid.step_nm));
  const WavelengthGrid& g = r.grid;
  const double steps = (g.end_nm - g.start_nm) / g.step_nm;
  if (!(g.step_nm > 0) || !(g.end_nm > g.start_nm) || std::abs(steps - std::round(steps)) > 1e-9)
    throw std::invalid_argument("--step must divide " + std::to_string(static_cast<int>(g.end_nm - g.start_nm)) +
                                " nm (the " + std::to_string(static_cast<int>(g.start_nm)) + "-" +
                                std::to_string(static_cast<int>(g.end_nm)) + " nm range)");
}

nlohmann::json recipe_json(const Recipe& r, const std::string& manifest_dir) {
  return {{"angles", r.angles},
          {"parametrisation", to_string(r.param)},
          {"order", "entry 0 at normal incidence (0 deg), entry N-1 at grazing (90 deg)"},
          {"wavelength_grid_nm", {{"start", r.grid.start_nm}, {"end", r.grid.end_nm}, {"step", r.grid.step_nm}}},
          {"interpolation", to_string(r.interpolation)},
          {"extrapolation", to_string(r.extrapolation)},
          {"observer", r.observer},
          {"illuminant", {{"name", r.illuminant}}},
          {"color_space", {{"name", r.space}, {"encoding", "linear"}}},
          {"white_handling", kWhiteHandling},
          {"ambient_ior", r.ambient_ior},
          {"rough",
           {{"model",
             "GGX (Trowbridge-Reitz), height-correlated Smith G2, single scattering; Kulla-Conty 2017 "
             "multiple-scattering terms"},
            {"mu_count", r.rough_mu},
            {"r_count", r.rough_r},
            {"axes",
             "mu = cos(theta) of the view direction, r = roughness with alpha = r^2; both uniform on [0, 1], entry j "
             "at j/(count-1), "
             "entry 0 = mu 0 (grazing) and r 0 (mirror); r-major (row i = r_i)"}}},
          {"catalog", relative_to(r.catalog, manifest_dir)},
          {"cie_catalog", relative_to(r.cie_catalog, manifest_dir)}};
}

Recipe recipe_from_json(const nlohmann::json& s, const std::string& manifest_path) {
  const fs::path dir = fs::path(manifest_path).parent_path();
  Recipe r;
  try {
    r.angles = s.at("angles").get<int>();
    r.param = angle_param_from_string(s.at("parametrisation").get<std::string>());
    const auto& g = s.at("wavelength_grid_nm");
    r.grid = {g.at("start").get<double>(), g.at("end").get<double>(), g.at("step").get<double>()};
    r.interpolation = interpolation_from_string(s.at("interpolation").get<std::string>());
    r.extrapolation = extrapolation_from_string(s.at("extrapolation").get<std::string>());
    r.observer = s.at("observer").get<std::string>();
    r.illuminant = s.at("illuminant").at("name").get<std::string>();
    r.space = s.at("color_space").at("name").get<std::string>();
    r.ambient_ior = s.at("ambient_ior").get<double>();
    r.rough_mu = s.at("rough").at("mu_count").get<int>();
    r.rough_r = s.at("rough").at("r_count").get<int>();
    r.catalog = (dir / s.at("catalog").get<std::string>()).lexically_normal().string();
    r.cie_catalog = (dir / s.at("cie_catalog").get<std::string>()).lexically_normal().string();
    validate(r);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path, 0, std::string("settings: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(manifest_path, 0, std::string("settings: ") + e.what());
  }
  return r;
}

}  // namespace nk
