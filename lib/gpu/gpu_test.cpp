// The GPU outputs in generated/ against the C++ lookups (nk_lut.h over the generated headers): the half
// textures sampled as hardware bilinear filtering does (texture_layout.h: texel centres, clamp to edge) at the
// texture coordinates nk_lut.glsl computes; the KTX2 files parsed back; the shader includes compiled.
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "gpu_outputs.h"
#include "image_io.h"
#include "ktx2.h"
#include "metals.h"
#include "nk_ggx_albedo.h"

namespace fs = std::filesystem;
using nk::gpu::Image;
using nk::gpu::texel_coord;

namespace {

const std::string kGenerated = std::string(NKC_SOURCE_DIR) + "/generated/";

// Half precision: a value rounds to within 2^-11 relative (4.88e-4: 11 significant bits), and a bilinear blend of two
// rounded values of one sign stays within that of the blend; 5e-6 absolute covers the float arithmetic of the texture
// coordinate (an entry index near 1000 carries ~6e-5 of rounding, times the step between entries).
constexpr double kHalfRelative = 4.9e-4, kAbsolute = 5e-6;

Image load_exr(const std::string& name) {
  Image im;
  im.rgb = nk::read_exr_rgb(kGenerated + name, im.width, im.height);
  return im;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string exr_attribute(const std::string& name, const std::string& key) {
  Imf::InputFile f((kGenerated + name).c_str());
  const auto* a = f.header().findTypedAttribute<Imf::StringAttribute>(key);
  return a ? a->value() : std::string();
}

// Angles to try: a fine grid over [0, 1] (entries, midpoints and between), the ends, and out-of-range inputs.
std::vector<float> cosines() {
  std::vector<float> c;
  for (int k = 0; k <= 4999; ++k) c.push_back(static_cast<float>(k) / 4999);
  for (float x : {-0.5f, 1.5f, 1e-7f, 1 - 1e-7f}) c.push_back(x);
  return c;
}

struct Worst {
  double rel = 0;
  void check(double gpu, double ref, const std::string& what) {
    const double err = std::abs(gpu - ref);
    rel = std::max(rel, err / std::max(std::abs(ref), 1e-3));
    ASSERT_LE(err, kHalfRelative * std::abs(ref) + kAbsolute) << what << ": texture " << gpu << ", nk_lut.h " << ref;
  }
};

int define(const std::string& text, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("#define " + name + " (\\d+)"))) return -1;
  return std::stoi(m[1]);
}

}  // namespace

TEST(GpuTextures, LutRowsSampledBilinearlyAreTheLookup) {
  const Image im = load_exr("metals_lut_half.exr");
  const int n = nklut::catalog[0]->meta.size, rows = static_cast<int>(std::size(nklut::catalog));
  ASSERT_EQ(im.width, n);
  ASSERT_EQ(im.height, rows);
  Worst worst;
  for (int row = 0; row < rows; ++row) {
    const nklut::Lut& lut = *nklut::catalog[row];
    const bool theta = lut.meta.param == nklut::Param::theta;
    for (float c : cosines()) {
      // nk_lut.glsl's nk_lut_uv, then the texture unit.
      const float u = texel_coord(nk::gpu::lut_index(c, n, theta), n), v = texel_coord(static_cast<float>(row), rows);
      float gpu[3];
      im.sample(u, v, gpu);
      const nklut::Rgb ref = nklut::lookup(lut, c);
      for (int ch = 0; ch < 3; ++ch)
        worst.check(gpu[ch], (&ref.r)[ch], std::string(lut.meta.name) + " at cos " + std::to_string(c));
    }
  }
  std::printf("bare LUTs: worst relative difference %.2e (half rounding bound 4.88e-4)\n", worst.rel);
}

TEST(GpuTextures, RoughBlocksSampledBilinearlyAreTheLookup) {
  const Image im = load_exr("metals_rough_half.exr");
  const nklut::GgxAlbedo& a = nklut::ggx_albedo;
  const int blocks = static_cast<int>(std::size(nklut::catalog)) + 1;
  ASSERT_EQ(im.width, a.mu_count);
  ASSERT_EQ(im.height, a.r_count * blocks);
  Worst worst;
  for (int block = 0; block < blocks; ++block) {
    const float* table = block == 0 ? a.e : nklut::catalog[block - 1]->rough->e_f;
    const int channels = block == 0 ? 1 : 3;
    for (int i = 0; i <= 120; ++i)
      for (int j = 0; j <= 120; ++j) {
        const float mu = static_cast<float>(j) / 120 * 1.02f - 0.01f,
                    r = static_cast<float>(i) / 120 * 1.02f - 0.01f;  // a little beyond [0, 1]
        // nk_lut.glsl's nk_rough_uv.
        const float u = texel_coord(nk::gpu::uniform_index(mu, a.mu_count), a.mu_count);
        const float v = texel_coord(static_cast<float>(block * a.r_count) + nk::gpu::uniform_index(r, a.r_count),
                                    a.r_count * blocks);
        float gpu[3];
        im.sample(u, v, gpu);
        for (int ch = 0; ch < 3; ++ch)
          worst.check(gpu[ch], nklut::bilinear(table, channels, channels == 1 ? 0 : ch, a.mu_count, a.r_count, mu, r),
                      "block " + std::to_string(block) + " at mu " + std::to_string(mu) + ", r " + std::to_string(r));
      }
  }
  std::printf("rough E, E_F: worst relative difference %.2e\n", worst.rel);
}

