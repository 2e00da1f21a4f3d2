// Bad inputs to the renderer's file readers (environment maps, OBJ meshes): each is refused with an error that
// names the file and the place, or, for degenerate triangles, dropped with one warning giving their count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <fstream>
#include <limits>

#include "environment.h"
#include "image_io.h"
#include "input_error.h"
#include "metals.h"
#include "obj_mesh.h"
#include "scene_file.h"
#include "test_support.h"

namespace nkr {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

struct BadTexel {
  const char* name;
  float value;
};
class EnvironmentTexel : public testing::TestWithParam<BadTexel> {};

TEST_P(EnvironmentTexel, IsRefusedNamingTheFileRowAndColumn) {
  const nk::test::ScratchDir dir(std::string("env_texel_") + GetParam().name);
  const int w = 4, h = 3;
  std::vector<float> rgb(w * h * 3, 0.5f);
  rgb[(2 * w + 1) * 3 + 2] = GetParam().value;  // row 2, column 1, blue
  const std::string path = dir / "env.exr";
  nk::write_exr_rgb(path, Imf::Header(w, h), rgb);
  const std::string e = error_of([&] { load_environment_map(path, 0, 1); });
  EXPECT_NE(e.find(path + ": texel at row 2, column 1 has B = "), std::string::npos) << e;
  EXPECT_NE(e.find("expected finite, non-negative radiance"), std::string::npos) << e;
  rgb[(2 * w + 1) * 3 + 2] = 0;  // the same map with the texel mended loads
  nk::write_exr_rgb(path, Imf::Header(w, h), rgb);
  EXPECT_EQ(load_environment_map(path, 0, 1).width(), w);
}
INSTANTIATE_TEST_SUITE_P(Hardening, EnvironmentTexel,
                         testing::Values(BadTexel{"nan", std::numeric_limits<float>::quiet_NaN()},
                                         BadTexel{"inf", std::numeric_limits<float>::infinity()},
                                         BadTexel{"negative", -0.25f}),
                         [](const auto& i) { return std::string(i.param.name); });

// An EXR whose header claims 40 000 × 40 000 pixels (1.6e9, 19 GB of float RGB): refused from the header alone.
TEST(Hardening, ImageClaimingAHugeSizeIsRefusedBeforeAllocating) {
  const nk::test::ScratchDir dir("env_huge");
  const std::string path = dir / "huge.exr";
  nk::write_exr_rgb(path, Imf::Header(2, 2), std::vector<float>(12, 1.0f));
  std::string bytes = nk::test::read_file(path);
  const std::string key("dataWindow\0box2i\0", 17);
  const size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  const int32_t box[4] = {0, 0, 39999, 39999};  // little-endian int32 min.x, min.y, max.x, max.y after the size
  std::memcpy(&bytes[at + key.size() + 4], box, sizeof box);
  // Room for the 40 000 line offsets OpenEXR reads when it opens the file: the header is then all it has to go on.
  std::ofstream(path, std::ios::binary) << bytes << std::string(8 * 40000, '\0');
  const std::string e = error_of([&] { load_environment_map(path, 0, 1); });
  EXPECT_EQ(e, path +
                   ": cannot read OpenEXR: image of 40000 x 40000 pixels: expected at least 1 x 1 and at most "
                   "134217728 pixels");
}

TEST(Hardening, ImageCapIsTheCallersToChoose) {
  const nk::test::ScratchDir dir("exr_cap");
  const std::string path = dir / "4x4.exr";
  nk::write_exr_rgb(path, Imf::Header(4, 4), std::vector<float>(48, 1.0f));
  int w = 0, h = 0;
  EXPECT_EQ(nk::read_exr_rgb(path, w, h, 16).size(), 48u);
  EXPECT_EQ(error_of([&] { nk::read_exr_rgb(path, w, h, 15); }),
            path + ": cannot read OpenEXR: image of 4 x 4 pixels: expected at least 1 x 1 and at most 15 pixels");
}

TEST(Hardening, ObjDegenerateTrianglesAreDroppedWithOneWarningGivingTheirCount) {
  const nk::test::ScratchDir dir("obj_degenerate");
  // A unit square as two triangles, plus two slivers: a repeated vertex and three collinear ones.
  const std::string path = nk::test::write_file(
      dir.path, "m.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 3 4\nf 1 1 2\nf 1 2 5\n");
  testing::internal::CaptureStderr();
  const auto tris = load_obj(path, 0, 1, {});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(tris.size(), 2u);
  EXPECT_EQ(err, "warning: " + path + ": dropped 2 degenerate (zero-area) triangles\n");
  // Scaled to nothing, every face is degenerate: an error, not an empty mesh.
  testing::internal::CaptureStderr();
  const std::string e = error_of([&] { load_obj(path, 0, 0, {}); });
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(e, path + ": every face is degenerate (zero area)");
}

// A fuzzer's find: an index too large for a long was converted before it was range-checked (undefined).
TEST(Hardening, ObjIndexBeyondAnyIntegerIsOutOfRange) {
  const nk::test::ScratchDir dir("obj_huge_index");
  const std::string path = nk::test::write_file(dir.path, "m.obj", "v 0 0 0\nf 1 2 5555555555555555555555555555\n");
  EXPECT_EQ(error_of([&] { load_obj(path, 0, 1, {}); }), path + ":2: vertex index 2 out of range (1 so far)");
  const std::string huge = nk::test::write_file(dir.path, "h.obj", "v 0 0 0\nf 1 -5555555555555555555555555555 1\n");
  EXPECT_EQ(error_of([&] { load_obj(huge, 0, 1, {}); }),
            huge + ":2: vertex index -5555555555555555555555555555 out of range (1 so far)");
}

TEST(Hardening, ObjNonFiniteCoordinateNamesTheLine) {
  const nk::test::ScratchDir dir("obj_inf");
  const std::string path = nk::test::write_file(dir.path, "m.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string e = error_of([&] { load_obj(path, 0, 1, {}); });
  EXPECT_EQ(e, path + ":2: expected a finite number, got '1e39'");
}

struct BadScene {
  const char* name;
  const char* object;  // the one object of the scene
  const char* expect;  // the error after the file name
};
void PrintTo(const BadScene& b, std::ostream* os) { *os << b.name; }
class SceneValue : public testing::TestWithParam<BadScene> {};

TEST_P(SceneValue, IsRefusedNamingItsJsonPathAndTheRule) {
  const std::string text = std::string(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40},
    "objects": [)") + GetParam().object +
                           "]}";
  const std::string e = error_of([&] { load_scene_text("bad.json", text, compiled_metals()); });
  EXPECT_EQ(e, std::string("bad.json: ") + GetParam().expect);
}
INSTANTIATE_TEST_SUITE_P(
    Hardening, SceneValue,
    testing::Values(
        BadScene{
            "negative_albedo",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"type": "diffuse", "albedo": [0.5, -0.1, 0.5]}})",
            "objects[0].material.albedo[1]: expected a reflectance in [0, 1], got -0.1"},
        BadScene{
            "albedo_above_one",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"type": "diffuse", "albedo": [1.5, 0.5, 0.5]}})",
            "objects[0].material.albedo[0]: expected a reflectance in [0, 1], got 1.5"},
        BadScene{
            "infinite_emission",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"type": "diffuse", "emission": [1e39, 0, 0]}})",
            "objects[0].material.emission: expected three finite numbers (as floats)"},
        BadScene{
            "negative_emission",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"type": "diffuse", "emission": [1, -1, 0]}})",
            "objects[0].material.emission: expected non-negative radiance"},
        BadScene{
            "zero_area_quad",
            R"({"type": "quad", "corner": [0, 0, 0], "u": [0, 0, 0], "v": [1, 0, 0], "material": {"type": "diffuse"}})",
            "objects[0]: expected a quad of non-zero area: 'u' and 'v' must be non-zero and not parallel"},
        BadScene{
            "parallel_quad",
            R"({"type": "quad", "corner": [0, 0, 0], "u": [1, 0, 0], "v": [-2, 0, 0], "material": {"type": "diffuse"}})",
            "objects[0]: expected a quad of non-zero area: 'u' and 'v' must be non-zero and not parallel"},
        BadScene{
            "film_on_a_bare_metal",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"metal": "gold", "film_nm": 100}})",
            "objects[0].material.metal: 'gold' has no film: compile a catalog entry with \"film\" to coat it"},
        BadScene{
            "film_out_of_range",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"metal": "anodised_titanium", "film_nm": 301}})",
            "objects[0].material.film_nm: expected a thickness in the compiled range 0.000000-300.000000 nm"},
        BadScene{
            "ramp_ends_coincide",
            R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"metal": "anodised_titanium", "film_ramp": {"from": [0, 1, 0], "to": [0, 1, 0], "thickness_nm": [0, 100]}}})",
            "objects[0].material.film_ramp.to: expected a point other than 'from'"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace nkr
