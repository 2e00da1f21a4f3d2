// The per-material cache (material_cache.h): what it saves (nothing recomputed for an unchanged catalog, one
// material for one touched dataset), what it must never change (every output byte), and what it must never
// trust (a corrupted, truncated, swapped or old-format entry, a folder it cannot use).
#include "material_cache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "outputs.h"
#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;
using Files = std::map<std::string, std::string>;  // every output file's name and bytes

// Three bare metals and a coated one, their datasets copied beside the catalog (where they are found first),
// so that a test can edit one.
struct CacheFixture {
  test::ScratchDir dir;
  CompileSettings s;
  explicit CacheFixture(const std::string& name) : dir(name) {
    s.catalog = test::catalog_of(dir, {"gold", "silver", "copper"}, true);
    const auto catalog = nlohmann::json::parse(test::read_file(s.catalog));
    for (const auto& m : catalog["materials"])
      for (const std::string& d : {m["dataset"].get<std::string>(), m.value("/film/dataset"_json_pointer, "")})
        if (!d.empty()) {
          fs::create_directories(fs::path(dir / d).parent_path());
          fs::copy_file(test::data(d), dir / d, fs::copy_options::overwrite_existing);
        }
    s.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
    s.angles = 16, s.rough_mu = 4, s.rough_r = 4, s.grid.step_nm = 5, s.threads = 2;
    s.out_dir = dir / "out";
    s.cache_dir = dir / "cache";
  }
  // A compile written to out/, and everything it wrote.
  Files compile(CompileResult* result = nullptr, bool cached = true) {
    CompileSettings t = s;
    if (!cached) t.cache_dir.clear();
    const CompileResult r = compile_catalog(t);
    EXPECT_TRUE(r.failures.empty()) << (r.failures.empty() ? "" : r.failures[0]);
    fs::remove_all(t.out_dir);
    write_outputs(r, t);
    Files files;
    for (const auto& e : fs::directory_iterator(t.out_dir))
      files[e.path().filename().string()] = test::read_file(e.path().string());
    if (result) *result = r;
    return files;
  }
  std::string entry(const std::string& name) const { return s.cache_dir + "/" + name + ".material"; }
};

std::vector<bool> cached_flags(const CompileResult& r) { return r.cache.cached; }

// Same files, same bytes; on a difference, the first file that differs.
void expect_same_files(const Files& a, const Files& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
  }
}

TEST(MaterialCache, AnUnchangedCatalogIsReadNotComputedAndWritesTheSameBytes) {
  REQUIRE_DATA();
  CacheFixture f("cache_unchanged");
  CompileResult first, second;
  const Files clean = f.compile(nullptr, false);
  EXPECT_FALSE(fs::exists(f.s.cache_dir));  // no cache asked for, none made
  const Files warm = f.compile(&first);
  EXPECT_EQ(first.cache.computed, 4);
  EXPECT_EQ(cached_flags(first), std::vector<bool>(4, false));
  const Files cached = f.compile(&second);
  EXPECT_EQ(second.cache.computed, 0);
  EXPECT_EQ(cached_flags(second), std::vector<bool>(4, true));
  EXPECT_TRUE(second.cache.notes.empty());
  EXPECT_GT(clean.size(), 20u);  // headers, tables, atlases, manifest, glTF: all of them compared
  expect_same_files(clean, warm);
  expect_same_files(clean, cached);
  EXPECT_EQ(second.inputs, first.inputs);  // the depfile still names every dataset
}

TEST(MaterialCache, OneTouchedDatasetRecomputesThatMaterialAlone) {
  REQUIRE_DATA();
  CacheFixture f("cache_touched");
  f.compile();
  const std::string silver = f.dir / "nk/freesnell/ag.nk";
  std::string text = test::read_file(silver);
  const size_t at = text.find("2.50\t0.24\t3.09");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "2.50\t0.25");  // n at 2.5 eV (496 nm), inside the grid
  test::write_file(f.dir, "nk/freesnell/ag.nk", text);
  CompileResult r;
  const Files touched = f.compile(&r);
  EXPECT_EQ(r.cache.computed, 1);
  EXPECT_EQ(cached_flags(r), (std::vector<bool>{true, false, true, true}));  // gold, silver, copper, coated
  expect_same_files(f.compile(nullptr, false), touched);
}

