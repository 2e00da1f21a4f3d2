// The tables as half-float GPU textures (OpenEXR and KTX2), texel centres on the entries (texture_layout.h).
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <Imath/half.h>

#include <fmt/format.h>

#include "gpu_outputs.h"
#include "image_io.h"
#include "ktx2.h"
#include "recipe_attributes.h"

namespace nk::gpu {

namespace {

constexpr const char* kSampling =
    "bilinear filtering (GL_LINEAR / D3D FILTER_MIN_MAG_LINEAR_MIP_POINT), CLAMP_TO_EDGE on both axes, one level (no "
    "mipmaps); "
    "linear values: upload as a float format (RGBA16F), never as sRGB; row 0 is texture coordinate v = 0 (no flip)";

// How to sample every texture, and the recipe it was compiled with (the same attributes as metals.exr's).
std::vector<Attribute> common(const CompileResult& r) {
  std::vector<Attribute> a{{"nkc_sampling", kSampling}};
  for (Attribute& x : recipe_attributes(r.recipe)) a.push_back(std::move(x));
  return a;
}

Texture lut_texture(const CompileResult& r) {
  const Recipe& s = r.recipe;
  Texture t{"metals_lut_half", {s.angles, static_cast<int>(r.materials.size()), {}}, {}, "nkc_materials", {}};
  for (const CompiledMaterial& m : r.materials) {
    t.rows.push_back(m.entry.name);
    for (const Vec3& v : m.rgb)
      for (double x : v) t.image.rgb.push_back(static_cast<float>(x));
  }
  const bool theta = s.param == AngleParam::theta;
  t.attributes = {
      {"nkc_layout",
       "row y = material nkc_materials[y] (a coated material's row is its bare substrate); column x = LUT entry x, "
       "0 normal incidence to width-1 grazing; the texel centre of entry x is u = (x + 0.5)/width"},
      {"nkc_axes", theta ? "entry x at theta = 90 deg x/(width-1)" : "entry x at cos theta = 1 - x/(width-1)"},
      {"nkc_mapping",
       std::string(theta ? "t = acos(clamp(cos_theta, 0, 1)) (2/pi) (width-1)"
                         : "t = (1 - clamp(cos_theta, 0, 1)) (width-1)") +
           "; entries floor(t) and floor(t) + 1 of row y blended with weight t - floor(t) (nk_lut.glsl: nk_lut, by "
           "texel fetches; a filtered read is at u = (t + 0.5)/width, v = (row + 0.5)/height, nk_lut_uv)"}};
  for (auto& a : common(r)) t.attributes.push_back(a);
  return t;
}

Texture rough_texture(const CompileResult& r) {
  const AlbedoTables& a = r.albedo;
  const int blocks = static_cast<int>(r.materials.size()) + 1;
  Texture t{"metals_rough_half", {a.mu_count, a.r_count * blocks, {}}, {}, "nkc_blocks", {"ggx_albedo"}};
  for (double e : a.e)
    for (int c = 0; c < 3; ++c) t.image.rgb.push_back(static_cast<float>(e));
  for (const CompiledMaterial& m : r.materials) {
    t.rows.push_back(m.entry.name);
    for (const Vec3& v : m.rough.e_f)
      for (double x : v) t.image.rgb.push_back(static_cast<float>(x));
  }
  t.attributes = {
      {"nkc_layout",
       fmt::format(
           "{} blocks of r_count = {} rows: block 0 = ggx_albedo E(mu, r) for F = 1 (R = G = B), block m+1 = material "
           "nkc_blocks[m+1]'s E_F(mu, r), its single-scatter GGX albedo with its Fresnel (height-correlated Smith)",
           blocks, a.r_count)},
      {"nkc_axes", fmt::format("in a block, row i = roughness r_i = i/(r_count-1) (alpha = r^2), column j = mu_j = "
                               "j/(mu_count-1), mu = cos theta "
                               "of the view direction: column 0 grazing, row 0 the mirror; mu_count = {}",
                               a.mu_count)},
      {"nkc_mapping",
       "u = (clamp(mu, 0, 1) (mu_count-1) + 0.5)/mu_count; v = (b r_count + clamp(r, 0, 1) (r_count-1) + 0.5)/height, "
       "b the block "
       "(nk_lut.glsl: nk_rough_uv); nk_rough_ef and nk_ggx_albedo fetch the four texels and blend them, so that no "
       "filtered read reaches into the next block"}};
  for (auto& c : common(r)) t.attributes.push_back(c);
  return t;
}

Texture film_texture(const CompiledMaterial& m, const CompileResult& r) {
  const FilmTables& f = *m.film;
  Texture t{m.entry.name + "_film_half", {f.axes.mu_count, f.axes.d_count, {}}, {}, "", {}};
  for (const Vec3& v : f.rgb)
    for (double x : v) t.image.rgb.push_back(static_cast<float>(x));
  t.attributes = {
      {"nkc_material", m.entry.name},
      {"nkc_substrate", m.table.source},
      {"nkc_film", f.table.source},
      {"nkc_layout", "row y = film thickness entry, column x = angle entry; d-major as in <name>_film.exr"},
      {"nkc_axes", fmt::format("column x: cos theta = (1 - x/(width-1))^2 (uniform in sqrt(cos theta): x = 0 normal "
                               "incidence, width-1 grazing); "
                               "row y: d = d_min + (d_max - d_min) y/(height-1) nm, d_min = {} nm, d_max = {} nm",
                               f.axes.d_min_nm, f.axes.d_max_nm)},
      {"nkc_thickness_range_nm", fmt::format("{} {}", f.axes.d_min_nm, f.axes.d_max_nm)},
      {"nkc_mapping",
       "u = ((1 - sqrt(clamp(cos_theta, 0, 1))) (width-1) + 0.5)/width; v = ((clamp(d, d_min, d_max) - d_min)/(d_max - "
       "d_min) "
       "(height-1) + 0.5)/height (nk_lut.glsl: nk_film_uv)"}};
  for (auto& c : common(r)) t.attributes.push_back(c);
  return t;
}

}  // namespace

std::vector<Texture> gpu_textures(const CompileResult& r) {
  if (r.materials.empty()) throw std::runtime_error("no materials to write");
  std::vector<Texture> out{lut_texture(r), rough_texture(r)};
  for (const CompiledMaterial& m : r.materials)
    if (m.film) out.push_back(film_texture(m, r));
  return out;
}

void write_half_exr(const std::string& file, const std::string& path, const Texture& t, const ColorSpace& cs) {
  const int w = t.image.width, h = t.image.height;
  std::vector<Imath::half> px(t.image.rgb.size());
  for (size_t i = 0; i < px.size(); ++i) px[i] = Imath::half(t.image.rgb[i]);  // round to nearest even
  Imf::Header header = nk::exr_header(w, h, cs);
  insert_exr_attributes(header, t.attributes);
  if (!t.rows.empty()) header.insert(t.rows_key, Imf::StringVectorAttribute(t.rows));
  for (const char* ch : {"R", "G", "B"}) header.channels().insert(ch, Imf::Channel(Imf::HALF));
  try {
    Imf::OutputFile out(file.c_str(), header);
    Imf::FrameBuffer fb;
    const size_t stride = 3 * sizeof(Imath::half);
    char* base = reinterpret_cast<char*>(px.data());
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0   ? "R"
                : c == 1 ? "G"
                         : "B",
                Imf::Slice(Imf::HALF, base + c * sizeof(Imath::half), stride, stride * w));
    out.setFrameBuffer(fb);
    out.writePixels(h);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write OpenEXR: " + e.what());
  }
}

