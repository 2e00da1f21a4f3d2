// The metals a scene can name: LUTs compiled into the renderer from generated/, or loaded at run time
// from a manifest and its EXR atlas; optionally replaced by the full spectral Fresnel integral.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "enum_names.h"
#include "nk_lut.h"
#include "color.h"
#include "lanes.h"
#include "spectral_fresnel.h"
#include "vecmath.h"

namespace nkr {

// How rough conductors treat the energy single scattering loses (docs/nkrender.md, "Rough metals"):
// none: the single-scatter GGX lobe alone (loses up to 59% at α = 1);
// tables: Kulla & Conty 2017's lobe from nkc's compiled tables, sampled with MIS alongside GGX;
// random_walk: Heitz et al. 2016's stochastic walk on the microsurface (exact for the model; Fresnel per
// wavelength along the walk with --fresnel spectral, the product of RGB values with the LUT).
enum class Multiscatter { none, tables, random_walk };
const nk::EnumNames<Multiscatter>& multiscatter_names();  // none, tables, random-walk
std::string to_string(Multiscatter);

// --fresnel: the conductors' Fresnel term. lut: the compiled LUT; spectral: the full spectral integral per
// hit (ground truth); schlick, f82: an engine's cheap model with parameters read off the LUT (cheap_fresnel.h).
enum class FresnelMode { lut, spectral, schlick, f82 };
const nk::EnumNames<FresnelMode>& fresnel_mode_names();  // lut, spectral, schlick, f82
std::string to_string(FresnelMode);

struct MetalLibrary {
  std::vector<nklut::Lut> luts;
  std::vector<std::shared_ptr<std::vector<float>>> storage;  // owns run-time loaded LUT data
  std::vector<std::shared_ptr<std::string>> strings;         // owns run-time metadata text
  std::string catalog, cie_catalog;  // what the LUTs were compiled against (for the spectral mode)
  nklut::GgxAlbedo albedo{};         // E(μ, r) and E_avg(r); e == nullptr when no rough tables were compiled
  std::vector<std::shared_ptr<nklut::RoughLut>> rough_storage;  // owns run-time loaded rough tables
  std::vector<std::shared_ptr<nklut::FilmLut>> film_storage;    // owns run-time loaded film tables
  Multiscatter multiscatter = Multiscatter::tables;
  FresnelMode fresnel_mode = FresnelMode::lut;  // what make_metals applied (recorded with every render)

  // --fresnel spectral: per metal, the exact integral the LUT was compiled from.
  bool spectral = false;
  std::vector<nk::SpectralFresnel> exact;

  int find(const std::string& name) const;  // -1 if unknown
  std::string known_names() const;
  // The linear RGB space every metal's values are in; throws if the metals disagree.
  std::string color_space() const;
  // Whether every metal has its rough tables (what Multiscatter::tables needs).
  bool has_rough_tables() const;

  // Reflectance at cos θ; under a film film_nm thick if the metal is coated and film_nm ≥ 0.
  Color fresnel(int metal, float cos_theta, float film_nm = -1) const {
    if (const PathSpectrum* p = path_spectrum()) return lane_fresnel(*p, metal, cos_theta, film_nm);
    const bool film = film_nm >= 0 && luts[metal].film;
    if (spectral) {
      const auto v = film ? exact[metal].film_rgb(cos_theta, film_nm) : exact[metal].rgb(cos_theta);
      return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    }
    const nklut::Rgb c =
        film ? nklut::lookup_film(*luts[metal].film, cos_theta, film_nm) : nklut::lookup(luts[metal], cos_theta);
    return {c.r, c.g, c.b};
  }
};

// The LUTs compiled in from generated/metals.h.
MetalLibrary compiled_metals();

// The metals every tool renders with: those of an nkc manifest.json (empty: the compiled-in ones), their
// Fresnel term as `fresnel` asks (data_dir: the dataset root for spectral) and their rough lobes as
// `multiscatter` asks. Throws if multiscatter is tables and the metals have no rough tables. Defined
// beside compiled_metals (nkrender_lib).
MetalLibrary make_metals(const std::string& manifest, FresnelMode fresnel, Multiscatter multiscatter,
                         const std::string& data_dir);
// The same for a library already loaded (what make_metals does after loading; in nkrender_core).
void set_modes(MetalLibrary& lib, FresnelMode fresnel, Multiscatter multiscatter, const std::string& data_dir);

// A manifest.json written by nkc, with the metals.exr beside it.
MetalLibrary load_manifest_metals(const std::string& manifest_path);

// Switch to the spectral integral: each metal's dataset is found again (beside the catalog it was
// compiled from, then in the data search path) and integrated with the LUT's own recipe, so the two
// modes differ only by the LUT.
void enable_spectral_fresnel(MetalLibrary& lib, const std::string& data_dir);

}  // namespace nkr