TEST(MaterialCache, TheRecipeAndTheCatalogEntryArePartOfTheKey) {
  REQUIRE_DATA();
  CacheFixture f("cache_key");
  f.compile();
  CompileResult r;
  f.s.angles = 17;
  const Files other_recipe = f.compile(&r);
  EXPECT_EQ(r.cache.computed, 4);
  expect_same_files(f.compile(nullptr, false), other_recipe);
  auto catalog = nlohmann::json::parse(test::read_file(f.s.catalog));
  catalog["materials"][2]["display_name"] = "Red copper";  // an entry field the outputs print
  test::write_file(f.dir, "catalog.json", catalog.dump(2));
  const Files renamed = f.compile(&r);
  EXPECT_EQ(cached_flags(r), (std::vector<bool>{true, true, false, true}));
  expect_same_files(f.compile(nullptr, false), renamed);
}

// Each kind of damage is noticed (the note says which), the material recomputed and the entry rewritten whole.
TEST(MaterialCache, DamagedEntriesAreIgnoredAndRebuilt) {
  REQUIRE_DATA();
  CacheFixture f("cache_damaged");
  const Files clean = f.compile();
  const std::string gold = f.entry("gold"), silver = f.entry("silver"), copper = f.entry("copper");
  std::string g = test::read_file(gold);
  g[g.size() / 2] ^= 0x10;  // a flipped bit in the payload
  test::write_file(f.s.cache_dir, "gold.material", g);
  const std::string s = test::read_file(silver);
  test::write_file(f.s.cache_dir, "silver.material", s.substr(0, s.size() / 2));  // truncated
  std::string c = test::read_file(copper);
  c[8] = 7;  // the format field: an entry of another format
  test::write_file(f.s.cache_dir, "copper.material", c);
  CompileResult r;
  expect_same_files(clean, f.compile(&r));
  EXPECT_EQ(cached_flags(r), (std::vector<bool>{false, false, false, true}));
  ASSERT_EQ(r.cache.notes.size(), 3u);
  EXPECT_NE(r.cache.notes[0].find("checksum mismatch"), std::string::npos) << r.cache.notes[0];
  EXPECT_NE(r.cache.notes[1].find("truncated"), std::string::npos) << r.cache.notes[1];
  EXPECT_NE(r.cache.notes[2].find("format 7"), std::string::npos) << r.cache.notes[2];

  fs::rename(gold, f.dir / "tmp"), fs::rename(silver, gold), fs::rename(f.dir / "tmp", silver);  // swapped
  expect_same_files(clean, f.compile(&r));
  EXPECT_EQ(cached_flags(r), (std::vector<bool>{false, false, true, true}));
  EXPECT_NE(r.cache.notes.at(0).find("another key"), std::string::npos) << r.cache.notes[0];

  test::write_file(f.s.cache_dir, "albedo.shared", "NKCCACHE");  // the shared tables' entry, cut short
  expect_same_files(clean, f.compile(&r));
  EXPECT_EQ(r.cache.computed, 0);
  EXPECT_NE(r.cache.notes.at(0).find("albedo.shared: entry ignored (truncated header)"), std::string::npos);
  expect_same_files(clean, f.compile(&r));  // every entry rebuilt whole
  EXPECT_TRUE(r.cache.notes.empty());
  EXPECT_EQ(r.cache.computed, 0);
}

TEST(MaterialCache, APayloadRoundTripsExactlyAndRefusesBytesThatAreNotOne) {
  REQUIRE_DATA();
  CacheFixture f("cache_payload");
  CompileResult r;
  f.compile(&r, false);
  const CompiledMaterial& coated = r.materials.back();
  ASSERT_TRUE(coated.film.has_value());
  const std::string bytes = material_bytes(coated);
  const CompiledMaterial back = material_from_bytes(bytes);
  EXPECT_EQ(material_bytes(back), bytes);
  ASSERT_TRUE(back.film.has_value());
  EXPECT_EQ(back.film->rgb.size(), coated.film->rgb.size());
  EXPECT_EQ(back.film->rgb.back(), coated.film->rgb.back());  // exact doubles, not rounded text
  EXPECT_EQ(back.rough.f_ms, coated.rough.f_ms);
  EXPECT_EQ(back.table.rows.back().r0, coated.table.rows.back().r0);
  EXPECT_THROW(material_from_bytes(bytes.substr(0, bytes.size() - 1)), std::runtime_error);
  EXPECT_THROW(material_from_bytes(bytes + "x"), std::runtime_error);
  EXPECT_THROW(material_from_bytes(material_bytes(r.materials[0]).substr(0, 100)), std::runtime_error);
}

TEST(MaterialCache, AFolderItCannotUseIsReportedAndTheCompileGoesOn) {
  REQUIRE_DATA();
  CacheFixture f("cache_unusable");
  const Files clean = f.compile(nullptr, false);
  test::write_file(f.dir, "cache", "a file where the folder should be");
  CompileResult r;
  expect_same_files(clean, f.compile(&r));
  EXPECT_NE(r.cache.disabled.find("cache: cannot be the cache folder"), std::string::npos) << r.cache.disabled;
  EXPECT_EQ(r.cache.computed, 4);
  EXPECT_EQ(test::read_file(f.dir / "cache"), "a file where the folder should be");
}