std::string ktx2_bytes(const Texture& t, const std::string& space) {
  std::vector<uint16_t> rgba;
  rgba.reserve(t.image.rgb.size() / 3 * 4);
  for (size_t i = 0; i < t.image.rgb.size(); i += 3) {
    for (int c = 0; c < 3; ++c) rgba.push_back(Imath::half(t.image.rgb[i + c]).bits());
    rgba.push_back(Imath::half(1.0f).bits());
  }
  std::vector<std::pair<std::string, std::string>> kv;
  for (const Attribute& a : t.attributes) kv.emplace_back(a.key, attribute_text(a));
  kv.emplace_back("KTXorientation", "rd");  // x to the right, y down: row 0 first, as in the EXR
  kv.emplace_back("KTXwriter", "nkc");
  if (!t.rows.empty()) {
    std::string rows;
    for (const std::string& n : t.rows) rows += (rows.empty() ? "" : ",") + n;
    kv.emplace_back(t.rows_key, rows);
  }
  const Ktx2Primaries primaries = space == "rec2020"  ? Ktx2Primaries::bt2020
                                  : space == "acescg" ? Ktx2Primaries::acescg
                                                      : Ktx2Primaries::bt709;
  return ktx2_rgba16f(t.image.width, t.image.height, rgba, kv, primaries);
}

}  // namespace nk::gpu
