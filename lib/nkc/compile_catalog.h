// nkc's job from catalog to compiled materials: each material parsed, resampled, integrated and validated.
// Writing them is the emit stage's (lib/outputs: write_outputs).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "catalog.h"
#include "cheap_models.h"
#include "film_tables.h"
#include "lut.h"
#include "nk_table.h"
#include "r0_validation.h"
#include "rough_tables.h"
#include "stage_times.h"

namespace nk {

// A compile: the recipe every output records, and where and how to run it (which records nothing).
struct CompileSettings : Recipe {
  std::string data_dir;  // --data-dir; empty: the rest of the search path
  std::string out_dir = "generated";
  int threads = 0;        // 0: all cores
  std::string depfile;    // --depfile: also write a Make/Ninja dependency file for the manifest
  std::string cache_dir;  // --cache: the per-material cache (material_cache.h); empty: none
};

// A metal's LUT and what is computed from its spectrum alone (compile_material).
struct MaterialLut {
  CatalogEntry entry;
  NkTable table;
  std::string sha256;
  Resampled nk;
  std::vector<Vec3> rgb;            // the LUT
  Vec3 f0, f82;                     // exact integrals at 0° and 82°
  int negative = 0, above_one = 0;  // LUT components below 0 or above 1 (beyond 1e-6): out of the space's gamut
  R0Validation r0;
  CheapModels models;  // Schlick, F82-tint and RGB-reduced n, k, and their ΔE00 against the exact values
  StageTimes times;    // CPU seconds per stage (parse, resample, lut, ...), this material's alone
};

// A material the outputs can be written from: its LUT, its rough tables and, when its entry is coated, its
// film tables. It has no default and is built from all of its parts at once, so a part that failed cannot
// leave a half-built one for the writers (a coated entry without its film is refused here).
struct CompiledMaterial : MaterialLut {
  RoughTables rough;
  std::optional<FilmTables> film;  // coated materials only
  CompiledMaterial(MaterialLut lut, RoughTables rough, std::optional<FilmTables> film);
};

// What a compile took from its cache (CompileSettings::cache_dir) and why it computed the rest.
struct CacheReport {
  std::vector<bool> cached;        // per material, in catalog order: read from the cache, not computed
  int computed = 0;                // materials computed by this compile (all of them without a cache)
  std::vector<std::string> notes;  // entries ignored (corrupt, of another key or format) or not stored, and why
  std::string disabled;            // why a cache that was asked for is not used (a folder it cannot write)
  std::string compile_key;         // every material's key (material_cache.h); empty without a cache or on failure
};

struct CompileResult {
  Recipe recipe;  // as followed: the observer is the one the colorimetry catalog named
  Colorimetry colorimetry;
  AlbedoTables albedo;
  std::vector<CompiledMaterial> materials;  // every material that compiled, in catalog order
  std::vector<std::string> failures;        // one message per failed material
  std::vector<std::string> warnings;
  std::vector<std::string> inputs;  // every file the compile read: catalogs, colorimetry tables, datasets
  StageTimes times;                 // CPU seconds per stage, summed over the materials (nkc compile --verbose)
  CacheReport cache;                // never written into the outputs (they are the same with or without it)
};

// One material's LUT from its dataset (exposed for the renderer's spectral mode and for tests).
MaterialLut compile_material(const CatalogEntry& e, const std::string& dataset_path, const Colorimetry& c,
                             const Recipe& r, int threads = 1);

// Compiles every material of the catalog; `progress` is told each compiled material's name, in catalog order.
// A material any part of which fails (its dataset, its film, its tables) is one failure with its message.
CompileResult compile_catalog(const CompileSettings& s, const std::function<void(const std::string&)>& progress = {});

}  // namespace nk
