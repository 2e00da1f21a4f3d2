// What each multiple-scattering shortcut for a rough GGX conductor costs, in CIEDE2000, against the exact
// answer: the spectral random walk on the Smith microsurface (Heitz, Hanika, d'Eon & Dachsbacher 2016).
//
// For one metal and one roughness r (α = r²) it computes the directional albedo at normal incidence, A(μ = 1),
// and the hemispherical albedo 2∫A(μ) μ dμ (the white-furnace energy under uniform light) under:
//   "walk (truth)"     the mean of the walk's per-wavelength Fresnel product Σ_λ w(λ) Π_b R(λ, cos_h[b]);
//   "none"             single scattering alone, E_F(μ) = Σ_j w_j F(cos_h_j) (lib/microfacet);
//   "turquin_f0"       E_F(μ) (1 + F0 (1 − E(μ)) / E(μ)) (Turquin 2019);
//   "kc_*"             Kulla & Conty 2017, A(μ) = E_F(μ) + (1 − E(μ)) F_ms with, per RGB channel,
//                      F_ms = F_avg² E_avg / (1 − F_avg (1 − E_avg)) and F_avg taken as
//     "kc_favg_f0"       F0 (Filament),
//     "kc_favg_schlick"  F0 + (1 − F0)/21, the hemispherical average of Schlick's F,
//     "kc_favg_f82"      F0 + (1 − F0)/21 − a/126, the average of the F82-tint model,
//     "kc_favg_rgb"      the exact RGB F_avg = 2∫F_rgb(μ) μ dμ (what a careful engine does),
//   "kc_fms_spectral"  F_ms per wavelength from F_avg(λ), then integrated to RGB: exact for the KC model.
// E(μ) and E_avg are the F = 1 single-scatter albedo and its hemispherical average; every hemispherical
// integral is hemispherical_average's Gauss-Legendre rule (order 64, lib/microfacet).
// The metal enters only through the callables of CompensationMetal, so tests can pass constant Fresnels.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "color_space.h"

namespace nk {

struct Recipe;

// A metal as the comparison sees it. `rgb` and `walk_rgb` must be the same colour integral of the same
// spectral reflectance as `reflectance` and `spectrum_rgb` (they are the fast paths of that integral).
struct CompensationMetal {
  std::function<Vec3(double cos_theta)> rgb;                      // RGB Fresnel at an angle
  std::function<Vec3(const float* cos_h, int bounces)> walk_rgb;  // RGB of Π_b R(λ, cos_h[b]), per wavelength
  size_t wavelengths = 0;
  std::function<double(size_t l, double cos_theta)> reflectance;          // R(λ_l, cos θ)
  std::function<Vec3(const std::vector<double>& spectrum)> spectrum_rgb;  // linear: a reflectance spectrum → RGB
  Vec3 f0{};             // RGB F0 as engines are given it (the exact integral at normal incidence)
  Vec3 f82_a{};          // the F82-tint model's a (manifest models.f82_tint.a)
  double rgb_error = 0;  // largest |rgb − exact integral| measured (0 when rgb is the exact integral)
};

// From the exact spectral integral of `dataset` under `recipe` (as nk::spectral_fresnel resolves it).
// `rgb` is a table of SpectralFresnel::rgb at `table_entries` cosines (uniform in cos θ, linear
// interpolation by lut_at): summing the exact integral over every quadrature node would cost ~500 Fresnel
// evaluations a node. rgb_error is the table's largest deviation at its midpoints. `walk_rgb` is
// SpectralFresnel::walk_rgb itself. The per-wavelength media and colorimetry (which SpectralFresnel keeps
// private) are rebuilt from the same recipe by the same calls, and checked against it at normal incidence.
CompensationMetal compensation_metal(const Recipe& recipe, const std::string& dataset,
                                     const std::vector<std::string>& roots, const Vec3& f0, const Vec3& f82_a,
                                     int table_entries = 4096);

// From any per-wavelength reflectance and linear colour map; rgb and walk_rgb are derived from them
// exactly (slowly). For tests and for metals without a dataset.
CompensationMetal spectral_metal(size_t wavelengths, std::function<double(size_t l, double cos_theta)> reflectance,
                                 std::function<Vec3(const std::vector<double>& spectrum)> spectrum_rgb, const Vec3& f0,
                                 const Vec3& f82_a);

// The exact RGB F_avg = 2∫F_rgb(μ) μ dμ of metal.rgb (Gauss-Legendre, order 64).
Vec3 f_avg_rgb(const CompensationMetal& metal);

// The methods, in the order of CompensationResult::rows; the first is the reference.
const std::vector<std::string>& compensation_methods();

struct CompensationRow {
  std::string method;
  Vec3 albedo_normal, albedo_hemispherical;  // A(μ = 1) and 2∫A(μ) μ dμ, RGB
  double de_normal, de_hemispherical;        // ΔE00 against the walk (0 for the walk itself)
};

struct CompensationOptions {
  int walks = 20000;  // per estimate: N from μ = 1 and N cosine-distributed for the hemispherical value
  uint64_t seed = 1;  // the walks depend on (seed, r) only, never on the metal: every metal sees the same walks
};

struct CompensationResult {
  double r = 0;
  double e_normal = 0, e_avg = 0;                              // E(1, r) and E_avg(r) for F = 1
  std::vector<CompensationRow> rows;                           // one per compensation_methods(), in that order
  Vec3 walk_se_normal{}, walk_se_hemispherical{};              // standard errors of the walk's two means
  double walk_de_se_normal = 0, walk_de_se_hemispherical = 0;  // ΔE00 of a one-standard-error shift: the noise floor
  int walks_absorbed = 0;  // walks that reached the bounce cap (counted as zero), of 2 N
};

// The comparison for one metal at roughness r in [0, 1]; ΔE00 through CIELAB in `space` (the LUT's space).
// Deterministic for given options.
CompensationResult compare_compensation(const CompensationMetal& metal, double r, const ColorSpace& space,
                                        const CompensationOptions& options = {});

// Closed-form hemispherical averages 2∫F μ dμ of the cheap Fresnel models.
// Schlick, F0 + (1 − F0)(1 − μ)^5: 2∫(1 − μ)^5 μ dμ = 2 B(2, 6) = 1/21.
Vec3 schlick_f_avg(const Vec3& f0);
// F82-tint (the manifest's formula), F0 + (1 − F0)(1 − μ)^5 − a μ (1 − μ)^6: 2∫μ² (1 − μ)^6 dμ = 2 B(3, 7) = 1/126.
Vec3 f82_tint_f_avg(const Vec3& f0, const Vec3& a);

}  // namespace nk
