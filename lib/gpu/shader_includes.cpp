// nk_lut.glsl and nk_lut.hlsl: the texture-coordinate mappings of texture_layout.h and the lookups built on
// them, with the sizes, rows and ranges of this compile as macros. One writer for both languages: they
// differ only in type names and the sampling call.
#include <cctype>

#include <fmt/format.h>

#include "gpu_outputs.h"

namespace nk::gpu {

std::string macro_name(const std::string& material) {
  std::string s;
  for (char c : material)
    s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::toupper(static_cast<unsigned char>(c)))
                                                     : '_';
  return s;
}

namespace {

struct Dialect {
  const char *guard, *vec2, *vec3, *ivec2, *file;
  std::string (*sample)(const char* tex, const char* uv);  // the filtered read at level 0 (a 4-vector)
  std::string (*fetch)(const char* tex, const char* xy);   // the unfiltered texel at integer xy, level 0
  const char* mix;                                         // linear blend: mix / lerp
};

std::string glsl_sample(const char* tex, const char* uv) { return fmt::format("textureLod({}, {}, 0.0)", tex, uv); }
std::string hlsl_sample(const char* tex, const char* uv) {
  return fmt::format("{}.SampleLevel({}_sampler, {}, 0.0)", tex, tex, uv);
}
std::string glsl_fetch(const char* tex, const char* xy) { return fmt::format("texelFetch({}, {}, 0)", tex, xy); }
std::string hlsl_fetch(const char* tex, const char* xy) { return fmt::format("{}.Load(int3({}, 0))", tex, xy); }

std::string include_text(const CompileResult& r, const Dialect& d) {
  const Recipe& s = r.recipe;
  const AlbedoTables& a = r.albedo;
  const bool hlsl = d.vec2[0] == 'f';
  const std::string tex = hlsl ? "Texture2D<float4> {0}, SamplerState {0}_sampler" : "sampler2D {0}";
  auto param = [&](const char* name) { return fmt::format(fmt::runtime(tex), name); };
  std::string o;
  o += fmt::format(
      "// {}: look up the metals nkc compiled, on the GPU. Written by nkc beside metals_lut_half.exr/.ktx2, "
      "metals_rough_half.exr/.ktx2\n"
      "// and <name>_film_half.exr/.ktx2; include it after your #version (GLSL) or at the top (HLSL).\n"
      "// Bind each texture as it was written: a float format (RGBA16F; never an sRGB format, the values are linear "
      "{}),\n"
      "// linear (bilinear) filtering, CLAMP_TO_EDGE, one level. Texel centres sit on the table's entries: entry i of "
      "an\n"
      "// n-texel axis is at (i + 0.5)/n, so a fractional entry index t maps to (t + 0.5)/n and the hardware "
      "interpolates\n"
      "// entries floor(t) and floor(t) + 1 exactly as nk_lut.h's lookups do; the edges are never sampled beyond.\n"
      "// The two atlases (metals_lut_half: a row per material; metals_rough_half: a block per material) are read "
      "texel by\n"
      "// texel and blended here instead: a filtered read at a row's exact centre can still take 1/256 of the next "
      "row, another\n"
      "// material (measured on Mesa's llvmpipe; the sub-texel weight is quantised), while the film tables are one "
      "table each.\n"
      "// Compile: illuminant {}, {}, {} entries {}.\n"
      "#ifndef {}\n#define {}\n\n",
      d.file, s.space, s.illuminant, s.observer, s.angles, to_string(s.param), d.guard, d.guard);

  o += fmt::format(
      "// metals_lut_half: NK_LUT_ENTRIES x NK_LUT_ROWS, row = material, entry 0 normal incidence, entry "
      "NK_LUT_ENTRIES-1 grazing.\n"
      "#define NK_LUT_ENTRIES {}\n#define NK_LUT_ROWS {}\n#define NK_LUT_UNIFORM_THETA {}\n",
      s.angles, r.materials.size(), s.param == AngleParam::theta ? 1 : 0);
  for (size_t i = 0; i < r.materials.size(); ++i)
    o += fmt::format("#define NK_ROW_{} {}\n", macro_name(r.materials[i].entry.name), i);

  o += fmt::format(
      "\n// metals_rough_half: NK_ROUGH_BLOCKS blocks of NK_ROUGH_R rows x NK_ROUGH_MU columns; mu_j = "
      "j/(NK_ROUGH_MU-1),\n"
      "// r_i = i/(NK_ROUGH_R-1) with GGX alpha = r^2. Block 0: E(mu, r) for F = 1; block NK_BLOCK_<NAME>: that "
      "metal's E_F(mu, r).\n"
      "#define NK_ROUGH_MU {}\n#define NK_ROUGH_R {}\n#define NK_ROUGH_BLOCKS {}\n#define NK_BLOCK_GGX_ALBEDO 0\n",
      a.mu_count, a.r_count, r.materials.size() + 1);
  for (size_t i = 0; i < r.materials.size(); ++i)
    o += fmt::format("#define NK_BLOCK_{} {}\n", macro_name(r.materials[i].entry.name), i + 1);

  o += "\n// <name>_film_half: NK_FILM_SIZE_<NAME> = (angle entries, thickness entries); angle entry i at cos theta = "
       "(1 - i/(n-1))^2,\n"
       "// thickness entry j at d = NK_FILM_RANGE_NM_<NAME>.x + j/(m-1) (y - x) nm.\n";
  for (const CompiledMaterial& m : r.materials) {
    if (!m.film) continue;
    const FilmAxes& f = m.film->axes;
    o += fmt::format("#define NK_FILM_SIZE_{0} {1}({2}, {3})\n#define NK_FILM_RANGE_NM_{0} {4}({5:.1f}, {6:.1f})\n",
                     macro_name(m.entry.name), d.ivec2, f.mu_count, f.d_count, d.vec2, f.d_min_nm, f.d_max_nm);
  }

  const char *v2 = d.vec2, *v3 = d.vec3, *iv2 = d.ivec2;
  o += fmt::format(R"(
// The fractional entry index t in [0, NK_LUT_ENTRIES - 1] at cos theta (clamped to [0, 1]; NaN gives grazing).
float nk_lut_t(float cos_theta) {{
  float c = clamp(cos_theta, 0.0, 1.0);
#if NK_LUT_UNIFORM_THETA
  return acos(c) * (2.0 / 3.14159265358979) * float(NK_LUT_ENTRIES - 1);
#else
  return (1.0 - c) * float(NK_LUT_ENTRIES - 1);
#endif
}}

// Texture coordinate of a material's row at cos theta, for a filtered read of its own.
{0} nk_lut_uv(float cos_theta, int row) {{
  return {0}((nk_lut_t(cos_theta) + 0.5) / float(NK_LUT_ENTRIES), (float(row) + 0.5) / float(NK_LUT_ROWS));
}}

// Reflectance (linear RGB) of material `row` (NK_ROW_<NAME>) at cos theta: nklut::lookup on the GPU, entries
// floor(t) and floor(t) + 1 of the row blended with weight t - floor(t), as nk_lut.h does.
{1} nk_lut({2}, int row, float cos_theta) {{
  float t = nk_lut_t(cos_theta);
  int i = min(int(t), NK_LUT_ENTRIES - 2);
  return {10}({3}.rgb, {11}.rgb, t - float(i));
}}

// Texture coordinate in block `block` of the rough tables at (mu, r), both clamped to [0, 1].
{0} nk_rough_uv(float mu, float r, int block) {{
  float tm = clamp(mu, 0.0, 1.0) * float(NK_ROUGH_MU - 1);
  float tr = clamp(r, 0.0, 1.0) * float(NK_ROUGH_R - 1);
  return {0}((tm + 0.5) / float(NK_ROUGH_MU), (float(block * NK_ROUGH_R) + tr + 0.5) / float(NK_ROUGH_R * NK_ROUGH_BLOCKS));
}}

// Block `block` of the rough tables at (mu, r), both clamped: the four texels around it blended as nk_lut.h's
// bilinear does, so that no filtered read reaches into the next block.
{1} nk_rough_texel({4}, int block, float mu, float r) {{
  float tm = clamp(mu, 0.0, 1.0) * float(NK_ROUGH_MU - 1);
  float tr = clamp(r, 0.0, 1.0) * float(NK_ROUGH_R - 1);
  int j = min(int(tm), NK_ROUGH_MU - 2), i = min(int(tr), NK_ROUGH_R - 2);
  int y = block * NK_ROUGH_R + i;
  {1} lo = {10}({12}.rgb, {13}.rgb, tm - float(j));
  {1} hi = {10}({14}.rgb, {15}.rgb, tm - float(j));
  return {10}(lo, hi, tr - float(i));
}}

// E(mu, r): directional albedo of the single-scatter GGX lobe for F = 1 (nklut::ggx_albedo).
float nk_ggx_albedo({4}, float mu, float r) {{
  return nk_rough_texel({5}, NK_BLOCK_GGX_ALBEDO, mu, r).r;
}}

// E_F(mu, r) of metal `block` (NK_BLOCK_<NAME>): its single-scatter albedo with its exact Fresnel (the split-sum DFG term).
{1} nk_rough_ef({4}, int block, float mu, float r) {{
  return nk_rough_texel({5}, block, mu, r);
}}

// Texture coordinate in a coated material's film table at cos theta and thickness d_nm (both clamped);
// size = NK_FILM_SIZE_<NAME>, range_nm = NK_FILM_RANGE_NM_<NAME>.
{0} nk_film_uv(float cos_theta, float d_nm, {7} size, {0} range_nm) {{
  float ti = (1.0 - sqrt(clamp(cos_theta, 0.0, 1.0))) * float(size.x - 1);
  float tj = (clamp(d_nm, range_nm.x, range_nm.y) - range_nm.x) / (range_nm.y - range_nm.x) * float(size.y - 1);
  return {0}((ti + 0.5) / float(size.x), (tj + 0.5) / float(size.y));
}}

// Reflectance of a coated material under a film d_nm thick (nklut::lookup_film).
{1} nk_film({8}, float cos_theta, float d_nm, {7} size, {0} range_nm) {{
  return {9}.rgb;
}}

#endif
)",
                   v2, v3, param("lut"), d.fetch("lut", fmt::format("{}(i, row)", iv2).c_str()), param("rough"),
                   hlsl ? "rough, rough_sampler" : "rough", "", iv2, param("film"),
                   d.sample("film", "nk_film_uv(cos_theta, d_nm, size, range_nm)"), d.mix,
                   d.fetch("lut", fmt::format("{}(i + 1, row)", iv2).c_str()),
                   d.fetch("rough", fmt::format("{}(j, y)", iv2).c_str()),
                   d.fetch("rough", fmt::format("{}(j + 1, y)", iv2).c_str()),
                   d.fetch("rough", fmt::format("{}(j, y + 1)", iv2).c_str()),
                   d.fetch("rough", fmt::format("{}(j + 1, y + 1)", iv2).c_str()));
  return o;
}

}  // namespace

std::string glsl_include(const CompileResult& r) {
  return include_text(r,
                      Dialect{"NK_LUT_GLSL", "vec2", "vec3", "ivec2", "nk_lut.glsl", glsl_sample, glsl_fetch, "mix"});
}

std::string hlsl_include(const CompileResult& r) {
  return include_text(
      r, Dialect{"NK_LUT_HLSL", "float2", "float3", "int2", "nk_lut.hlsl", hlsl_sample, hlsl_fetch, "lerp"});
}

}  // namespace nk::gpu
