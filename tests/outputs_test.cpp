#include <ImfInputFile.h>
#include <ImfHeader.h>
#include <ImfFrameBuffer.h>
#include <ImfStandardAttributes.h>
#include <ImfStringVectorAttribute.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "compile_catalog.h"
#include "nk_lut.h"
#include "recipe.h"
#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;
const std::string kGenerated = std::string(NKC_SOURCE_DIR) + "/generated";

int run(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string nkc_compile(const std::string& out, const std::string& extra = "",
                        const std::string& catalog = std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json") {
  return std::string(NKC_EXE) + " compile --catalog " + catalog + " --cie " + NKC_SOURCE_DIR +
         "/cie/catalog.json --out " + out + " " + extra;
}

// A LUT CSV's r, g, b columns, row after row.
std::vector<float> csv_rgb(const std::string& path) {
  std::istringstream in(test::read_file(path));
  std::string line;
  std::getline(in, line);  // theta_deg,cos_theta,r,g,b
  std::vector<float> rgb;
  while (std::getline(in, line)) {
    double theta, mu, r, g, b;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &theta, &mu, &r, &g, &b) != 5) break;
    rgb.insert(rgb.end(), {float(r), float(g), float(b)});
  }
  return rgb;
}

// The committed generated/ is exactly what the compiler makes from the committed inputs.
TEST(Outputs, RecompilingReproducesGeneratedByteForByte) {
  REQUIRE_DATA();
  const test::ScratchDir out("recompile");
  ASSERT_EQ(run(nkc_compile(out)), 0);
  std::set<std::string> made, committed;
  for (const auto& f : fs::directory_iterator(out.path)) made.insert(f.path().filename().string());
  for (const auto& f : fs::directory_iterator(kGenerated)) committed.insert(f.path().filename().string());
  EXPECT_EQ(made, committed);
  for (const auto& name : made) {
    if (name == "manifest.json") continue;
    EXPECT_TRUE(test::read_file(out / name) == test::read_file(kGenerated + "/" + name))
        << name << " differs from generated/";
  }
  // The manifest names its catalogs relative to its own folder: the same files, by other paths.
  auto made_json = nlohmann::json::parse(test::read_file(out / "manifest.json"));
  auto committed_json = nlohmann::json::parse(test::read_file(kGenerated + "/manifest.json"));
  const Recipe a = recipe_from_json(made_json["settings"], out / "manifest.json");
  const Recipe b = recipe_from_json(committed_json["settings"], kGenerated + "/manifest.json");
  EXPECT_TRUE(fs::equivalent(a.catalog, b.catalog)) << a.catalog << " vs " << b.catalog;
  EXPECT_TRUE(fs::equivalent(a.cie_catalog, b.cie_catalog));
  EXPECT_TRUE(fs::equivalent(b.catalog, std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json"));
  for (auto* j : {&made_json, &committed_json})
    (*j)["settings"].erase("catalog"), (*j)["settings"].erase("cie_catalog");
  EXPECT_EQ(made_json.dump(2), committed_json.dump(2));
}

TEST(Outputs, ByteIdenticalWhateverTheThreadCount) {
  REQUIRE_DATA();
  // Three metals and a coated one: enough to share out over two workers, without the whole catalog's time.
  const test::ScratchDir a("threads1"), b("threads2");
  const std::vector<std::string> metals{"gold", "copper",
                                        "zinc"};  // each folder its own copy: the manifests name "../catalog.json"
  const std::string settings = "--angles 333 --param theta --space acescg --illuminant A ";
  ASSERT_EQ(run(nkc_compile(a / "out", settings + "--threads 1", test::catalog_of(a, metals, true))), 0);
  ASSERT_EQ(run(nkc_compile(b / "out", settings + "--threads 2", test::catalog_of(b, metals, true))), 0);
  const auto count = [](const std::string& d) {
    return std::distance(fs::directory_iterator(d), fs::directory_iterator{});
  };
  EXPECT_EQ(count(a / "out"), count(b / "out"));
  EXPECT_GE(count(a / "out"), 8);
  for (const auto& f : fs::directory_iterator(a / "out")) {
    const std::string name = f.path().filename().string();
    EXPECT_TRUE(test::read_file(a / ("out/" + name)) == test::read_file(b / ("out/" + name))) << name;
  }
}

TEST(Outputs, AFailedMaterialLeavesThePreviousOutputsIntact) {
  REQUIRE_DATA();
  const test::ScratchDir dir("failed");
  const std::string out = dir / "out";
  ASSERT_EQ(run(nkc_compile(out, "", test::catalog_of(dir, {"gold", "silver"}))), 0);  // the previous outputs
  const std::string before = test::read_file(out + "/manifest.json"), exr = test::read_file(out + "/metals.exr");
  const std::string cat = test::write_file(
      dir, "bad_catalog.json",
      R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"}, {"name": "plastic", "dataset": "nk/freesnell/hdpe.nk"}]})");
  EXPECT_EQ(run(std::string(NKC_EXE) + " compile --catalog " + cat + " --out " + out), 1);
  EXPECT_EQ(test::read_file(out + "/manifest.json"), before);
  EXPECT_EQ(test::read_file(out + "/metals.exr"), exr);
  for (const auto& f : fs::directory_iterator(out))
    EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos) << f.path();
}

TEST(Outputs, ManifestRecordsSettingsAndPerMaterialFacts) {
  const auto j = nlohmann::json::parse(test::read_file(kGenerated + "/manifest.json"));
  EXPECT_EQ(j["settings"]["angles"], 1024);
  EXPECT_EQ(j["settings"]["parametrisation"], "uniform-cos-theta");
  EXPECT_EQ(j["settings"]["illuminant"]["name"], "D65");
  EXPECT_EQ(j["settings"]["color_space"]["name"], "srgb");
  EXPECT_EQ(j["settings"]["interpolation"], "linear-in-wavelength");
  EXPECT_EQ(j["settings"]["extrapolation"], "none");
  EXPECT_EQ(j["settings"]["ambient_ior"], 1.0);
  std::set<std::string> names;
  for (const auto& m : j["materials"]) {
    names.insert(m["name"]);
    EXPECT_EQ(m["sha256"].get<std::string>().size(), 64u);
    EXPECT_FALSE(m["citation"].get<std::string>().empty()) << m["name"];
    EXPECT_EQ(m["f0"].size(), 3u);
    // The CSV's first row is normal incidence and the manifest's F0.
    const std::string csv = test::read_file(kGenerated + "/" + m["csv"].get<std::string>());
    EXPECT_EQ(csv.rfind("theta_deg,cos_theta,r,g,b\n0,1,", 0), 0u);
    const std::vector<float> rgb = csv_rgb(kGenerated + "/" + m["csv"].get<std::string>());
    ASSERT_EQ(rgb.size(), 3u * j["settings"]["angles"].get<size_t>()) << m["name"];
    for (int c = 0; c < 3; ++c) EXPECT_EQ(rgb[c], m["f0"][c].get<float>()) << m["name"];
  }
  for (const char* m : {"gold", "silver", "copper", "aluminium", "chromium", "iron", "nickel", "titanium", "tungsten",
                        "zinc", "platinum", "palladium"})
    EXPECT_TRUE(names.count(m)) << m;
}

TEST(Outputs, ExrAtlasHoldsTheLutsNamesAndChromaticities) {
  Imf::InputFile file((kGenerated + "/metals.exr").c_str());
  const Imf::Header& h = file.header();
  const auto box = h.dataWindow();
  const int w = box.max.x - box.min.x + 1, rows = box.max.y - box.min.y + 1;
  EXPECT_EQ(w, 1024);
  const auto* names = h.findTypedAttribute<Imf::StringVectorAttribute>("nkc_materials");
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(static_cast<int>(names->value().size()), rows);
  ASSERT_TRUE(Imf::hasChromaticities(h));
  EXPECT_FLOAT_EQ(Imf::chromaticities(h).red.x, 0.64f);
  std::vector<float> px(static_cast<size_t>(w) * rows * 3);
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(c == 0   ? "R"
              : c == 1 ? "G"
                       : "B",
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c), 12, 12 * w));
  file.setFrameBuffer(fb);
  file.readPixels(box.min.y, box.max.y);
  const auto j = nlohmann::json::parse(test::read_file(kGenerated + "/manifest.json"));
  for (int y = 0; y < rows; ++y) {
    EXPECT_EQ(names->value()[y], j["materials"][y]["name"]);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(px[static_cast<size_t>(y) * w * 3 + c], j["materials"][y]["f0"][c].get<float>());
  }
}

