// nkc's job from catalog to outputs: each material parsed, resampled, integrated and validated; then
// the outputs written, all or nothing.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "catalog.h"
#include "cheap_models.h"
#include "film_lut.h"
#include "lut.h"
#include "nk_table.h"
#include "r0_validation.h"

namespace nk {

// A compile: the recipe every output records, and where and how to run it (which records nothing).
struct CompileSettings : Recipe {
  std::string data_dir;  // --data-dir; empty: the rest of the search path
  std::string out_dir = "generated";
  int threads = 0;      // 0: all cores
  std::string depfile;  // --depfile: also write a Make/Ninja dependency file for the manifest
};

// The rough-metal tables of one metal (lib/microfacet; axes as in nklut::GgxAlbedo).
struct RoughTables {
  std::vector<Vec3> e_f;   // r_count × mu_count: single-scatter albedo with the metal's Fresnel
  Vec3 f_avg;              // 2 ∫ F μ dμ
  std::vector<Vec3> f_ms;  // per r: Kulla-Conty colour computed per wavelength, then integrated (exact for the model)
  std::vector<Vec3> f_ms_rgb;   // per r: the same from the RGB F_avg, as engines compute it
  std::vector<double> f_ms_de;  // per r: CIEDE2000 between the two
};

// A coated material's film tables (lib/film/film_lut.h: axes, layout).
struct FilmTables {
  NkTable table;  // the film's dataset
  std::string sha256;
  FilmAxes axes;          // chosen so that bilinear interpolation stays within kFilmDeltaE of the integral
  std::vector<Vec3> rgb;  // d-major: rgb[j * axes.mu_count + i]
  FilmLutError error;     // bilinear against exact, ΔE00
  bool met = false;       // error.worst ≤ kFilmDeltaE
};
constexpr double kFilmDeltaE = 0.5;
constexpr int kFilmMaxMu = 256, kFilmMaxD = 2049;  // caps on the film tables' entry counts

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
  RoughTables rough;
  std::optional<FilmTables> film;  // coated materials only
};

// E(μ, r) and E_avg(r) for F = 1, on the recipe's rough grid: one table for every metal.
struct AlbedoTables {
  int mu_count = 0, r_count = 0;
  std::vector<double> e, e_avg;
};

struct CompileResult {
  Recipe recipe;  // as followed: the observer is the one the colorimetry catalog named
  Colorimetry colorimetry;
  AlbedoTables albedo;
  std::vector<MaterialLut> materials;
  std::vector<std::string> failures;  // one message per failed material
  std::vector<std::string> warnings;
  std::vector<std::string> inputs;  // every file the compile read: catalogs, colorimetry tables, datasets
};

// A Make/Ninja dependency file: `target` depends on every input (paths with spaces escaped).
std::string depfile_text(const std::string& target, const std::vector<std::string>& inputs);

// One material from its dataset (exposed for the renderer's spectral mode and for tests).
MaterialLut compile_material(const CatalogEntry& e, const std::string& dataset_path, const Colorimetry& c,
                             const Recipe& r, int threads = 1);

// Compiles every material of the catalog; `progress` is told each material's name as it finishes.
CompileResult compile_catalog(const CompileSettings& s, const std::function<void(const std::string&)>& progress = {});

// Writes the headers, CSVs, manifest and EXR atlas into s.out_dir, all or none (a StagedWrites).
void write_outputs(const CompileResult& r, const CompileSettings& s);

// The individual writers (lut_writers.cpp, exr_atlas.cpp): each takes the LUTs and their recipe.
std::string cpp_header(const MaterialLut& m, const Recipe& r);
std::string catalog_header(const CompileResult& r);
std::string albedo_header(const CompileResult& r);
std::string film_csv(const MaterialLut& m);
void write_film_exr(const std::string& file, const std::string& path, const MaterialLut& m, const CompileResult& r);
std::string rough_csv(const MaterialLut& m, const CompileResult& r);
void write_rough_exr(const std::string& file, const std::string& path, const CompileResult& r);
std::string example_program();
std::string lut_csv(const MaterialLut& m, const Recipe& r);
std::string manifest_json(const CompileResult& r, const std::string& manifest_dir);
void write_exr_atlas(const std::string& file, const std::string& path, const CompileResult& r);

// The text of nk_lut.h (lib/templates/nk_lut.h, embedded at build time).
extern const char* const kLookupHeader;

}  // namespace nk