TEST(GpuTextures, FilmTablesSampledBilinearlyAreTheLookup) {
  int coated = 0;
  Worst worst;
  for (const nklut::Lut* lut : nklut::catalog) {
    if (!lut->film) continue;
    ++coated;
    const nklut::FilmLut& f = *lut->film;
    const Image im = load_exr(std::string(lut->meta.name) + "_film_half.exr");
    ASSERT_EQ(im.width, f.mu_count);
    ASSERT_EQ(im.height, f.d_count);
    for (int i = 0; i <= 150; ++i)
      for (int j = 0; j <= 150; ++j) {
        const float c = static_cast<float>(i) / 150;
        const float d =
            static_cast<float>(f.d_min_nm + (f.d_max_nm - f.d_min_nm) * (static_cast<double>(j) / 150 * 1.04 - 0.02));
        // nk_lut.glsl's nk_film_uv.
        const float dd =
            d > f.d_min_nm ? (d < f.d_max_nm ? d : static_cast<float>(f.d_max_nm)) : static_cast<float>(f.d_min_nm);
        const float u = texel_coord(nk::gpu::film_mu_index(c, f.mu_count), f.mu_count);
        const float v = texel_coord(
            static_cast<float>((dd - f.d_min_nm) / (f.d_max_nm - f.d_min_nm)) * static_cast<float>(f.d_count - 1),
            f.d_count);
        float gpu[3];
        im.sample(u, v, gpu);
        const nklut::Rgb ref = nklut::lookup_film(f, c, d);
        for (int ch = 0; ch < 3; ++ch)
          worst.check(gpu[ch], (&ref.r)[ch],
                      std::string(lut->meta.name) + " at cos " + std::to_string(c) + ", d " + std::to_string(d));
      }
  }
  EXPECT_GT(coated, 0);
  std::printf("film tables of %d coated materials: worst relative difference %.2e\n", coated, worst.rel);
}

TEST(GpuTextures, AttributesNameTheMapping) {
  EXPECT_NE(exr_attribute("metals_lut_half.exr", "nkc_mapping").find("u = (t + 0.5)/width"), std::string::npos);
  EXPECT_NE(exr_attribute("metals_lut_half.exr", "nkc_sampling").find("CLAMP_TO_EDGE"), std::string::npos);
  EXPECT_NE(exr_attribute("metals_rough_half.exr", "nkc_axes").find("alpha = r^2"), std::string::npos);
  for (const nklut::Lut* lut : nklut::catalog) {
    if (!lut->film) continue;
    EXPECT_NE(exr_attribute(std::string(lut->meta.name) + "_film_half.exr", "nkc_mapping").find("sqrt"),
              std::string::npos);
  }
}

// Each KTX2 file holds exactly the EXR's half values (A = 1) with a descriptor a loader can trust.
TEST(GpuTextures, Ktx2FilesMatchTheExrTextures) {
  std::vector<std::string> names{"metals_lut_half", "metals_rough_half"};
  for (const nklut::Lut* lut : nklut::catalog)
    if (lut->film) names.push_back(std::string(lut->meta.name) + "_film_half");
  for (const std::string& name : names) {
    const nk::gpu::Ktx2Image k = nk::gpu::read_ktx2(read_bytes(kGenerated + name + ".ktx2"), name + ".ktx2");
    const Image im = load_exr(name + ".exr");
    ASSERT_EQ(k.width, static_cast<uint32_t>(im.width)) << name;
    ASSERT_EQ(k.height, static_cast<uint32_t>(im.height)) << name;
    EXPECT_EQ(k.color_model, 1) << "KHR_DF_MODEL_RGBSDA";
    EXPECT_EQ(k.transfer, 1) << "KHR_DF_TRANSFER_LINEAR: never sRGB-decoded";
    EXPECT_EQ(k.primaries, 1) << "the compile is linear sRGB: BT.709 primaries";
    ASSERT_EQ(k.sample_words.size(), 16u);
    for (int s = 0; s < 4; ++s)
      EXPECT_EQ(k.sample_words[4 * s] >> 24, 0xC0u | (s == 3 ? 15u : static_cast<uint32_t>(s)))
          << "signed float R, G, B, A";
    for (size_t i = 0; i < im.rgb.size() / 3; ++i) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(k.rgba[4 * i + c], im.rgb[3 * i + c]) << name << " texel " << i;
      ASSERT_EQ(k.rgba[4 * i + 3], 1.0f);
    }
    bool orientation = false, mapping = false;
    for (const auto& [key, value] : k.kv) {
      orientation |= key == "KTXorientation" && value == "rd";
      mapping |= key == "nkc_mapping" && value == exr_attribute(name + ".exr", "nkc_mapping");
    }
    EXPECT_TRUE(orientation && mapping) << name;
  }
}

