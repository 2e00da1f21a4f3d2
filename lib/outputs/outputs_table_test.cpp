// The emit stage: its table of outputs, an output added from a test-only file (extra_output_test.cpp), the
// recipe's attributes on every EXR and KTX2 it writes, and the folder swapped in as one set.
#include <ImfDoubleAttribute.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "ktx2.h"
#include "outputs.h"
#include "recipe_attributes.h"
#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

// Gold alone, small: what the tests below write.
CompileResult compile_gold(const test::ScratchDir& dir, CompileSettings& s) {
  s.catalog =
      test::write_file(dir, "catalog.json", R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"}]})");
  s.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
  s.angles = 16, s.rough_mu = 4, s.rough_r = 4, s.ambient_ior = 1.33, s.threads = 1, s.grid.step_nm = 5;
  s.out_dir = dir / "out";
  return compile_catalog(s);
}

TEST(OutputTable, ListsTheOutputsInStagingOrderThenTheRegisteredOne) {
  std::vector<std::string> names;
  for (const Output& o : output_table()) names.push_back(o.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"cpp_headers", "csv_tables", "exr_tables", "gpu", "gltf", "manifest", "test_extra"}));
  EXPECT_THROW(register_output({"gpu", nullptr}), std::logic_error);  // a name is taken once
}

TEST(OutputTable, ARegisteredOutputIsWrittenWithTheOthers) {
  REQUIRE_DATA();
  const test::ScratchDir dir("extra_output");
  CompileSettings s;
  const CompileResult r = compile_gold(dir, s);
  ASSERT_TRUE(r.failures.empty());
  write_outputs(r, s);
  EXPECT_EQ(test::read_file(dir / "out/extra.txt"), "gold\n");
  for (const char* f : {"gold.h", "gold.csv", "metals.exr", "metals_lut_half.ktx2", "manifest.json"})
    EXPECT_TRUE(fs::exists(dir / ("out/" + std::string(f)))) << f;
  for (const auto& e : fs::directory_iterator(dir.path))  // the staging folder is gone
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// Every EXR and KTX2 carries the same recipe attributes, typed in the EXR, as text in the KTX2.
TEST(OutputTable, EveryTextureCarriesTheRecipe) {
  REQUIRE_DATA();
  const test::ScratchDir dir("recipe_attributes");
  CompileSettings s;
  const CompileResult r = compile_gold(dir, s);
  write_outputs(r, s);
  const std::vector<Attribute> want = recipe_attributes(r.recipe);
  ASSERT_EQ(want.size(), 9u);
  int exrs = 0, ktx2s = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    const std::string name = e.path().filename().string(), ext = e.path().extension().string();
    if (ext == ".exr") {
      ++exrs;
      Imf::InputFile f(e.path().c_str());
      const Imf::Header& h = f.header();
      const auto* angles = h.findTypedAttribute<Imf::IntAttribute>("nkc_angles");
      const auto* ior = h.findTypedAttribute<Imf::DoubleAttribute>("nkc_ambient_ior");
      const auto* grid = h.findTypedAttribute<Imf::StringAttribute>("nkc_wavelength_grid_nm");
      const auto* interp = h.findTypedAttribute<Imf::StringAttribute>("nkc_interpolation");
      ASSERT_TRUE(angles && ior && grid && interp) << name;
      EXPECT_EQ(angles->value(), 16) << name;
      EXPECT_EQ(ior->value(), 1.33) << name;
      EXPECT_EQ(grid->value(), "360.000000 830.000000 5.000000") << name;
      EXPECT_EQ(interp->value(), "linear-in-wavelength") << name;
    } else if (ext == ".ktx2") {
      ++ktx2s;
      const gpu::Ktx2Image k = gpu::read_ktx2(test::read_file(e.path().string()), name);
      for (const Attribute& a : want) {
        std::string got = "(missing)";
        for (const auto& [key, value] : k.kv)
          if (key == a.key) got = value;
        EXPECT_EQ(got, attribute_text(a)) << name << " " << a.key;
      }
    }
  }
  EXPECT_EQ(exrs, 4);  // metals.exr, metals_rough.exr and their half-float twins
  EXPECT_EQ(ktx2s, 2);
  EXPECT_EQ(attribute_text({"x", 1.33}), "1.33");
  EXPECT_EQ(attribute_text({"x", 16}), "16");
}

TEST(OutputTable, AFailedCompileIsNeverWritten) {
  CompileResult r;
  r.failures.push_back("gold: broken");
  CompileSettings s;
  const test::ScratchDir dir("failed_write");
  s.out_dir = dir / "out";
  EXPECT_THROW(write_outputs(r, s), std::logic_error);
  EXPECT_FALSE(fs::exists(s.out_dir));
}

// A material is built only complete: a coated entry without its film tables, or no rough tables, is refused.
TEST(OutputTable, AHalfBuiltMaterialCannotBeMade) {
  MaterialLut lut;
  lut.entry.name = "coated";
  lut.entry.film = FilmSpec{"film.yml", 0, 300};
  RoughTables rough;
  rough.e_f = {{0.5, 0.5, 0.5}};
  rough.f_ms = {{0.1, 0.1, 0.1}};
  EXPECT_THROW(CompiledMaterial(lut, rough, std::nullopt), std::logic_error);
  EXPECT_THROW(CompiledMaterial(lut, RoughTables{}, FilmTables{}), std::logic_error);
  EXPECT_NO_THROW(CompiledMaterial(lut, rough, FilmTables{}));
  lut.entry.film.reset();
  EXPECT_THROW(CompiledMaterial(lut, rough, FilmTables{}), std::logic_error);
}

}  // namespace
}  // namespace nk
