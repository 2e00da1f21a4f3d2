// The float32 OpenEXR tables, each with the recipe's attributes and the colour space's chromaticities (so
// viewers show it right): metals.exr, every LUT as one row (width N); metals_rough.exr, the albedo and each
// metal's E_F as blocks; <name>_film.exr, a coated material's (angle × thickness) table.
#include <ImfDoubleAttribute.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>

#include <filesystem>

#include "image_io.h"
#include "outputs.h"
#include "recipe_attributes.h"

namespace nk {
namespace {

void write_exr_atlas(const std::string& file, const std::string& path, const CompileResult& r) {
  const Recipe& s = r.recipe;
  const int w = s.angles, h = static_cast<int>(r.materials.size());
  if (h == 0) throw std::runtime_error(path + ": no materials to write");
  std::vector<float> pixels(static_cast<size_t>(w) * h * 3);
  std::vector<std::string> names;
  for (int y = 0; y < h; ++y) {
    names.push_back(r.materials[y].entry.name);
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        pixels[(static_cast<size_t>(y) * w + x) * 3 + c] = static_cast<float>(r.materials[y].rgb[x][c]);
  }
  const ColorSpace& cs = r.colorimetry.space;
  Imf::Header header = exr_header(w, h, cs);
  header.insert("nkc_materials", Imf::StringVectorAttribute(names));
  header.insert(
      "nkc_layout",
      Imf::StringAttribute("row y = material nkc_materials[y]; column x = LUT entry x, 0 normal to N-1 grazing"));
  insert_exr_attributes(header, recipe_attributes(s));
  write_exr_file(file, header, pixels, path);
}

void write_film_exr(const std::string& file, const std::string& path, const CompiledMaterial& m,
                    const CompileResult& r) {
  const FilmTables& f = *m.film;
  std::vector<float> pixels;
  for (const Vec3& v : f.rgb)
    for (double x : v) pixels.push_back(static_cast<float>(x));
  const ColorSpace& cs = r.colorimetry.space;
  Imf::Header header = exr_header(f.axes.mu_count, f.axes.d_count, cs);
  header.insert("nkc_material", Imf::StringAttribute(m.entry.name));
  header.insert("nkc_substrate", Imf::StringAttribute(m.table.source));
  header.insert("nkc_film", Imf::StringAttribute(f.table.source));
  header.insert(
      "nkc_layout",
      Imf::StringAttribute(
          "row y = thickness d = d_min + (d_max - d_min) y/(height-1) nm; column x = angle, mu = cos theta = "
          "(1 - x/(width-1))^2 (uniform in sqrt(mu): x = 0 normal incidence, x = width-1 grazing); linear RGB"));
  header.insert("nkc_thickness_min_nm", Imf::DoubleAttribute(f.axes.d_min_nm));
  header.insert("nkc_thickness_max_nm", Imf::DoubleAttribute(f.axes.d_max_nm));
  insert_exr_attributes(header, recipe_attributes(r.recipe));
  write_exr_file(file, header, pixels, path);
}

void write_rough_exr(const std::string& file, const std::string& path, const CompileResult& r) {
  const AlbedoTables& a = r.albedo;
  const int w = a.mu_count, blocks = static_cast<int>(r.materials.size()) + 1, h = a.r_count * blocks;
  std::vector<float> pixels(static_cast<size_t>(w) * h * 3);
  std::vector<std::string> names{"ggx_albedo"};
  for (int y = 0; y < a.r_count; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) pixels[(static_cast<size_t>(y) * w + x) * 3 + c] = static_cast<float>(a.e[y * w + x]);
  for (size_t m = 0; m < r.materials.size(); ++m) {
    names.push_back(r.materials[m].entry.name);
    const auto& e_f = r.materials[m].rough.e_f;
    for (size_t i = 0; i < e_f.size(); ++i)
      for (int c = 0; c < 3; ++c) pixels[((m + 1) * e_f.size() + i) * 3 + c] = static_cast<float>(e_f[i][c]);
  }
  const ColorSpace& cs = r.colorimetry.space;
  Imf::Header header = exr_header(w, h, cs);
  header.insert("nkc_blocks", Imf::StringVectorAttribute(names));
  header.insert(
      "nkc_layout",
      Imf::StringAttribute(
          "block b = rows b*r_count .. (b+1)*r_count-1: block 0 = ggx_albedo E(mu, r) for F = 1 (R = G = B), block m+1 "
          "= material nkc_blocks[m+1]'s "
          "E_F(mu, r), its single-scatter albedo with its Fresnel; in a block, row i = r_i = i/(r_count-1) (alpha = "
          "r^2), column j = mu_j = "
          "j/(mu_count-1) (mu = cos theta of the view direction; column 0 grazing, row 0 mirror); linear, no flips"));
  header.insert("nkc_model",
                Imf::StringAttribute("GGX (Trowbridge-Reitz), height-correlated Smith G2, single scattering"));
  header.insert("nkc_mu_count", Imf::IntAttribute(a.mu_count));
  header.insert("nkc_r_count", Imf::IntAttribute(a.r_count));
  insert_exr_attributes(header, recipe_attributes(r.recipe));
  write_exr_file(file, header, pixels, path);
}

}  // namespace

void write_exr_tables(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  auto out = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  const auto exr = [&](const std::string& name, const auto& write) {
    files.write(out(name), [&](const std::string& tmp) { write(tmp, out(name)); });
  };
  exr("metals.exr", [&](const std::string& tmp, const std::string& path) { write_exr_atlas(tmp, path, r); });
  exr("metals_rough.exr", [&](const std::string& tmp, const std::string& path) { write_rough_exr(tmp, path, r); });
  for (const CompiledMaterial& m : r.materials)
    if (m.film)
      exr(m.entry.name + "_film.exr",
          [&](const std::string& tmp, const std::string& path) { write_film_exr(tmp, path, m, r); });
}

}  // namespace nk