TEST(Ktx2, RoundTripsAndRejectsDamage) {
  nk::gpu::Texture t;
  t.image.width = 3, t.image.height = 2;
  t.image.rgb = {0, 0.5f, 1, 2, -1, 0.25f, 1e-3f, 3, 4, 5, 6, 7, 0.1f, 0.2f, 0.3f, 65504, 0, 1};
  t.attributes = {{"b", "2"}, {"a", "1"}};
  const std::string bytes = nk::gpu::ktx2_bytes(t, "rec2020");
  const nk::gpu::Ktx2Image k = nk::gpu::read_ktx2(bytes, "t.ktx2");
  EXPECT_EQ(k.primaries, 4) << "KHR_DF_PRIMARIES_BT2020";
  ASSERT_EQ(k.kv.size(), 4u);
  EXPECT_EQ(k.kv[0].first, "KTXorientation");  // sorted by byte, as the format requires
  EXPECT_EQ(k.kv[2].first, "a");
  for (size_t i = 0; i < 6; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(k.rgba[4 * i + c], t.image.rgb[3 * i + c], 1e-3 * std::abs(t.image.rgb[3 * i + c]));
  std::string bad = bytes;
  bad[0] = 'X';
  EXPECT_THROW(nk::gpu::read_ktx2(bad, "bad"), std::runtime_error);
  EXPECT_THROW(nk::gpu::read_ktx2(bytes.substr(0, bytes.size() - 1), "short"), std::runtime_error);
}

TEST(ShaderIncludes, ConstantsMatchTheTextures) {
  for (const char* file : {"nk_lut.glsl", "nk_lut.hlsl"}) {
    const std::string text = read_bytes(kGenerated + file);
    const Image lut = load_exr("metals_lut_half.exr"), rough = load_exr("metals_rough_half.exr");
    EXPECT_EQ(define(text, "NK_LUT_ENTRIES"), lut.width) << file;
    EXPECT_EQ(define(text, "NK_LUT_ROWS"), lut.height) << file;
    EXPECT_EQ(define(text, "NK_ROUGH_MU"), rough.width) << file;
    EXPECT_EQ(define(text, "NK_ROUGH_R") * define(text, "NK_ROUGH_BLOCKS"), rough.height) << file;
    for (size_t i = 0; i < std::size(nklut::catalog); ++i) {
      EXPECT_EQ(define(text, "NK_ROW_" + nk::gpu::macro_name(nklut::catalog[i]->meta.name)), static_cast<int>(i))
          << file;
      EXPECT_EQ(define(text, "NK_BLOCK_" + nk::gpu::macro_name(nklut::catalog[i]->meta.name)), static_cast<int>(i) + 1)
          << file;
    }
  }
}

#ifdef GLSLANG_VALIDATOR
namespace {

// Compiles `source` (saved as `file` in a scratch folder) with glslangValidator `args`; returns its output on failure.
std::string compile(const std::string& file, const std::string& source, const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("nk_gpu_shaders." + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / file) << source;
  const std::string log = (dir / (file + ".log")).string();
  const std::string cmd =
      std::string(GLSLANG_VALIDATOR) + " " + args + " -I" + kGenerated +
      (args.find("-V") != std::string::npos ? " -o " + (dir / (file + ".spv")).string() : std::string()) + " " +
      (dir / file).string() + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string out = read_bytes(log);
  fs::remove_all(dir);
  return rc == 0 ? std::string() : cmd + "\n" + out;
}

// A tiny fragment shader using every lookup, for the first material, block and coated material of this compile.
std::string uses(const std::string& include, const char* vec4, const char* arg_lut, const char* arg_rough,
                 const char* arg_film) {
  std::smatch row, film;
  std::regex_search(include, row, std::regex("#define NK_ROW_(\\w+) 0"));
  const bool has_film = std::regex_search(include, film, std::regex("#define NK_FILM_SIZE_(\\w+) "));
  std::string body = std::string("  ") + vec4 + " c = " + vec4 + "(nk_lut(" + arg_lut + ", NK_ROW_" + row[1].str() +
                     ", v.x)" + " + nk_rough_ef(" + arg_rough + ", NK_BLOCK_" + row[1].str() +
                     ", v.x, v.y) + nk_ggx_albedo(" + arg_rough + ", v.x, v.y)";
  if (has_film)
    body += " + nk_film(" + std::string(arg_film) + ", v.x, 300.0 * v.y, NK_FILM_SIZE_" + film[1].str() +
            ", NK_FILM_RANGE_NM_" + film[1].str() + ")";
  return body + ", 1.0);\n";
}

}  // namespace

TEST(ShaderIncludes, GlslCompilesForVulkan) {
  const std::string inc = read_bytes(kGenerated + "nk_lut.glsl");
  const std::string src =
      "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"nk_lut.glsl\"\n"
      "layout(set = 0, binding = 0) uniform sampler2D lut_tex;\nlayout(set = 0, binding = 1) uniform sampler2D "
      "rough_tex;\n"
      "layout(set = 0, binding = 2) uniform sampler2D film_tex;\nlayout(location = 0) in vec2 v;\nlayout(location = 0) "
      "out vec4 color;\n"
      "void main() {\n" +
      uses(inc, "vec4", "lut_tex", "rough_tex", "film_tex") + "  color = c;\n}\n";
  EXPECT_EQ(compile("lookup.frag", src, "-V --target-env vulkan1.0"), "");
}

TEST(ShaderIncludes, GlslCompilesForOpenGlEs3) {
  const std::string inc = read_bytes(kGenerated + "nk_lut.glsl");
  const std::string src = "#version 300 es\nprecision highp float;\nprecision highp int;\n" + inc +
                          "uniform highp sampler2D lut_tex;\nuniform highp sampler2D rough_tex;\nuniform highp "
                          "sampler2D film_tex;\nin vec2 v;\nout vec4 color;\n"
                          "void main() {\n" +
                          uses(inc, "vec4", "lut_tex", "rough_tex", "film_tex") + "  color = c;\n}\n";
  EXPECT_EQ(compile("lookup_es.frag", src, ""), "");
}

TEST(ShaderIncludes, HlslCompiles) {
  const std::string inc = read_bytes(kGenerated + "nk_lut.hlsl");
  const std::string src =
      "#include \"nk_lut.hlsl\"\nTexture2D<float4> lut_tex : register(t0);\nSamplerState lut_tex_sampler : "
      "register(s0);\n"
      "Texture2D<float4> rough_tex : register(t1);\nSamplerState rough_tex_sampler : register(s1);\n"
      "Texture2D<float4> film_tex : register(t2);\nSamplerState film_tex_sampler : register(s2);\n"
      "float4 main(float2 v : TEXCOORD0) : SV_Target {\n" +
      uses(inc, "float4", "lut_tex, lut_tex_sampler", "rough_tex, rough_tex_sampler", "film_tex, film_tex_sampler") +
      "  return c;\n}\n";
  EXPECT_EQ(compile("lookup.hlsl", src, "-D -V -e main -S frag"), "");
}
#endif

// KTX2 §3.11: each key at most once. The writer refuses a repeated key, and the reader a file that has one (the
// outputs merge once wrote nkc_parametrisation twice into metals_lut_half.ktx2; npm's ktx-parse caught it).
TEST(Ktx2, ARepeatedKeyIsRefusedByTheWriterAndTheReader) {
  const std::vector<uint16_t> px(4, 0x3c00);  // one texel, 1.0 in half
  EXPECT_THROW(nk::gpu::ktx2_rgba16f(1, 1, px, {{"a", "1"}, {"b", "2"}, {"a", "1"}}, nk::gpu::Ktx2Primaries::bt709),
               std::logic_error);
  std::string bytes = nk::gpu::ktx2_rgba16f(1, 1, px, {{"aa", "1"}, {"ab", "1"}}, nk::gpu::Ktx2Primaries::bt709);
  const size_t ab = bytes.find(std::string("ab\0", 3));  // rename the second key to the first: still sorted
  ASSERT_NE(ab, std::string::npos);
  bytes[ab + 1] = 'a';
  ASSERT_NE(bytes.find(std::string("aa\0001\0", 5)), bytes.rfind(std::string("aa\0001\0", 5)));
  EXPECT_THROW(nk::gpu::read_ktx2(bytes, "twice.ktx2"), std::runtime_error);
}