TEST(MaterialCache, ProgramIdentityIsTheBuildId) {
  EXPECT_EQ(program_identity().rfind("build-id ", 0), 0u) << program_identity();
  EXPECT_GE(program_identity().size(), 9 + 16u);  // GNU ld's default is a 160-bit hash of the linked file
}

// The command line: the default place beside --out, --verbose's per-material log, --no-cache, a bad --cache.
TEST(MaterialCacheCli, VerboseSaysWhatWasCachedAndTheDefaultCacheIsBesideTheOutputs) {
  REQUIRE_DATA();
  CacheFixture f("cache_cli");
  const std::string cmd = std::string(NKC_EXE) + " compile --catalog " + f.s.catalog + " --cie " + f.s.cie_catalog +
                          " --angles 16 --rough-size 4,4 --step 5 --out " + f.s.out_dir + " --verbose";
  std::string log;
  ASSERT_EQ(test::run_capturing(cmd + " --no-cache", f.dir, log), 0) << log;
  EXPECT_FALSE(fs::exists(f.s.out_dir + ".nkc-cache"));
  EXPECT_NE(log.find("nkc: compiled gold\n"), std::string::npos) << log;
  EXPECT_NE(log.find("nkc: 0 cached, 4 compiled (cache: none)"), std::string::npos) << log;
  ASSERT_EQ(test::run_capturing(cmd, f.dir, log), 0) << log;
  EXPECT_TRUE(fs::exists(f.s.out_dir + ".nkc-cache/gold.material"));
  EXPECT_NE(log.find("nkc: 0 cached, 4 compiled"), std::string::npos) << log;
  ASSERT_EQ(test::run_capturing(cmd, f.dir, log), 0) << log;
  EXPECT_NE(log.find("nkc: cached gold\nnkc: cached silver\nnkc: cached copper\nnkc: cached anodised_titanium\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("nkc: 4 cached, 0 compiled (cache: " + f.s.out_dir + ".nkc-cache)"), std::string::npos) << log;
  EXPECT_NE(log.find("already holds these outputs: kept"), std::string::npos) << log;

  // Outputs that are not what the stamp lists are written again: an edited file is restored, a deleted one too.
  const std::string header = test::read_file(f.s.out_dir + "/gold.h");
  test::write_file(f.s.out_dir, "gold.h", header + "// edited\n");
  fs::remove(f.s.out_dir + "/metals.exr");
  ASSERT_EQ(test::run_capturing(cmd, f.dir, log), 0) << log;
  EXPECT_EQ(log.find("already holds these outputs"), std::string::npos) << log;
  EXPECT_EQ(test::read_file(f.s.out_dir + "/gold.h"), header);
  EXPECT_TRUE(fs::exists(f.s.out_dir + "/metals.exr"));
  ASSERT_EQ(test::run_capturing(cmd, f.dir, log), 0) << log;
  EXPECT_NE(log.find("already holds these outputs: kept"), std::string::npos) << log;

  // The same files named relative to another working directory: the same keys.
  const std::string relative = "cd " + f.dir.path + " && " + NKC_EXE + " compile --catalog catalog.json --cie " +
                               f.s.cie_catalog + " --angles 16 --rough-size 4,4 --step 5 --out out --verbose";
  ASSERT_EQ(test::run_capturing(relative, f.dir, log), 0) << log;
  EXPECT_NE(log.find("nkc: 4 cached, 0 compiled"), std::string::npos) << log;

  test::write_file(f.dir, "not_a_folder", "x");
  ASSERT_EQ(test::run_capturing(cmd + " --cache " + (f.dir / "not_a_folder"), f.dir, log), 0) << log;
  EXPECT_NE(log.find("nkc: warning: " + (f.dir / "not_a_folder") +
                     ": cannot be the cache folder (not a folder); compiling without the cache"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("nkc: 0 cached, 4 compiled (cache: unusable)"), std::string::npos) << log;
  EXPECT_NE(test::run_capturing(cmd + " --no-cache --cache " + f.s.cache_dir, f.dir, log), 0);  // one or the other
  EXPECT_EQ(test::run_capturing(cmd + " --cache " + f.s.out_dir + "/cache", f.dir, log), 1);
  EXPECT_NE(log.find("the cache cannot be in the output folder"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(f.s.out_dir + "/cache"));
}

}  // namespace
}  // namespace nk
