// The generated GPU textures and GLSL include, run for real: an OpenGL ES 3.2 context on Mesa without a display
// (EGL surfaceless, llvmpipe), the half-float textures uploaded as lib/gpu/README.md tells users (RGBA16F, linear
// filtering, CLAMP_TO_EDGE, one level, row 0 first), nk_lut, nk_rough_ef, nk_ggx_albedo and nk_film evaluated by a
// fragment shader at random points into a float framebuffer, and the readback compared with nk_lut.h's C++ lookups
// on the float tables. The wrong uploads a user could make (v flipped, an sRGB format) and a half-texel shift in a
// filtered read must fail.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl32.h>
#include <gtest/gtest.h>

#include <Imath/half.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "image_io.h"
#include "metals.h"
#include "gpu_reference.h"
#include "test_support.h"

namespace {

const std::string kGenerated = std::string(NKC_SOURCE_DIR) + "/generated/";

// One surfaceless GLES 3.2 context for the whole test program.
class Gles {
 public:
  static Gles& get() {
    static Gles g;
    return g;
  }
  bool ok() const { return why_.empty(); }
  const std::string& why() const { return why_; }

 private:
  Gles() { why_ = open(); }
  // An empty string when the context is current, otherwise what failed.
  static std::string open() {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return "no eglGetPlatformDisplayEXT";
    EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major, minor;
    if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) return "no surfaceless EGL display";
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                     EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(d, config_attribs, &config, 1, &n) || n < 1) return "no ES 3 config";
    eglBindAPI(EGL_OPENGL_ES_API);
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2, EGL_NONE};
    EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, context_attribs);
    if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) return "no OpenGL ES 3.2 context";
    return "";
  }
  std::string why_;
};

// How a texture is uploaded: right (as documented) or one of the mistakes the test must catch.
enum class Upload { documented, flipped_v, srgb8 };

GLuint upload(const std::string& exr, Upload how = Upload::documented) {
  int w = 0, h = 0;
  const std::vector<float> rgb = nk::read_exr_rgb(kGenerated + exr, w, h);
  std::vector<Imath::half> halves(static_cast<size_t>(w) * h * 4, Imath::half(1.0f));
  std::vector<unsigned char> bytes(static_cast<size_t>(w) * h * 4, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const int sy = how == Upload::flipped_v ? h - 1 - y : y;
        const float v = rgb[(static_cast<size_t>(sy) * w + x) * 3 + c];
        halves[(static_cast<size_t>(y) * w + x) * 4 + c] = Imath::half(v);
        bytes[(static_cast<size_t>(y) * w + x) * 4 + c] =
            static_cast<unsigned char>(std::lround(std::clamp(nk::srgb_encode(v), 0.0f, 1.0f) * 255));
      }
  GLuint t;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (how == Upload::srgb8)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  else
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, w, h, 0, GL_RGBA, GL_HALF_FLOAT, halves.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

GLuint compile(GLenum type, const std::string& src) {
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    ADD_FAILURE() << "shader does not compile: " << log;
  }
  return s;
}

// The generated include as a user pastes it after #version; `mutate` lets a test make a user's mistake in it.
std::string include_text(const std::function<std::string(std::string)>& mutate = {}) {
  std::string text = nk::test::read_file(kGenerated + "nk_lut.glsl");
  return mutate ? mutate(text) : text;
}

// Runs `body` (GLSL statements reading vec4 `p`, the point, and writing vec3 `v`) at every point, one fragment
// each, into an RGBA32F framebuffer; returns the readback's rgb per point.
std::vector<float> run(const std::string& include, const std::string& body, const std::vector<float>& points,
                       const std::vector<GLuint>& textures) {
  const int n = static_cast<int>(points.size() / 4), w = 256, h = (n + w - 1) / w;
  std::vector<float> padded(points);
  padded.resize(static_cast<size_t>(w) * h * 4, 0.0f);
  GLuint in;
  glGenTextures(1, &in);
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(textures.size()));
  glBindTexture(GL_TEXTURE_2D, in);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, padded.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  for (size_t i = 0; i < textures.size(); ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D, textures[i]);
  }
  const std::string vs =
      "#version 320 es\nvoid main() { vec2 c = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);"
      " gl_Position = vec4(c, 0.0, 1.0); }\n";
  const std::string fs = "#version 320 es\nprecision highp float;\nprecision highp sampler2D;\n" + include +
                         "\nuniform sampler2D t0, t1, points;\nout vec4 result;\n"
                         "void main() { vec4 p = texelFetch(points, ivec2(gl_FragCoord.xy), 0); vec3 v;\n" +
                         body + "\n  result = vec4(v, 1.0); }\n";
  GLuint prog = glCreateProgram();
  glAttachShader(prog, compile(GL_VERTEX_SHADER, vs));
  glAttachShader(prog, compile(GL_FRAGMENT_SHADER, fs));
  glLinkProgram(prog);
  glUseProgram(prog);
  glUniform1i(glGetUniformLocation(prog, "t0"), 0);
  glUniform1i(glGetUniformLocation(prog, "t1"), 1);
  glUniform1i(glGetUniformLocation(prog, "points"), static_cast<GLint>(textures.size()));
  GLuint fbo, rb;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, w, h);
  GLuint vao;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> out(static_cast<size_t>(w) * h * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, out.data());
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  std::vector<float> rgb(static_cast<size_t>(n) * 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = out[i * 4 + c];
  glDeleteFramebuffers(1, &fbo), glDeleteRenderbuffers(1, &rb), glDeleteTextures(1, &in);
  glDeleteVertexArrays(1, &vao), glDeleteProgram(prog);
  return rgb;
}

