#include "scene_file.h"

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include <fmt/format.h>

#include "data_path.h"
#include "input_error.h"
#include "json_file.h"
#include "mesh_generators.h"
#include "obj_mesh.h"
#include "text_fields.h"

namespace nkr {
namespace {

using nlohmann::json;

constexpr long long kMaxSegments = 512 * 512;  // a torus of 524 288 triangles, a coin of about twice that

// The JSON path of a field: "objects[3].radius", or just "environment" at the top level.
std::string at(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

struct Reader {
  std::string file;
  std::vector<std::string> data_roots;  // where "ior_dataset" files are found
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw nk::InputError(file, 0, where + ": " + what);
  }

  void only(const json& j, const std::string& where, std::set<std::string> keys) const {
    if (!j.is_object()) fail(where.empty() ? "(top level)" : where, "expected an object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!keys.count(it.key())) {
        std::string known;
        for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
        fail(at(where, it.key()), "unknown field (expected one of " + known + ")");
      }
  }
  float number(const json& j, const std::string& where, const char* key, std::optional<float> fallback = {}) const {
    if (!j.contains(key)) {
      if (fallback) return *fallback;
      fail(at(where, key), "missing, expected a number");
    }
    if (!j[key].is_number()) fail(at(where, key), "expected a number");
    const float v = j[key].get<float>();
    if (!std::isfinite(v)) fail(at(where, key), "expected a finite number");
    return v;
  }
  V3 vec(const json& j, const std::string& where, const char* key, std::optional<V3> fallback = {}) const {
    if (!j.contains(key)) {
      if (fallback) return *fallback;
      fail(at(where, key), "missing, expected [x, y, z]");
    }
    const json& a = j[key];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
      fail(at(where, key), "expected an array of three numbers [x, y, z]");
    const V3 v{a[0].get<float>(), a[1].get<float>(), a[2].get<float>()};
    if (!finite(v)) fail(at(where, key), "expected three finite numbers (as floats)");
    return v;
  }
  // "segments": [a, b], integers of at least 3, a × b bounded so that a typo cannot ask for gigabytes.
  std::array<int, 2> segments(const json& j, const std::string& where, std::array<int, 2> fallback) const {
    if (!j.contains("segments")) return fallback;
    const json& a = j["segments"];
    const std::string at = where + ".segments";
    if (!a.is_array() || a.size() != 2) fail(at, "expected two integers [around, across]");
    std::array<int, 2> out{};
    for (int k = 0; k < 2; ++k) {
      if (!a[k].is_number_integer() || a[k].get<long long>() < 3 || a[k].get<long long>() > 100000)
        fail(at + "[" + std::to_string(k) + "]", "expected an integer from 3 to 100000");
      out[k] = a[k].get<int>();
    }
    if (static_cast<long long>(out[0]) * out[1] > kMaxSegments)
      fail(at, "expected at most " + std::to_string(kMaxSegments) + " segments in all (around × across)");
    return out;
  }
  // "center", "axis" (non-zero) and "spin_deg" (about the axis) of a generated mesh.
  Placement placement(const json& j, const std::string& where, V3 default_axis) const {
    Placement p;
    p.center = vec(j, where, "center");
    p.axis = vec(j, where, "axis", default_axis);
    if (!(length(p.axis) > 0) || !finite(normalize(p.axis)))
      fail(where + ".axis", "expected a non-zero direction [x, y, z]");
    p.spin_deg = number(j, where, "spin_deg", 0.0f);
    return p;
  }
  std::string string(const json& j, const std::string& where, const char* key) const {
    if (!j.contains(key)) fail(at(where, key), "missing, expected a string");
    if (!j[key].is_string()) fail(at(where, key), "expected a string");
    return j[key].get<std::string>();
  }
};

// "film_nm": d, or "film_ramp": {"from": p, "to": q, "thickness_nm": [a, b]}, on a metal compiled with a film.
void parse_film(const Reader& r, const json& j, const std::string& where, const MetalLibrary& metals, Material& m) {
  if (!j.contains("film_nm") && !j.contains("film_ramp")) return;
  const nklut::FilmLut* f = metals.luts[m.metal].film;
  if (!f)
    r.fail(where + ".metal", "'" + std::string(metals.luts[m.metal].meta.name) +
                                 "' has no film: compile a catalog entry with \"film\" to coat it");
  auto check = [&](float d, const std::string& at) {
    if (!(d >= f->d_min_nm && d <= f->d_max_nm))
      r.fail(at, "expected a thickness in the compiled range " + std::to_string(f->d_min_nm) + "-" +
                     std::to_string(f->d_max_nm) + " nm");
  };
  if (j.contains("film_nm")) {
    m.film_nm = r.number(j, where, "film_nm", 0.0f);
    check(m.film_nm, where + ".film_nm");
    return;
  }
  const json& ramp = j["film_ramp"];
  const std::string at = where + ".film_ramp";
  r.only(ramp, at, {"from", "to", "thickness_nm"});
  m.film_ramp = true;
  m.film_from = r.vec(ramp, at, "from", V3{});
  m.film_to = r.vec(ramp, at, "to", V3{});
  if (!(dot(m.film_to - m.film_from, m.film_to - m.film_from) > 0))
    r.fail(at + ".to", "expected a point other than 'from'");
  if (!ramp.contains("thickness_nm") || !ramp["thickness_nm"].is_array() || ramp["thickness_nm"].size() != 2 ||
      !ramp["thickness_nm"][0].is_number() || !ramp["thickness_nm"][1].is_number())
    r.fail(at + ".thickness_nm", "expected [from_nm, to_nm]");
  m.film_nm = ramp["thickness_nm"][0].get<float>(), m.film_nm_to = ramp["thickness_nm"][1].get<float>();
  check(m.film_nm, at + ".thickness_nm[0]");
  check(m.film_nm_to, at + ".thickness_nm[1]");
}

// "ior": n, or "ior_dataset": a dataset file (dispersion.h), exclusive.
void parse_dielectric(const Reader& r, const json& j, const std::string& where, Scene& s, Material& m) {
  r.only(j, where, {"type", "ior", "ior_dataset", "emission"});
  m.type = MaterialType::dielectric;
  if (j.contains("ior") && j.contains("ior_dataset"))
    r.fail(where + ".ior_dataset", "give either 'ior' (a constant index) or 'ior_dataset' (a file), not both");
  if (j.contains("ior_dataset")) {
    const std::string file = r.string(j, where, "ior_dataset");
    try {
      s.dielectrics.push_back(load_dielectric_ior(file, r.data_roots));
    } catch (const std::exception& e) {
      r.fail(where + ".ior_dataset", e.what());
    }
    m.dispersion = static_cast<int>(s.dielectrics.size()) - 1;
    m.ior = s.dielectrics.back().n_d;
    return;
  }
  m.ior = r.number(j, where, "ior", 1.5f);
  if (!(m.ior > 0)) r.fail(where + ".ior", "expected a positive index of refraction");
}

Material parse_material(const Reader& r, const json& j, const std::string& where, Scene& s) {
  const MetalLibrary& metals = s.metals;
  if (!j.is_object()) r.fail(where, "expected a material object or the name of one in 'materials'");
  Material m;
  const std::string type = j.contains("type") ? r.string(j, where, "type") : j.contains("metal") ? "conductor" : "";
  if (type == "diffuse") {
    r.only(j, where, {"type", "albedo", "emission"});
    m.albedo = to_color(r.vec(j, where, "albedo", V3{0.8f, 0.8f, 0.8f}));
    for (int c = 0; c < 3; ++c)  // a reflectance: above 1 a surface would create energy, below 0 absorb negatively
      if (!(m.albedo[c] >= 0 && m.albedo[c] <= 1))
        r.fail(where + ".albedo[" + std::to_string(c) + "]",
               "expected a reflectance in [0, 1], got " + fmt::format("{}", m.albedo[c]));
  } else if (type == "conductor") {
    r.only(j, where, {"type", "metal", "roughness", "scratches", "emission", "film_nm", "film_ramp"});
    m.type = MaterialType::conductor;
    const std::string name = r.string(j, where, "metal");
    m.metal = metals.find(name);
    if (m.metal < 0) r.fail(where + ".metal", "unknown metal '" + name + "'; known metals: " + metals.known_names());
    m.roughness = r.number(j, where, "roughness", 0.0f);
    m.scratches = r.number(j, where, "scratches", 0.0f);
    if (m.roughness < 0 || m.roughness > 1)
      r.fail(where + ".roughness", "expected a GGX alpha (not r = sqrt(alpha)) in [0, 1]");
    if (m.scratches < 0) r.fail(where + ".scratches", "expected a non-negative density");
    parse_film(r, j, where, metals, m);
  } else if (type == "dielectric") {
    parse_dielectric(r, j, where, s, m);
  } else {
    r.fail(where + ".type", "expected \"diffuse\", \"conductor\" or \"dielectric\"" +
                                (type.empty() ? std::string() : ", got \"" + type + "\""));
  }
  m.emission = to_color(r.vec(j, where, "emission", V3{0, 0, 0}));
  if (m.emission.r < 0 || m.emission.g < 0 || m.emission.b < 0)
    r.fail(where + ".emission", "expected non-negative radiance");
  return m;
}

// "camera": {"position", "look_at", "up", "fov", "aperture", "focus_distance"}, each with a default.
void parse_camera(const Reader& r, const json& c, Camera& cam) {
  r.only(c, "camera", {"position", "look_at", "up", "fov", "aperture", "focus_distance"});
  cam.position = r.vec(c, "camera", "position", cam.position);
  cam.look_at = r.vec(c, "camera", "look_at", cam.look_at);
  cam.up = r.vec(c, "camera", "up", cam.up);
  cam.vfov_deg = r.number(c, "camera", "fov", cam.vfov_deg);
  cam.aperture = r.number(c, "camera", "aperture", 0.0f);
  cam.focus_distance = r.number(c, "camera", "focus_distance", 0.0f);
  if (!(cam.vfov_deg > 0 && cam.vfov_deg < 180))
    r.fail("camera.fov", "expected a vertical field of view in (0, 180) degrees");
  if (cam.aperture < 0) r.fail("camera.aperture", "expected a non-negative lens radius");
  if (length(cam.position - cam.look_at) == 0) r.fail("camera.look_at", "must differ from camera.position");
  if (length(cross(cam.up, cam.position - cam.look_at)) == 0)
    r.fail("camera.up", "must not be parallel to the view direction");
}

// "environment": a uniform radiance [r, g, b], or a map {"file": lat-long EXR relative to the scene file,
// "rotation_deg": about +y, "intensity": scale}.
void parse_environment(const Reader& r, const json& j, const std::filesystem::path& dir, Scene& s) {
  if (j.contains("environment") && j["environment"].is_object()) {
    const json& e = j["environment"];
    r.only(e, "environment", {"file", "rotation_deg", "intensity"});
    const std::string file = (dir / r.string(e, "environment", "file")).string();
    const float rotation = r.number(e, "environment", "rotation_deg", 0.0f),
                intensity = r.number(e, "environment", "intensity", 1.0f);
    if (intensity < 0) r.fail("environment.intensity", "expected a non-negative scale");
    try {
      s.environment_map = std::make_shared<const EnvironmentMap>(load_environment_map(file, rotation, intensity, EnvSpectra::later));
    } catch (const std::exception& ex) {
      r.fail("environment.file", ex.what());
    }
  } else {
    if (j.contains("environment") && !j["environment"].is_array())
      r.fail("environment",
             "expected a uniform radiance [r, g, b] or a map {\"file\": \"x.exr\", \"rotation_deg\": a, \"intensity\": "
             "s}");
    s.environment = to_color(r.vec(j, "", "environment", V3{0, 0, 0}));
  }
}

// One object of "objects" (its material already resolved): a sphere, quad, mesh, torus or coin.
void parse_object(const Reader& r, const json& o, const std::string& where, int material,
                  const std::filesystem::path& dir, Scene& s) {
  const std::string type = r.string(o, where, "type");
  if (type == "sphere") {
    r.only(o, where, {"type", "center", "radius", "material"});
    const float radius = r.number(o, where, "radius");
    if (!(radius > 0)) r.fail(where + ".radius", "expected a positive radius");
    s.spheres.push_back({r.vec(o, where, "center"), radius, material});
  } else if (type == "quad") {
    r.only(o, where, {"type", "corner", "u", "v", "material"});
    const V3 u = r.vec(o, where, "u"), v = r.vec(o, where, "v");
    if (!(length(cross(u, v)) > 0))
      r.fail(where, "expected a quad of non-zero area: 'u' and 'v' must be non-zero and not parallel");
    s.quads.emplace_back(r.vec(o, where, "corner"), u, v, material);
  } else if (type == "mesh") {
    r.only(o, where, {"type", "file", "scale", "translate", "material"});
    const std::string file = (dir / r.string(o, where, "file")).string();
    const float scale = r.number(o, where, "scale", 1.0f);
    const V3 translate = r.vec(o, where, "translate", V3{0, 0, 0});
    try {
      s.meshes.emplace_back(load_obj(file, material, scale, translate));
    } catch (const nk::InputError& e) {
      r.fail(where + ".file", e.what());
    }
  } else if (type == "torus") {
    r.only(o, where, {"type", "center", "axis", "spin_deg", "major_radius", "minor_radius", "segments", "material"});
    TorusShape t;
    const Placement at = r.placement(o, where, V3{0, 1, 0});
    t.major_radius = r.number(o, where, "major_radius"), t.minor_radius = r.number(o, where, "minor_radius");
    if (!(t.major_radius > 0)) r.fail(where + ".major_radius", "expected a positive radius");
    if (!(t.minor_radius > 0 && t.minor_radius < t.major_radius))
      r.fail(where + ".minor_radius", "expected a radius in (0, major_radius)");
    const auto seg = r.segments(o, where, {t.segments_u, t.segments_v});
    t.segments_u = seg[0], t.segments_v = seg[1];
    s.meshes.emplace_back(make_torus(t, at, material));
  } else if (type == "coin") {
    r.only(o, where,
           {"type", "center", "axis", "spin_deg", "radius", "thickness", "bevel", "rim_width", "relief", "motif",
            "segments", "material"});
    CoinShape c;
    const Placement at = r.placement(o, where, V3{0, 1, 0});
    c.radius = r.number(o, where, "radius");
    if (!(c.radius > 0)) r.fail(where + ".radius", "expected a positive radius");
    c.thickness = r.number(o, where, "thickness", 0.12f * c.radius);
    if (!(c.thickness > 0)) r.fail(where + ".thickness", "expected a positive thickness");
    c.bevel = r.number(o, where, "bevel", 0.25f * c.thickness);
    if (!(c.bevel > 0 && c.bevel <= c.thickness / 2 && c.bevel < c.radius))
      r.fail(where + ".bevel", "expected a radius in (0, thickness / 2] and below the coin's radius");
    c.rim_width = r.number(o, where, "rim_width", 0.08f * c.radius);
    if (!(c.rim_width >= 0 && c.rim_width < c.radius - c.bevel))
      r.fail(where + ".rim_width", "expected a width in [0, radius - bevel)");
    c.relief = r.number(o, where, "relief", 0.12f * c.thickness);
    if (!(c.relief >= 0 && c.relief < c.thickness / 2))
      r.fail(where + ".relief", "expected a height in [0, thickness / 2)");
    const std::string motif = o.contains("motif") ? r.string(o, where, "motif") : "star";
    if (motif != "star" && motif != "none")
      r.fail(where + ".motif", "expected \"star\" or \"none\", got \"" + motif + "\"");
    c.motif = motif == "star" ? CoinMotif::star : CoinMotif::none;
    const auto seg = r.segments(o, where, {c.segments, c.face_rings});
    c.segments = seg[0], c.face_rings = seg[1];
    s.meshes.emplace_back(make_coin(c, at, material));
  } else {
    r.fail(where + ".type", "expected \"sphere\", \"quad\", \"mesh\", \"torus\" or \"coin\", got \"" + type + "\"");
  }
}

}  // namespace

Scene load_scene_file(const std::string& path, MetalLibrary metals, const std::string& data_dir) {
  return load_scene_text(path, nk::read_file_text(path), std::move(metals), data_dir);
}

Scene load_scene_text(const std::string& path, const std::string& text, MetalLibrary metals,
                      const std::string& data_dir) {
  const json j = nk::parse_json_text(path, text);
  const Reader r{path, nk::data_search_path(data_dir)};
  r.only(j, "", {"camera", "environment", "materials", "objects", "comment"});
  Scene s;
  s.metals = std::move(metals);
  if (j.contains("camera")) parse_camera(r, j["camera"], s.camera);
  const auto dir = std::filesystem::path(path).parent_path();
  parse_environment(r, j, dir, s);
  std::map<std::string, int> named;
  if (j.contains("materials")) {
    if (!j["materials"].is_object()) r.fail("materials", "expected an object of named materials");
    for (auto it = j["materials"].begin(); it != j["materials"].end(); ++it) {
      s.materials.push_back(parse_material(r, it.value(), "materials." + it.key(), s));
      named[it.key()] = static_cast<int>(s.materials.size()) - 1;
    }
  }
  if (!j.contains("objects") || !j["objects"].is_array()) r.fail("objects", "missing, expected an array of objects");
  for (size_t i = 0; i < j["objects"].size(); ++i) {
    const json& o = j["objects"][i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (!o.is_object()) r.fail(where, "expected an object");
    if (!o.contains("material")) r.fail(where + ".material", "missing, expected a material name or object");
    int material;
    if (o["material"].is_string()) {
      auto it = named.find(o["material"].get<std::string>());
      if (it == named.end())
        r.fail(where + ".material", "no material named '" + o["material"].get<std::string>() + "' in 'materials'");
      material = it->second;
    } else {
      s.materials.push_back(parse_material(r, o["material"], where + ".material", s));
      material = static_cast<int>(s.materials.size()) - 1;
    }
    parse_object(r, o, where, material, dir, s);
  }
  s.collect_lights();
  return s;
}

}  // namespace nkr