// The example program's numbers are nklut::lookup's on gold's LUT (read back from its CSV) at its angle.
TEST(Outputs, ExampleProgramLooksUpGoldAtSixtyDegrees) {
  const test::ScratchDir dir("example");
  ASSERT_EQ(std::system((std::string(EXAMPLE_EXE) + " > " + dir / "out.txt").c_str()), 0);
  const std::string text = test::read_file(dir / "out.txt");
  float r = 0, g = 0, b = 0;
  char space[32] = {};
  ASSERT_EQ(std::sscanf(text.c_str(), "Gold at 60 deg: R=%f G=%f B=%f (linear %31[a-z0-9])", &r, &g, &b, space), 4)
      << text;
  const auto j = nlohmann::json::parse(test::read_file(kGenerated + "/manifest.json"));
  EXPECT_EQ(space, j["settings"]["color_space"]["name"].get<std::string>());
  const std::vector<float> rgb = csv_rgb(kGenerated + "/gold.csv");
  nklut::Lut gold{};
  gold.meta.size = static_cast<int>(rgb.size() / 3);
  gold.meta.param = j["settings"]["parametrisation"] == "uniform-theta" ? nklut::Param::theta : nklut::Param::cos_theta;
  gold.rgb = rgb.data();
  const nklut::Rgb want = nklut::lookup(gold, std::cos(60.0f * 3.14159265f / 180.0f));  // as the example computes it
  EXPECT_NEAR(r, want.r, 5.1e-5);                                                       // printed with four decimals
  EXPECT_NEAR(g, want.g, 5.1e-5);
  EXPECT_NEAR(b, want.b, 5.1e-5);
  EXPECT_GT(r, 1.0f);  // gold at 60°: red above 1 (outside sRGB), blue well below
  EXPECT_LT(b, 0.4f);
}

TEST(Outputs, CommandLineRejectsBadOptionsWithNonZeroExit) {
  EXPECT_NE(run(std::string(NKC_EXE) + " compile --space adobe"), 0);
  EXPECT_NE(run(std::string(NKC_EXE) + " compile --angles 1"), 0);
  EXPECT_NE(run(std::string(NKC_EXE) + " compile --step 3"), 0);
  EXPECT_NE(run(std::string(NKC_EXE) + " compile --illuminant F2"), 0);
  EXPECT_NE(run(std::string(NKC_EXE) + " info /nonexistent.nk"), 0);
  EXPECT_NE(run(std::string(NKC_EXE)), 0);
  EXPECT_EQ(run(std::string(NKC_EXE) + " --help"), 0);
}

}  // namespace
}  // namespace nk