using nk::test::random_points;
using nk::test::Worst;
using nk::test::worst;

// nk_lut at (row = floor(x · rows), cos θ = y) against nklut::lookup.
Worst check_lut(Upload how, const std::function<std::string(std::string)>& mutate = {}) {
  const auto pts = random_points(4096, 1);
  const GLuint t = upload("metals_lut_half.exr", how);
  const auto gpu =
      run(include_text(mutate),
          "int row = min(NK_LUT_ROWS - 1, int(p.x * float(NK_LUT_ROWS))); v = nk_lut(t0, row, p.y);", pts, {t});
  glDeleteTextures(1, &t);
  return worst(gpu, nk::test::lut_reference(pts), pts);
}

#define REQUIRE_GLES()                                              \
  if (!Gles::get().ok())                                            \
  GTEST_FAIL() << "no OpenGL ES 3.2 on Mesa (" << Gles::get().why() \
               << "): scripts/setup.sh installs libegl-dev, libgles-dev and libgl1-mesa-dri"

TEST(Gles, LutReadsBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_GLES();
  const Worst w = check_lut(Upload::documented);
  EXPECT_LT(w.ratio, 1.0) << w.where;
  std::printf("nk_lut: worst error %.3f of the allowed (%s), %d values over\n", w.ratio, w.where.c_str(), w.over);
}

TEST(Gles, LutTestCatchesAFlippedVAndAnSrgbUpload) {
  REQUIRE_GLES();
  EXPECT_GT(check_lut(Upload::flipped_v).ratio, 10.0);
  EXPECT_GT(check_lut(Upload::srgb8).ratio, 10.0);
}

// nk_ggx_albedo (block 0) and nk_rough_ef (material block) at (μ, r) = (y, z) against nk_lut.h's bilinear.
TEST(Gles, RoughTablesReadBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_GLES();
  const auto pts = random_points(4096, 2);
  nk::test::Reference ref_e, ref_ef;
  nk::test::rough_reference(pts, ref_e, ref_ef);
  const GLuint t = upload("metals_rough_half.exr");
  const std::string row = "int m = min(NK_LUT_ROWS - 1, int(p.x * float(NK_LUT_ROWS)));";
  const Worst e = worst(run(include_text(), "v = vec3(nk_ggx_albedo(t0, p.y, p.z));", pts, {t}), ref_e, pts);
  const Worst ef = worst(run(include_text(), row + " v = nk_rough_ef(t0, m + 1, p.y, p.z);", pts, {t}), ref_ef, pts);
  glDeleteTextures(1, &t);
  EXPECT_LT(e.ratio, 1.0) << e.where;
  EXPECT_LT(ef.ratio, 1.0) << ef.where;
  std::printf("nk_ggx_albedo: worst %.3f of the allowed; nk_rough_ef: %.3f\n", e.ratio, ef.ratio);
}

// nk_film at (cos θ, d) = (y, d_min + z (d_max − d_min)) for one coated material, against nklut::lookup_film.
Worst check_film(const nklut::Lut& lut, uint32_t seed, const std::function<std::string(std::string)>& mutate = {}) {
  const auto pts = random_points(2048, seed);
  std::string upper = lut.meta.name;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const GLuint t = upload(std::string(lut.meta.name) + "_film_half.exr");
  const std::string body = "vec2 range = NK_FILM_RANGE_NM_" + upper + "; v = nk_film(t0, p.y, range.x + p.z * " +
                           "(range.y - range.x), NK_FILM_SIZE_" + upper + ", range);";
  const Worst w = worst(run(include_text(mutate), body, pts, {t}), nk::test::film_reference(*lut.film, pts), pts);
  glDeleteTextures(1, &t);
  return w;
}

TEST(Gles, FilmTablesReadBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_GLES();
  int coated = 0;
  for (const nklut::Lut* lut : nklut::catalog) {
    if (!lut->film) continue;
    const Worst w = check_film(*lut, 3 + ++coated);
    EXPECT_LT(w.ratio, 1.0) << lut->meta.name << ": " << w.where;
    std::printf("nk_film %s: worst %.3f of the allowed\n", lut->meta.name, w.ratio);
  }
  EXPECT_GE(coated, 1);
}

// The film tables are read through the hardware filter: a user who samples at t/n instead of the texel centre
// (t + 0.5)/n is caught.
TEST(Gles, FilmTestCatchesAHalfTexelShift) {
  REQUIRE_GLES();
  const nklut::Lut* coated = nullptr;
  for (const nklut::Lut* lut : nklut::catalog)
    if (lut->film && !coated) coated = lut;
  ASSERT_NE(coated, nullptr);
  const Worst w = check_film(*coated, 3, [](std::string s) {
    const std::string centre = "(ti + 0.5) / float(size.x)";
    const size_t at = s.find(centre);
    EXPECT_NE(at, std::string::npos);
    return at == std::string::npos ? s : s.replace(at, centre.size(), "ti / float(size.x)");
  });
  EXPECT_GT(w.ratio, 10.0) << w.where;
}

}  // namespace
